//! The serialised form of a [`LearnedFeature`]: field by field, except the occurrence record,
//! which is one compact string ([`codec`]); the caches are rebuilt on reading.

use serde::{Deserialize, Serialize};

use super::refit::ResponseOrder;
use super::LearnedFeature;
use crate::learn::codec;
use crate::learn::ksd::Threshold;
use crate::learn::mixture::Mixture;

/// The serialised form of a [`LearnedFeature`] (borrowed for writing).
#[derive(Serialize)]
#[serde(rename = "LearnedFeature")]
struct FeatureOut<'a, F> {
    id: u64,
    feature: &'a F,
    created: u64,
    created_grasp: u64,
    times_chosen: u64,
    times_present: u64,
    threshold: &'a Threshold,
    mixture: &'a Option<Mixture>,
    expected_mu0: Option<f64>,
    quality: &'a Threshold,
    quality_mu0: Option<f64>,
    n_at_selection: f64,
    fold: u32,
    /// [`codec::encode_occurrences`].
    occurrences: String,
}

/// The serialised form of a [`LearnedFeature`] (owned, for reading).
#[derive(Deserialize)]
#[serde(rename = "LearnedFeature", deny_unknown_fields)]
struct FeatureIn<F> {
    id: u64,
    feature: F,
    created: u64,
    #[serde(default)]
    created_grasp: u64,
    times_chosen: u64,
    times_present: u64,
    threshold: Threshold,
    mixture: Option<Mixture>,
    expected_mu0: Option<f64>,
    quality: Threshold,
    quality_mu0: Option<f64>,
    n_at_selection: f64,
    fold: u32,
    occurrences: String,
}

impl<F: Serialize> Serialize for LearnedFeature<F> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        FeatureOut {
            id: self.id,
            feature: &self.feature,
            created: self.created,
            created_grasp: self.created_grasp,
            times_chosen: self.times_chosen,
            times_present: self.times_present,
            threshold: &self.threshold,
            mixture: &self.mixture,
            expected_mu0: self.expected_mu0,
            quality: &self.quality,
            quality_mu0: self.quality_mu0,
            n_at_selection: self.n_at_selection,
            fold: self.fold,
            occurrences: codec::encode_occurrences(&self.occurrences),
        }
        .serialize(s)
    }
}

impl<'de, F: Deserialize<'de>> Deserialize<'de> for LearnedFeature<F> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let f = FeatureIn::<F>::deserialize(d)?;
        if f.fold == 0 {
            return Err(serde::de::Error::custom("feature fold must be at least 1"));
        }
        let occurrences = codec::decode_occurrences(&f.occurrences, f.fold)
            .ok_or_else(|| serde::de::Error::custom(format!("feature {}: damaged occurrence record", f.id)))?;
        Ok(Self {
            id: f.id,
            feature: f.feature,
            created: f.created,
            created_grasp: f.created_grasp,
            times_chosen: f.times_chosen,
            times_present: f.times_present,
            threshold: f.threshold,
            mixture: f.mixture,
            expected_mu0: f.expected_mu0,
            quality: f.quality,
            quality_mu0: f.quality_mu0,
            n_at_selection: f.n_at_selection,
            occurrences,
            fold: f.fold,
            order: ResponseOrder::default(),
            memo: None,
        })
    }
}
