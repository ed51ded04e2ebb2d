//! The local quality estimate of a class over the grasps whose images looked like this one in
//! *every* feature the class's rule reads (`quality_neighbourhood = "all_features"`).
//!
//! The per-feature estimate ([`super::class_choice::quality_score`]) asks each quality feature
//! separately how the grasps went whose response *of that feature* was nearest today's, and
//! keeps the lowest answer. A feature that fires alike on two kinds of object (an edgel pair of
//! a cube's corner also matches a triangle's) then answers with the mix of both, and the
//! minimum over a couple of dozen such answers is biased low: on `scenes/novel.toml` the
//! two-finger class kept scoring mostly 0.0–0.27 on triangles it then grasped poorly (26 times),
//! and three fingers never learned them (README, "Novel objects"). Here a grasp's distance to
//! the current image is measured over all the class's readable features at once, so a second
//! feature that tells the two kinds apart separates their grasps. An experiment, not the
//! default (docs/learner.md, step 4, has its figures): every readable feature weighs alike,
//! and features that answer clutter then decide who is near.

use super::class_choice::effective_mu0;
use super::params::LearnerParams;
use super::state::ClassState;

/// One feature the class rule can read in the current image: its index in F_c, its decision
/// floor and its response clamped at that floor (a response at or below the floor is not
/// measured further, and reads as "absent").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    /// Index of the feature in the class's feature set.
    pub feature: usize,
    /// The floor below which the rule reads the feature as absent (may be −∞).
    pub floor: f64,
    /// max(response, floor); the floor itself when the feature was not measured above it.
    pub value: f64,
}

/// The mean grasp cost ([`LearnerParams::grasp_cost`]) of the `quality_neighbours` listed
/// grasps of `cls` nearest the current image, with the distance
///
/// ```text
/// d(i)² = (1/m_i) Σ_f (max(r_f(i), floor_f) − max(r_f, floor_f))²
/// ```
///
/// over the m_i readable features f that have a recorded response r_f(i) for grasp i
/// (features created after it, or whose record dropped it, have none). Responses are clamped
/// at each feature's decision floor on both sides, so a reading that stopped at the floor
/// gives the same distance as a full measurement would: the recommendation stays exactly
/// the one from measuring everything. Grasps sharing fewer than half the readings are left
/// out (a distance over one old feature would rank them by that feature alone). None when
/// no grasp qualifies.
pub fn neighbourhood_cost<F>(cls: &ClassState<F>, readings: &[Reading], p: &LearnerParams) -> Option<f64> {
    let first = cls.instances.front()?.seq;
    let n = cls.instances.len();
    let mut squares = vec![0.0f64; n];
    let mut shared = vec![0u32; n];
    for r in readings {
        let Some(f) = cls.features.get(r.feature) else { continue };
        for o in &f.occurrences {
            let Some(k) = o.seq.checked_sub(first).map(|k| k as usize).filter(|&k| k < n) else {
                continue;
            };
            let d = o.response.max(r.floor) - r.value;
            squares[k] += d * d;
            shared[k] += 1;
        }
    }
    let need = (readings.len() as u32).div_ceil(2).max(1);
    let mut near: Vec<(f64, usize, f64)> = cls
        .instances
        .iter()
        .enumerate()
        .filter(|&(k, _)| shared[k] >= need)
        .map(|(k, inst)| {
            let cost = p.grasp_cost(effective_mu0(inst.final_azimuth, inst.mu0, p.mu0_poor));
            (squares[k] / shared[k] as f64, k, cost)
        })
        .collect();
    if near.is_empty() {
        return None;
    }
    let k = p.quality_neighbours.max(1).min(near.len());
    if k < near.len() {
        // Equal distances go to the newer grasp (a total order: the estimate does not depend
        // on the selection algorithm).
        near.select_nth_unstable_by(k - 1, |a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
    }
    Some(near[..k].iter().map(|x| x.2).sum::<f64>() / k as f64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::feature::LearnedFeature;
    use crate::learn::state::Instance;

    /// A class that grasped 10 "cubes" well and 10 "triangles" poorly. Feature A responds 0.9
    /// on both (it cannot tell them apart); feature B responds 0.9 on cubes and 0.2 on
    /// triangles. On a triangle image (A 0.9, B 0.2) the per-feature view of A sees a 50 %
    /// poor rate, the joint neighbourhood the triangles' 100 %; on a cube image, 0 %.
    #[test]
    fn a_second_feature_separates_the_grasps_a_shared_feature_mixes() {
        let p = LearnerParams { quality_neighbours: 10, ..LearnerParams::default() };
        let mut cls = ClassState::<()>::default();
        let (mut a, mut b) = (LearnedFeature::new(0, (), 0), LearnedFeature::new(1, (), 0));
        for seq in 0..20u64 {
            let triangle = seq % 2 == 1;
            let mu0 = if triangle { 0.8 } else { 0.1 };
            cls.instances.push_back(Instance::converged(seq, mu0, false));
            a.record(seq, (0.9 + 0.001 * seq as f64, 0.0), None, (Some(0.0), mu0));
            b.record(seq, (if triangle { 0.2 } else { 0.9 }, 0.0), None, (Some(0.0), mu0));
        }
        cls.features = vec![a, b];
        let read = |va: f64, vb: f64, floor_b: f64| {
            [
                Reading { feature: 0, floor: 0.5, value: va },
                Reading { feature: 1, floor: floor_b, value: vb.max(floor_b) },
            ]
        };
        assert_eq!(neighbourhood_cost(&cls, &read(0.91, 0.2, 0.0), &p), Some(1.0));
        assert_eq!(neighbourhood_cost(&cls, &read(0.91, 0.9, 0.0), &p), Some(0.0));
        // A alone, as the per-feature rule reads it: its 10 nearest responses mix both.
        let alone = [Reading { feature: 0, floor: 0.5, value: 0.91 }];
        assert_eq!(neighbourhood_cost(&cls, &alone, &p), Some(0.5));
        // B read only above a floor of 0.5: a triangle's 0.2 and any response below 0.5 read
        // alike, so the estimate is the same whether B was measured in full or not.
        assert_eq!(neighbourhood_cost(&cls, &read(0.91, 0.3, 0.5), &p), Some(1.0));
        assert_eq!(neighbourhood_cost(&cls, &read(0.91, 0.45, 0.5), &p), Some(1.0));
    }

    /// Grasps that share fewer than half the readings are left out, and a class with no
    /// listed grasp has no estimate.
    #[test]
    fn grasps_without_the_readings_do_not_count() {
        let p = LearnerParams::default();
        let mut cls = ClassState::<()>::default();
        assert_eq!(neighbourhood_cost(&cls, &[], &p), None);
        let mut late = LearnedFeature::new(0, (), 5);
        for seq in 0..10u64 {
            let mu0 = if seq < 5 { 0.9 } else { 0.1 };
            cls.instances.push_back(Instance::converged(seq, mu0, false));
            // The feature was created at grasp 5: the poor grasps before it have no response.
            if seq >= 5 {
                late.record(seq, (0.7, 0.0), None, (Some(0.0), mu0));
            }
        }
        cls.features = vec![late];
        let r = [Reading { feature: 0, floor: f64::NEG_INFINITY, value: 0.7 }];
        assert_eq!(neighbourhood_cost(&cls, &r, &p), Some(0.0));
    }
}
