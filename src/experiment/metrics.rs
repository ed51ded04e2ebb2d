//! Summary figures of a set of episodes (docs/design.md, `summary.json`).

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::record::EpisodeRecord;
use crate::angles::median_of_sorted;
use crate::grading::MetricsParams;

/// The figures reported per condition (and per object category within it).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Figures {
    /// Number of episodes.
    pub n: usize,
    /// Fraction with μ0 < `metrics.good_mu0` (infinite μ0 is not good).
    pub good_rate: f64,
    /// Median μ0, infinite values sorting last (`None` when the median is infinite or n = 0).
    pub mu0_median: Option<f64>,
    /// Mean of the finite μ0 values (`None` when there are none).
    pub mu0_mean: Option<f64>,
    /// Fraction with infinite μ0.
    pub mu0_infinite_rate: f64,
    /// Mean number of probes.
    pub probes_mean: f64,
    /// Median number of probes.
    pub probes_median: f64,
    /// Fraction with probes ≥ `metrics.long_probes`.
    pub long_rate: f64,
    /// Fraction that needed a single probe.
    pub single_probe_rate: f64,
    /// Fraction of lift tests that held (over episodes where it ran).
    pub held_rate: Option<f64>,
    /// Fraction of lift tests whose outcome the physical prediction got right (`held` equals
    /// `mu_lift < hand.fingertip_friction`).
    pub lift_agreement: Option<f64>,
    /// Median distance of the reach cue's grasping point from the true one (mm; conditions
    /// that reach from vision only).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub reach_error_mm_median: Option<f64>,
    /// 90th percentile of that distance (mm).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub reach_error_mm_p90: Option<f64>,
    /// The same figures per object category (absent inside a category).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub by_object: Option<BTreeMap<String, Figures>>,
}

/// Median of an ascending slice (NaN when empty).
fn median(sorted: &[f64]) -> f64 {
    median_of_sorted(sorted).unwrap_or(f64::NAN)
}

/// Figures of `records` as one group, without the per-category breakdown (`by_object: None`).
pub fn overall_figures(records: &[&EpisodeRecord], params: &MetricsParams) -> Figures {
    let n = records.len();
    let nf = n.max(1) as f64;
    let mu0: Vec<f64> = records.iter().map(|r| r.mu0.unwrap_or(f64::INFINITY)).collect();
    let mut sorted_mu0 = mu0.clone();
    sorted_mu0.sort_by(f64::total_cmp);
    let finite: Vec<f64> = mu0.iter().copied().filter(|m| m.is_finite()).collect();
    let mut probes: Vec<f64> = records.iter().map(|r| r.probes as f64).collect();
    probes.sort_by(f64::total_cmp);
    let lifted: Vec<bool> = records.iter().filter_map(|r| r.held).collect();
    let med = median(&sorted_mu0);
    let mut reach: Vec<f64> = records.iter().filter_map(|r| r.reach.as_ref().map(|x| x.error_mm)).collect();
    reach.sort_by(f64::total_cmp);
    let reach_quantile = |q: f64| (!reach.is_empty()).then(|| super::sweep::stats::percentile(&reach, q));
    Figures {
        n,
        good_rate: records.iter().filter(|r| params.is_good(r.mu0)).count() as f64 / nf,
        mu0_median: (n > 0 && med.is_finite()).then_some(med),
        mu0_mean: (!finite.is_empty()).then(|| finite.iter().sum::<f64>() / finite.len() as f64),
        mu0_infinite_rate: (n - finite.len()) as f64 / nf,
        probes_mean: probes.iter().sum::<f64>() / nf,
        probes_median: if n > 0 { median(&probes) } else { 0.0 },
        long_rate: probes.iter().filter(|&&p| p >= params.long_probes as f64).count() as f64 / nf,
        single_probe_rate: probes.iter().filter(|&&p| p <= 1.0).count() as f64 / nf,
        held_rate: (!lifted.is_empty()).then(|| lifted.iter().filter(|&&h| h).count() as f64 / lifted.len() as f64),
        lift_agreement: (!lifted.is_empty()).then(|| {
            let agree = records.iter().filter(|r| r.held.is_some() && r.held == r.lift_predicted).count();
            agree as f64 / lifted.len() as f64
        }),
        reach_error_mm_median: reach_quantile(0.5),
        reach_error_mm_p90: reach_quantile(0.9),
        by_object: None,
    }
}

/// Figures of `records`, overall and per object category.
pub fn summarize(records: &[&EpisodeRecord], params: &MetricsParams) -> Figures {
    let mut fig = overall_figures(records, params);
    let mut by = BTreeMap::new();
    for cat in crate::object::Category::EVERY {
        let sub: Vec<&EpisodeRecord> = records.iter().copied().filter(|r| r.object == cat).collect();
        if !sub.is_empty() {
            by.insert(cat.name().to_string(), overall_figures(&sub, params));
        }
    }
    fig.by_object = Some(by);
    fig
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::experiment::record::StageTiming;
    use crate::object::Category;

    pub(crate) fn record(condition: &str, object: Category, mu0: Option<f64>, probes: u32) -> EpisodeRecord {
        EpisodeRecord {
            condition: condition.into(),
            episode: 0,
            seed: 1,
            object,
            fingers: 2,
            initial_azimuth_deg: 0.0,
            final_azimuth_deg: Some(0.0),
            probes,
            mu0,
            mu0_infinite: mu0.is_none(),
            converged: true,
            held: Some(mu0.is_some_and(|m| m < 0.5)),
            mu_lift: mu0,
            lift_predicted: Some(mu0.is_some_and(|m| m < 0.5)),
            penetration_mm: None,
            lift_rotation_deg: None,
            pinch_turn_deg: None,
            lift_slip_mm: None,
            lift_sliding_mm_s: None,
            link_contacts: 0,
            contact_losses: 0,
            object_shift_mm: 0.0,
            cued: false,
            feature_id: None,
            prediction_error_deg: None,
            status: "converged".into(),
            world_steps: Default::default(),
            timing_ms: StageTiming::default(),
            reach: None,
        }
    }

    #[test]
    fn figures_count_infinite_mu0_as_poor_and_last() {
        let recs = [
            record("haptic2", Category::Cube, Some(0.1), 1),
            record("haptic2", Category::Cube, Some(0.2), 3),
            record("haptic2", Category::Triangle, None, 30),
            record("haptic2", Category::Triangle, Some(0.6), 20),
        ];
        let f = summarize(&recs.iter().collect::<Vec<_>>(), &MetricsParams::default());
        assert_eq!(f.n, 4);
        assert_eq!(f.good_rate, 0.5);
        assert!((f.mu0_median.unwrap() - 0.4).abs() < 1e-12);
        assert!((f.mu0_mean.unwrap() - 0.3).abs() < 1e-12);
        assert_eq!(f.mu0_infinite_rate, 0.25);
        assert_eq!(f.long_rate, 0.5);
        assert_eq!(f.single_probe_rate, 0.25);
        assert_eq!(f.probes_median, 11.5);
        let by = f.by_object.unwrap();
        assert_eq!(by["cube"].good_rate, 1.0);
        assert_eq!(by["triangle"].mu0_median, None);
    }
}
