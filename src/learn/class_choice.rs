//! The class choice (Algorithm 6.2 steps 2–4): f*_c, each class's score under the rule
//! [`ClassChoice`] names, and the decision between the two classes.

use super::feature::{LearnedFeature, Occurrence};
use super::params::{AbsentScore, ClassChoice, LearnerParams, QualityReading};
use super::space::FingerClass;
use super::state::{ClassState, Measurement};

/// f*_c = argmax KSD over usable measured features (ranked by the KSD lower confidence bound,
/// see [`LearnedFeature::score`]); returns (index in F_c, θ_h).
pub fn select<F>(features: &[LearnedFeature<F>], meas: &[Measurement], p: &LearnerParams) -> Option<(usize, f64)> {
    let min_points = p.min_component_points;
    let mut best: Option<(usize, f64, f64)> = None;
    for m in meas {
        let Some(i) = features.iter().position(|f| f.id == m.id) else { continue };
        let f = &features[i];
        if !f.usable(m.response, min_points, p.ksd_confidence) {
            continue;
        }
        let Some(h) = f.predict(m.orientation, min_points) else { continue };
        let score = f.score(p.ksd_confidence);
        if best.is_none_or(|b| score > b.2) {
            best = Some((i, h, score));
        }
    }
    best.map(|b| (b.0, b.1))
}

/// The class's quality score in this image: over the features whose quality threshold the
/// image passes, the lowest local estimate of the grasp cost ([`LearnerParams::grasp_cost`]:
/// poor = 1 / good = 0 for `local_poor_rate`, μ0 for `local_mean_mu0`) given f_f = r — the mean cost of the
/// `quality_neighbours` occurrences whose responses are nearest the measured r (a
/// nearest-neighbour regression: an image that only just passes α_f is judged by the grasps
/// that looked like it, not by the feature's best cases), with the quality-KSD lower bound of
/// that feature (equal costs: the more characteristic feature wins). How it is read is
/// `reading` ([`super::QualityPool::reading`]; by default as just said while learning, and once
/// frozen with both flags set): with `above_alpha`
/// only the occurrences above α_f, the images the threshold passed, count, and with
/// `margin_weighted` the tie-break is the bound times the image's margin (r − α_f)/(1 − α_f).
/// Returns (estimate, tie-break), None when no feature is present.
pub fn quality_score<F>(
    features: &[LearnedFeature<F>],
    meas: &[Measurement],
    p: &LearnerParams,
    reading: QualityReading,
) -> Option<(f64, f64)> {
    let k = p.quality_neighbours.max(1);
    let mut d: Vec<(f64, f64)> = Vec::new();
    meas.iter()
        .filter_map(|m| {
            let f = features.iter().find(|f| f.id == m.id)?;
            f.quality_mu0?;
            let alpha = f.quality.alpha;
            if m.response <= alpha {
                return None;
            }
            let pooled = |o: &&Occurrence| !reading.above_alpha || o.response > alpha;
            d.clear();
            d.extend(
                f.occurrences.iter().filter(pooled).map(|o| ((o.response - m.response).abs(), p.grasp_cost(o.mu0))),
            );
            if d.is_empty() {
                return None;
            }
            let k = k.min(d.len());
            if k < d.len() {
                d.select_nth_unstable_by(k - 1, |a, b| a.0.total_cmp(&b.0));
            }
            let cost = d[..k].iter().map(|x| x.1).sum::<f64>() / k as f64;
            let bound = f.quality.lower_bound(p.ksd_confidence);
            let tie = if reading.margin_weighted {
                let margin = (m.response - alpha) / (1.0 - alpha).max(f64::MIN_POSITIVE);
                margin * bound.max(0.0)
            } else {
                bound
            };
            Some((cost, tie))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0).then(b.1.total_cmp(&a.1)))
}

/// The lowest Ê(μ0) over the usable features present in the image (None when none is).
pub fn lowest_expected<F>(features: &[LearnedFeature<F>], meas: &[Measurement], p: &LearnerParams) -> Option<f64> {
    meas.iter()
        .filter_map(|m| {
            let f = features.iter().find(|f| f.id == m.id)?;
            f.usable(m.response, p.min_component_points, p.ksd_confidence).then_some(f.expected_mu0?)
        })
        .min_by(f64::total_cmp)
}

/// What a class's score is read from in one image (each `None` when not available or not
/// needed by the rule).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Evidence {
    /// The local quality estimate of its best quality feature present ([`quality_score`]).
    pub quality: Option<f64>,
    /// f*_c was found, with its Ê(μ0) (`Some(None)`: found, without an Ê(μ0)).
    pub best_expected: Option<Option<f64>>,
    /// The lowest Ê(μ0) over its usable features present ([`lowest_expected`]).
    pub lowest_expected: Option<f64>,
    /// The class's absent score ([`super::VisualLearner::absent_score`]).
    pub absent: f64,
}

impl Evidence {
    /// Whether `rule` reads the class's own features here (else it scores the absent score).
    pub fn recognised(&self, rule: ClassChoice) -> bool {
        if rule.by_quality() {
            self.quality.is_some()
        } else {
            self.best_expected.is_some()
        }
    }
}

/// A class's score in an image under `rule` (lower is better). A rule with nothing to read
/// scores the class by `absent`, except that an Ê-based rule with f*_c but no Ê(μ0) scores
/// `mu0_poor`.
pub fn rule_score(rule: ClassChoice, e: &Evidence, mu0_poor: f64) -> f64 {
    match (rule, e.best_expected) {
        (ClassChoice::LocalPoorRate | ClassChoice::LocalMeanMu0, _) => e.quality.unwrap_or(e.absent),
        (_, None) => e.absent,
        (ClassChoice::LowestExpectedMu0, Some(_)) => e.lowest_expected.unwrap_or(mu0_poor),
        (ClassChoice::ExpectedMu0OfBest, Some(best)) => best.unwrap_or(mu0_poor),
    }
}

/// The class to execute from both classes' `scores` and `strength` (the quality-KSD lower
/// bound of the deciding feature, −1 for none) and a fair `coin`: the lower score, on a tie
/// the stronger feature, then the coin. With `coin_decides` (an unrecognised image while the
/// coin rule is on and learning) the coin alone decides.
pub fn choose(scores: [f64; 2], strength: [f64; 2], coin: bool, coin_decides: bool) -> FingerClass {
    let two = if coin_decides {
        coin
    } else {
        scores[0] < scores[1]
            || (scores[0] == scores[1] && (strength[0] > strength[1] || (strength[0] == strength[1] && coin)))
    };
    if two {
        FingerClass::Two
    } else {
        FingerClass::Three
    }
}

/// The μ0 the learner scores a grasp by: μ0 = ∞, a non-finite value or a failed grasp count
/// as `poor`, larger values are capped at it.
pub fn effective_mu0(final_azimuth: Option<f64>, mu0: Option<f64>, poor: f64) -> f64 {
    match final_azimuth {
        Some(t) if t.is_finite() => mu0.filter(|m| m.is_finite()).unwrap_or(poor).clamp(0.0, poor),
        _ => poor,
    }
}

/// (sum, n) as (mean, n), the mean 0 for n = 0.
fn mean_of((sum, n): (f64, u64)) -> (f64, u64) {
    (if n > 0 { sum / n as f64 } else { 0.0 }, n)
}

/// Recomputes [`ClassState::absent_mu0`] and [`ClassState::absent_by_other`]: an instance is
/// covered when some feature that could be chosen now (positive score, a component to predict
/// from; for the quality rules, a quality mean) responded above its α on it. The uncovered
/// ones are split by [`super::Instance::other_recognised`].
pub fn update_absent<F>(cls: &mut ClassState<F>, p: &LearnerParams) {
    cls.uncovered.clear();
    let Some(first) = cls.instances.front().map(|i| i.seq) else {
        cls.absent_mu0 = (0.0, 0);
        cls.absent_by_other = [(0.0, 0); 2];
        return;
    };
    let mut covered = vec![false; cls.instances.len()];
    for f in cls.features.iter_mut() {
        let alpha = if p.class_choice.by_quality() {
            if f.quality_mu0.is_none() {
                continue;
            }
            f.quality.alpha
        } else {
            if f.score(p.ksd_confidence) <= 0.0 || f.offset(p.min_component_points).is_none() {
                continue;
            }
            f.threshold.alpha
        };
        // Only the occurrences above α are visited (a suffix of the feature's response order).
        f.for_each_seq_above(alpha, |seq| {
            if let Some(c) = seq.checked_sub(first).and_then(|k| covered.get_mut(k as usize)) {
                *c = true;
            }
        });
    }
    let mut all = (0.0, 0u64);
    let mut by_other = [(0.0, 0u64); 2];
    for (inst, c) in cls.instances.iter().zip(&covered) {
        if !c {
            if p.absent_score == AbsentScore::NearestByOther {
                cls.uncovered.push(inst.seq);
            }
            let cost = p.grasp_cost(effective_mu0(inst.final_azimuth, inst.mu0, p.mu0_poor));
            all = (all.0 + cost, all.1 + 1);
            let o = &mut by_other[inst.other_recognised as usize];
            *o = (o.0 + cost, o.1 + 1);
        }
    }
    cls.absent_mu0 = mean_of(all);
    cls.absent_by_other = by_other.map(mean_of);
}

#[cfg(test)]
mod tests {
    use super::*;
    use FingerClass::{Three, Two};

    /// Truth table of the score per rule over what is available.
    #[test]
    fn each_rule_reads_its_own_evidence() {
        let (q, b, l, a, poor) = (0.1, 0.2, 0.3, 0.4, 1.0);
        let with =
            |quality, best_expected, lowest_expected| Evidence { quality, best_expected, lowest_expected, absent: a };
        use ClassChoice::*;
        let table = [
            // (evidence, LocalPoorRate / LocalMeanMu0, LowestExpectedMu0, ExpectedMu0OfBest)
            (with(Some(q), Some(Some(b)), Some(l)), q, l, b),
            (with(None, Some(Some(b)), Some(l)), a, l, b),
            (with(Some(q), None, None), q, a, a),
            (with(None, None, None), a, a, a),
            (with(None, Some(None), None), a, poor, poor),
        ];
        for (e, quality, lowest, best) in table {
            assert_eq!(rule_score(LocalPoorRate, &e, poor), quality, "{e:?}");
            assert_eq!(rule_score(LocalMeanMu0, &e, poor), quality, "{e:?}");
            assert_eq!(rule_score(LowestExpectedMu0, &e, poor), lowest, "{e:?}");
            assert_eq!(rule_score(ExpectedMu0OfBest, &e, poor), best, "{e:?}");
        }
    }

    /// A young feature that passed 6 images, each a good grasp (μ0 0.1), and rejected 10, each
    /// poor (0.8): as on `scenes/novel.toml` seed 2, where three-finger features passed 6 of
    /// 6 triangles. Read on an image it passes, its 15 nearest occurrences in response mix the
    /// 6 it passed with 9 it rejected (0.6 poor); read among the occurrences it passed, 0. By
    /// default (`above_threshold_at_test`) a learner reads the first while learning and the
    /// second once frozen; `all_occurrences` reads the first in both phases.
    #[test]
    fn a_feature_is_read_by_the_images_it_passed() {
        use crate::learn::QualityPool::{AboveThreshold, AboveThresholdAtTest, AllOccurrences};
        let mut f = LearnedFeature::new(7, (), 0);
        for seq in 0..16u64 {
            let passed = seq < 6;
            let (r, mu0) = if passed { (0.95 + 0.005 * seq as f64, 0.1) } else { (0.8 + 0.005 * seq as f64, 0.8) };
            f.record(seq, (r, 0.0), None, (Some(0.0), mu0));
        }
        f.quality = crate::learn::ksd::Threshold { alpha: 0.9, ksd: 1.0, n_correct: 6, n_false: 10 };
        f.quality_mu0 = Some(0.1);
        let m = [Measurement { id: 7, response: 0.93, orientation: 0.0, prediction: None }];
        let p = LearnerParams::default();
        assert_eq!(p.quality_pool, AboveThresholdAtTest);
        // (pool, frozen, the estimate)
        let table = [
            (AboveThresholdAtTest, false, 0.6),
            (AboveThresholdAtTest, true, 0.0),
            (AllOccurrences, false, 0.6),
            (AllOccurrences, true, 0.6),
            (AboveThreshold, false, 0.0),
            (AboveThreshold, true, 0.0),
        ];
        for (pool, frozen, want) in table {
            let got = quality_score(std::slice::from_ref(&f), &m, &p, pool.reading(frozen)).map(|s| s.0);
            assert_eq!(got, Some(want), "{pool:?} frozen {frozen}");
        }
        // An image below α reads nothing either way.
        let below = [Measurement { response: 0.89, ..m[0] }];
        for pool in [AboveThresholdAtTest, AllOccurrences, AboveThreshold] {
            assert_eq!(quality_score(std::slice::from_ref(&f), &below, &p, pool.reading(true)), None);
        }
    }

    /// Two features read 0 on an image: an established one (quality-KSD bound 0.8) that the
    /// image passes by a hair, r 0.901 against α 0.9, and a young one (bound 0.3) that it
    /// passes clearly, 0.95 against 0.8. By default the tie goes to the higher bound, 0.8;
    /// margin-weighted to the young one, 0.3 × (0.95 − 0.8)/0.2 = 0.225 against 0.8 × 0.01.
    #[test]
    fn equal_estimates_are_weighed_by_how_clearly_the_image_passes() {
        let feature = |id, alpha, bound: f64| {
            let mut f = LearnedFeature::new(id, (), 0);
            for seq in 0..16u64 {
                f.record(seq, (0.99, 0.0), None, (Some(0.0), 0.1));
            }
            // n_false = 0: the bound is KSD − c √(1/n₁), so KSD = bound + c/4 at n₁ = 16.
            let c = LearnerParams::default().ksd_confidence;
            f.quality = crate::learn::ksd::Threshold { alpha, ksd: bound + c / 4.0, n_correct: 16, n_false: 0 };
            f.quality_mu0 = Some(0.1);
            f
        };
        let feats = [feature(1, 0.9, 0.8), feature(2, 0.8, 0.3)];
        let m = [
            Measurement { id: 1, response: 0.901, orientation: 0.0, prediction: None },
            Measurement { id: 2, response: 0.95, orientation: 0.0, prediction: None },
        ];
        let p = LearnerParams::default();
        let by_bound = quality_score(&feats, &m, &p, QualityReading::default()).unwrap();
        assert_eq!(by_bound.0, 0.0);
        assert!((by_bound.1 - 0.8).abs() < 1e-12, "{by_bound:?}");
        let weighed = QualityReading { above_alpha: true, margin_weighted: true };
        let by_weight = quality_score(&feats, &m, &p, weighed).unwrap();
        assert_eq!(by_weight.0, 0.0);
        assert!((by_weight.1 - 0.225).abs() < 1e-12, "{by_weight:?}");
    }

    /// Truth table of the decision.
    #[test]
    fn the_lower_score_wins_then_the_stronger_feature_then_the_coin() {
        let table = [
            // (scores, strength, coin, coin_decides, class)
            ([0.1, 0.2], [-1.0, 0.9], false, false, Two),
            ([0.3, 0.2], [0.9, -1.0], true, false, Three),
            ([0.2, 0.2], [0.5, 0.1], false, false, Two),
            ([0.2, 0.2], [0.1, 0.5], true, false, Three),
            ([0.2, 0.2], [0.5, 0.5], true, false, Two),
            ([0.2, 0.2], [0.5, 0.5], false, false, Three),
            ([0.1, 0.9], [0.9, -1.0], false, true, Three),
            ([0.9, 0.1], [-1.0, 0.9], true, true, Two),
        ];
        for (scores, strength, coin, coin_decides, want) in table {
            assert_eq!(
                choose(scores, strength, coin, coin_decides),
                want,
                "{scores:?} {strength:?} {coin} {coin_decides}"
            );
        }
    }

    /// The absent score splits the uncovered grasps by what the other class saw when each was
    /// chosen: a three-finger class that was poor on the cubes the two-finger class
    /// recognises and good on the triangles it does not is scored 0 on an image the
    /// two-finger class does not recognise, 0.8 on one it does, and 0.5 under `own_features`.
    #[test]
    fn the_absent_score_is_read_on_images_the_other_class_saw_alike() {
        use crate::learn::state::Instance;
        use crate::learn::{AbsentScore, VisualLearner};
        let grasp = Instance::converged;
        for rule in [AbsentScore::ByOtherClass, AbsentScore::OwnFeatures] {
            let p = LearnerParams { absent_score: rule, ..LearnerParams::default() };
            let mut learner = VisualLearner::<()>::new(p.clone()).unwrap();
            let three = &mut learner.classes[Three.index()];
            // 6 poor grasps of recognised cubes, 6 good ones of unrecognised triangles, 2 good
            // and 2 poor of recognised ones.
            let mixed = [(0.1, true), (0.9, true), (0.2, true), (0.7, true)];
            for (k, (mu0, seen)) in [(0.8, true); 6].into_iter().chain([(0.1, false); 6]).chain(mixed).enumerate() {
                three.instances.push_back(grasp(k as u64, mu0, seen));
            }
            three.grasps = three.instances.len() as u64;
            update_absent(three, &p);
            assert_eq!(three.absent_mu0, (0.5, 16));
            assert_eq!(three.absent_by_other, [(0.0, 6), (0.8, 10)]);
            let (silent, seen) = (learner.absent_score(Three, false), learner.absent_score(Three, true));
            match rule {
                AbsentScore::ByOtherClass => assert_eq!((silent, seen), (0.0, 0.8)),
                // (`nearest_by_other` falls back to this when the other class reads nothing.)
                AbsentScore::OwnFeatures | AbsentScore::NearestByOther => assert_eq!((silent, seen), (0.5, 0.5)),
            }
            // No grasp in a bucket: the score falls back to every uncovered grasp.
            let two = &mut learner.classes[Two.index()];
            two.instances.push_back(grasp(0, 0.9, true));
            two.grasps = 1;
            update_absent(two, &p);
            assert_eq!(learner.absent_score(Two, false), 1.0);
        }
    }

    /// With `absent_prior_grasps = 15` a split holding one good grasp does not decide the
    /// class (seed 2 of the novel scene: one good two-finger grasp on an image the
    /// three-finger class recognised scored the two-finger class 0 on every such image, and
    /// it took 42 of 42 test triangles): shrunk toward its pool of 61 grasps (0.44 poor), it
    /// scores 15 × 0.44 / 16 = 0.4125. By default (0) it scores its own 0.
    #[test]
    fn a_split_of_one_grasp_stays_near_its_pool() {
        use crate::learn::VisualLearner;
        let p = LearnerParams { absent_prior_grasps: 15, ..LearnerParams::default() };
        let mut learner = VisualLearner::<()>::new(p).unwrap();
        let two = &mut learner.classes[Two.index()];
        two.grasps = 303;
        two.absent_mu0 = (0.44, 61);
        two.absent_by_other = [(0.45, 60), (0.0, 1)];
        let s = learner.absent_score(Two, true);
        assert!((s - 15.0 * 0.44 / 16.0).abs() < 1e-12, "{s}");
        // The well-sampled split keeps nearly its own mean: (60 × 0.45 + 15 × 0.44) / 75.
        assert!((learner.absent_score(Two, false) - 0.448).abs() < 1e-12);
        learner.params.absent_prior_grasps = 0;
        assert_eq!(learner.absent_score(Two, true), 0.0);
    }

    #[test]
    fn effective_mu0_caps_and_counts_failures_as_poor() {
        assert_eq!(effective_mu0(Some(0.0), Some(0.3), 1.0), 0.3);
        assert_eq!(effective_mu0(Some(0.0), Some(7.0), 1.0), 1.0);
        assert_eq!(effective_mu0(Some(0.0), None, 1.0), 1.0);
        assert_eq!(effective_mu0(None, Some(0.1), 1.0), 1.0);
        assert_eq!(effective_mu0(Some(f64::NAN), Some(0.1), 1.0), 1.0);
    }
}
