//! The local quality estimate of a class over the grasps whose images looked like this one in
//! *every* feature the class's rule reads (`quality_neighbourhood = "all_features"`).
//!
//! The per-feature estimate ([`super::class_choice::quality_score`]) asks each quality feature
//! separately how the grasps went whose response *of that feature* was nearest today's, and
//! keeps the lowest answer. A feature that fires alike on two kinds of object (an edgel pair of
//! a cube's corner can also match a triangle's) then answers with the mix of both, and the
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

/// One feature the class rule can read in the current image: its id, its decision floor and
/// its response clamped at that floor (a response at or below the floor is not measured
/// further, and reads as "absent").
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reading {
    /// Id of the feature.
    pub id: u64,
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
        let Some(f) = cls.features.iter().find(|f| f.id == r.id) else { continue };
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
    let near = cls
        .instances
        .iter()
        .enumerate()
        .filter(|&(k, _)| shared[k] >= need)
        .map(|(k, inst)| {
            let cost = p.grasp_cost(effective_mu0(inst.final_azimuth, inst.mu0, p.mu0_poor));
            (squares[k] / shared[k] as f64, inst.seq, cost)
        })
        .collect();
    mean_cost_of_nearest(near, p.quality_neighbours)
}

/// The mean cost of the `k` nearest of `near` = (squared distance, seq, cost), None when
/// empty. Equal distances go to the newer grasp (a total order: the estimate does not depend
/// on the selection algorithm).
fn mean_cost_of_nearest(mut near: Vec<(f64, u64, f64)>, k: usize) -> Option<f64> {
    if near.is_empty() {
        return None;
    }
    let k = k.max(1).min(near.len());
    if k < near.len() {
        near.select_nth_unstable_by(k - 1, |a, b| a.0.total_cmp(&b.0).then(b.1.cmp(&a.1)));
    }
    Some(near[..k].iter().map(|x| x.2).sum::<f64>() / k as f64)
}

/// The absent score of `cls` under `absent_score = "nearest_by_other"`: the mean grasp cost
/// of the `quality_neighbours` grasps among `cls.uncovered` (its features silent there too)
/// nearest the current image in the *other* class's readings `other_now` (that class's
/// readable features now, with their current floors), against what those features read when
/// each grasp was chosen ([`ClassState::other_readings`]). The distance is
/// [`neighbourhood_cost`]'s, both sides clamped at the current floor (a stored reading was
/// clamped at the floor of its day; where that floor was higher, the two compare as equal
/// down to it: a documented approximation). None when the other class reads nothing now or
/// no uncovered grasp shares half of its readings.
pub fn nearest_by_other<F>(cls: &ClassState<F>, other_now: &[Reading], p: &LearnerParams) -> Option<f64> {
    if other_now.is_empty() {
        return None;
    }
    let first = cls.instances.front()?.seq;
    let need = (other_now.len() as u32).div_ceil(2).max(1);
    let mut near: Vec<(f64, u64, f64)> = Vec::with_capacity(cls.uncovered.len());
    let mut readings = cls.other_readings.iter().peekable();
    for &seq in &cls.uncovered {
        // Both lists are in seq order.
        while readings.peek().is_some_and(|r| r.0 < seq) {
            readings.next();
        }
        let Some((_, stored)) = readings.peek().filter(|r| r.0 == seq) else { continue };
        let (mut squares, mut shared) = (0.0, 0u32);
        for now in other_now {
            if let Some(&(_, then)) = stored.iter().find(|r| r.0 == now.id) {
                let d = then.max(now.floor) - now.value;
                squares += d * d;
                shared += 1;
            }
        }
        let Some(inst) = seq.checked_sub(first).and_then(|k| cls.instances.get(k as usize)) else { continue };
        if shared >= need {
            let cost = p.grasp_cost(effective_mu0(inst.final_azimuth, inst.mu0, p.mu0_poor));
            near.push((squares / shared as f64, seq, cost));
        }
    }
    mean_cost_of_nearest(near, p.quality_neighbours)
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
            [Reading { id: 0, floor: 0.5, value: va }, Reading { id: 1, floor: floor_b, value: vb.max(floor_b) }]
        };
        assert_eq!(neighbourhood_cost(&cls, &read(0.91, 0.2, 0.0), &p), Some(1.0));
        assert_eq!(neighbourhood_cost(&cls, &read(0.91, 0.9, 0.0), &p), Some(0.0));
        // A alone, as the per-feature rule reads it: its 10 nearest responses mix both.
        let alone = [Reading { id: 0, floor: 0.5, value: 0.91 }];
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
        let r = [Reading { id: 0, floor: f64::NEG_INFINITY, value: 0.7 }];
        assert_eq!(neighbourhood_cost(&cls, &r, &p), Some(0.0));
    }

    /// A silent three-finger class, poor on 10 "cubes" and good on 10 "triangles", all
    /// chosen while the two-finger class recognised the image (so `by_other_class` scores
    /// both 0.5). The two-finger features read 0.9 / 0.9 on cubes and 0.9 / 0.3 on
    /// triangles: by those readings the triangle image's neighbours are the triangles (cost
    /// 0), the cube image's the cubes (1). Covered grasps and unknown feature ids do not count.
    #[test]
    fn a_silent_class_is_judged_by_what_the_other_class_read() {
        let p = LearnerParams { quality_neighbours: 10, ..LearnerParams::default() };
        let mut cls = ClassState::<()>::default();
        for seq in 0..22u64 {
            let triangle = seq % 2 == 1;
            cls.instances.push_back(Instance::converged(seq, if triangle { 0.1 } else { 0.8 }, true));
            cls.other_readings.push_back((seq, vec![(7, 0.9), (8, if triangle { 0.3 } else { 0.9 }), (99, 0.5)]));
            // Grasps 20 and 21 were covered by a three-finger feature: not silent.
            if seq < 20 {
                cls.uncovered.push(seq);
            }
        }
        // The covered ones would flip the estimate if they counted.
        cls.instances[20].mu0 = Some(0.1);
        cls.instances[21].mu0 = Some(0.8);
        let read = |id, floor, value| Reading { id, floor, value };
        let triangle_now = [read(7, 0.5, 0.9), read(8, 0.2, 0.3)];
        let cube_now = [read(7, 0.5, 0.9), read(8, 0.2, 0.9)];
        assert_eq!(nearest_by_other(&cls, &triangle_now, &p), Some(0.0));
        assert_eq!(nearest_by_other(&cls, &cube_now, &p), Some(1.0));
        // Feature 8 read at its floor 0.5 now: the triangles' stored 0.3 reads as 0.5 too.
        assert_eq!(nearest_by_other(&cls, &[read(7, 0.5, 0.9), read(8, 0.5, 0.5)], &p), Some(0.0));
        // Readings the grasps do not share leave no neighbour; no readings, no estimate.
        assert_eq!(nearest_by_other(&cls, &[read(40, 0.0, 0.9), read(41, 0.0, 0.9)], &p), None);
        assert_eq!(nearest_by_other(&cls, &[], &p), None);
    }
}
