//! Bounding and pruning a feature set: which feature goes when F_c is over its cap, and the
//! periodic removal of weak features (docs/learner.md, "Learning from the grasp").

use super::feature::LearnedFeature;
use super::params::{FeatureAge, LearnerParams};

/// Where a class's learning stands, for ages: the episode and the grasps its class has made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Clock {
    /// Learning episode.
    pub episode: u64,
    /// Grasps of the class so far (its next instance `seq`).
    pub class_grasps: u64,
}

/// A feature's age in the units `feature_age` names (episodes, or its class's grasps).
fn age<F>(f: &LearnedFeature<F>, now: Clock, p: &LearnerParams) -> u64 {
    match p.feature_age {
        FeatureAge::Episodes => now.episode.saturating_sub(f.created),
        FeatureAge::ClassGrasps => now.class_grasps.saturating_sub(f.created_grasp),
    }
}

/// What a feature is worth when the feature cap makes room: its KSD_f (how well it predicts
/// the hand angle, Algorithm 6.2 step 2b) or, under a quality-based class choice, the larger
/// of that and
/// its quality threshold's KSD (how well it tells where its class does well, which the class
/// choice reads; such a feature can predict angles poorly and still decide the class).
fn worth<F>(f: &LearnedFeature<F>, p: &LearnerParams) -> f64 {
    if p.class_choice.by_quality() {
        f.threshold.ksd.max(f.quality.ksd)
    } else {
        f.threshold.ksd
    }
}

/// Weakest first: lower [`worth`], then fewer uses, then lower id (older).
fn weakness_order<F>(a: &LearnedFeature<F>, b: &LearnedFeature<F>, p: &LearnerParams) -> std::cmp::Ordering {
    worth(a, p).total_cmp(&worth(b, p)).then(a.times_chosen.cmp(&b.times_chosen)).then(a.id.cmp(&b.id))
}

/// Removes features until at most `feature_cap` remain (the feature cap's replacement rule).
/// A feature created in this episode is never removed. A quarter of the cap is kept for trial
/// features — younger than `prune_min_age`, still building a record: while more of them exist,
/// the weakest (`weakness_order`) young feature goes, otherwise the weakest established one
/// (the weakest young one when there is none). So the set keeps taking in new features at the
/// cap: each gets `prune_min_age` episodes (or class grasps, [`age`]) to build a record, then
/// competes by worth.
pub fn enforce_cap<F>(features: &mut Vec<LearnedFeature<F>>, p: &LearnerParams, now: Clock) -> usize {
    let mut removed = 0;
    let trial_slots = p.feature_cap / 4;
    let episode = now.episode;
    while features.len() > p.feature_cap {
        let young = |f: &LearnedFeature<F>| age(f, now, p) < p.prune_min_age;
        let candidates = || features.iter().enumerate().filter(|(_, f)| f.created < episode);
        let n_young = candidates().filter(|(_, f)| young(f)).count();
        let n_old = candidates().count() - n_young;
        let from_young = n_young > trial_slots || n_old == 0;
        let victim = candidates()
            .filter(|(_, f)| young(f) == from_young)
            .min_by(|a, b| weakness_order(a.1, b.1, p))
            .map(|(i, _)| i);
        match victim {
            Some(i) => {
                features.remove(i);
                removed += 1;
            }
            None => break,
        }
    }
    removed
}

/// Pruning rule (every `prune_period` episodes): drop every feature at least `prune_min_age`
/// episodes old whose KSD_f is below `prune_min_ksd` (weak features are never chosen, Alg. 6.2
/// step 2b, so they only cost time); then bound the set to `feature_cap`, weakest first.
pub fn prune<F>(features: &mut Vec<LearnedFeature<F>>, p: &LearnerParams, now: Clock) -> usize {
    let before = features.len();
    features.retain(|f| age(f, now, p) < p.prune_min_age || f.threshold.ksd >= p.prune_min_ksd);
    before - features.len() + enforce_cap(features, p, now)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::ksd::Threshold;
    use crate::learn::ClassChoice;

    /// A feature of id `id`, created at `created`, with angle KSD `ksd`, quality KSD `qksd` and
    /// `chosen` uses.
    fn feature(id: u64, created: u64, ksd: f64, qksd: f64, chosen: u64) -> LearnedFeature<u8> {
        let mut f = LearnedFeature::new(id, 0u8, created);
        f.threshold = Threshold { alpha: 0.0, ksd, n_correct: 1, n_false: 1 };
        f.quality = Threshold { alpha: 0.0, ksd: qksd, n_correct: 1, n_false: 1 };
        f.times_chosen = chosen;
        f
    }

    fn ids(fs: &[LearnedFeature<u8>]) -> Vec<u64> {
        fs.iter().map(|f| f.id).collect()
    }

    /// Truth table of `worth`: the quality KSD counts under the quality rules only.
    #[test]
    fn worth_reads_the_quality_ksd_only_for_quality_rules() {
        let f = feature(0, 0, 0.2, 0.7, 0);
        for (rule, want) in [
            (ClassChoice::LocalPoorRate, 0.7),
            (ClassChoice::LocalMeanMu0, 0.7),
            (ClassChoice::LowestExpectedMu0, 0.2),
            (ClassChoice::ExpectedMu0OfBest, 0.2),
        ] {
            let p = LearnerParams { class_choice: rule, ..LearnerParams::default() };
            assert_eq!(worth(&f, &p), want, "{rule:?}");
        }
    }

    /// Weakness order: worth, then uses, then id.
    #[test]
    fn weakest_is_lowest_worth_then_fewest_uses_then_oldest() {
        use std::cmp::Ordering::*;
        let p = LearnerParams { class_choice: ClassChoice::ExpectedMu0OfBest, ..LearnerParams::default() };
        for (a, b, want) in [
            (feature(1, 0, 0.1, 0.0, 9), feature(0, 0, 0.5, 0.0, 0), Less),
            (feature(1, 0, 0.5, 0.0, 1), feature(0, 0, 0.5, 0.0, 2), Less),
            (feature(0, 0, 0.5, 0.0, 2), feature(1, 0, 0.5, 0.0, 2), Less),
            (feature(1, 0, 0.5, 0.0, 2), feature(0, 0, 0.5, 0.0, 2), Greater),
        ] {
            assert_eq!(weakness_order(&a, &b, &p), want);
        }
    }

    /// Features as (id, created, ksd), the cap, the episode, and the ids kept.
    type Case = (&'static [(u64, u64, f64)], usize, u64, &'static [u64]);

    /// Which feature the cap removes.
    #[test]
    fn the_cap_removes_by_age_class_and_worth() {
        let p = |cap| LearnerParams {
            feature_cap: cap,
            prune_min_age: 10,
            class_choice: ClassChoice::ExpectedMu0OfBest,
            ..LearnerParams::default()
        };
        let cases: [Case; 4] = [
            // Under the cap: nothing goes.
            (&[(0, 0, 0.1), (1, 0, 0.2)], 4, 50, &[0, 1]),
            // Only established features: the weakest goes.
            (&[(0, 0, 0.9), (1, 0, 0.1), (2, 0, 0.5), (3, 0, 0.4), (4, 0, 0.6)], 4, 50, &[0, 2, 3, 4]),
            // Young features within their trial slot (4 / 4 = 1): an established one goes.
            (&[(0, 0, 0.9), (1, 0, 0.3), (2, 0, 0.5), (3, 0, 0.4), (4, 45, 0.0)], 4, 50, &[0, 2, 3, 4]),
            // Two young features for one slot: the weaker young one goes, then (one young left)
            // the weakest established one; one made now never goes.
            (&[(0, 0, 0.9), (1, 0, 0.3), (2, 0, 0.5), (3, 45, 0.2), (4, 48, 0.1), (5, 50, 0.0)], 4, 50, &[0, 2, 3, 5]),
        ];
        for (features, cap, now, kept) in cases {
            let mut fs: Vec<_> = features.iter().map(|&(id, c, k)| feature(id, c, k, 0.0, 0)).collect();
            let removed = enforce_cap(&mut fs, &p(cap), Clock { episode: now, class_grasps: now });
            assert_eq!(ids(&fs), kept, "{features:?}");
            assert_eq!(removed, features.len() - kept.len());
        }
    }

    /// `feature_age = "class_grasps"`: a weak feature made 40 episodes ago, in which time its
    /// class grasped 5 objects, is old by episodes and young by its class's grasps. Pruning
    /// drops it by episodes and keeps it by grasps; at the cap it is the weakest established
    /// feature by episodes, and by grasps it holds the trial slot, so an established one goes.
    #[test]
    fn a_feature_of_a_rarely_grasped_class_stays_young_by_its_grasps() {
        let mut weak = feature(9, 10, 0.0, 0.0, 0);
        weak.created_grasp = 30;
        let now = Clock { episode: 50, class_grasps: 35 };
        for (rule, pruned, capped) in [
            (FeatureAge::Episodes, &[1u64][..], &[0u64, 1, 2, 3][..]),
            (FeatureAge::ClassGrasps, &[1, 9][..], &[1, 2, 3, 9][..]),
        ] {
            let p =
                LearnerParams { prune_min_age: 10, prune_min_ksd: 0.2, feature_age: rule, ..LearnerParams::default() };
            let mut fs = vec![feature(0, 0, 0.1, 0.0, 0), feature(1, 0, 0.3, 0.0, 0), weak.clone()];
            prune(&mut fs, &p, now);
            assert_eq!(ids(&fs), pruned, "{rule:?}");
            let p = LearnerParams { feature_cap: 4, ..p };
            let mut fs: Vec<_> = (0..4).map(|i| feature(i, 0, 0.5 + 0.1 * i as f64, 0.0, 0)).collect();
            fs.push(weak.clone());
            enforce_cap(&mut fs, &p, now);
            assert_eq!(ids(&fs), capped, "{rule:?}");
        }
    }

    /// Pruning drops old features below `prune_min_ksd`, never young ones.
    #[test]
    fn pruning_spares_the_young_and_the_strong() {
        let p = LearnerParams { prune_min_age: 10, prune_min_ksd: 0.2, ..LearnerParams::default() };
        let mut fs = vec![feature(0, 0, 0.1, 0.0, 0), feature(1, 0, 0.3, 0.0, 0), feature(2, 45, 0.0, 0.0, 0)];
        assert_eq!(prune(&mut fs, &p, Clock { episode: 50, class_grasps: 50 }), 1);
        assert_eq!(ids(&fs), [1, 2]);
    }
}
