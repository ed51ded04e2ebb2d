//! Introspection: a serialisable summary of every learned feature.

use serde::{Deserialize, Serialize};

use super::learner::VisualLearner;
use super::mixture::Component;
use super::space::FingerClass;

/// What a user needs to know about one learned feature.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FeatureSummary<F> {
    /// Feature id.
    pub id: u64,
    /// Its finger class.
    pub class: FingerClass,
    /// Its structure (the feature space's own serialisation).
    pub structure: F,
    /// KSD_f.
    pub ksd: f64,
    /// α_f.
    pub alpha: f64,
    /// Mixture components (μ_k, κ_k, P(k)) on the n-fold circle; empty without a model.
    pub components: Vec<Component>,
    /// N_f, the points the mixture models.
    pub n_modelled: f64,
    /// Hand offset μ_k*/n it recommends from (radians), if any.
    pub offset: Option<f64>,
    /// Ê(μ0(f)).
    pub expected_mu0: Option<f64>,
    /// Times it provided the executed recommendation.
    pub times_chosen: u64,
    /// Times it was present.
    pub times_present: u64,
    /// Creation episode.
    pub created: u64,
    /// Occurrences on record.
    pub occurrences: usize,
}

impl<F: Clone + PartialEq + std::fmt::Debug> VisualLearner<F> {
    /// Summaries of every feature of both classes, strongest (by KSD) first within a class.
    pub fn summaries(&self) -> Vec<FeatureSummary<F>> {
        let mut out = Vec::new();
        for class in FingerClass::ALL {
            let mut v: Vec<FeatureSummary<F>> = self
                .features(class)
                .iter()
                .map(|f| FeatureSummary {
                    id: f.id,
                    class,
                    structure: f.feature.clone(),
                    ksd: f.threshold.ksd,
                    alpha: f.threshold.alpha,
                    components: f.mixture.as_ref().map(|m| m.components.clone()).unwrap_or_default(),
                    n_modelled: f.mixture.as_ref().map_or(0.0, |m| m.n),
                    offset: f.hand_offset(self.params.min_component_points),
                    expected_mu0: f.expected_mu0,
                    times_chosen: f.times_chosen,
                    times_present: f.times_present,
                    created: f.created,
                    occurrences: f.occurrences.len(),
                })
                .collect();
            v.sort_by(|a, b| b.ksd.total_cmp(&a.ksd).then(a.id.cmp(&b.id)));
            out.extend(v);
        }
        out
    }
}
