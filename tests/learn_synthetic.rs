//! The visual learner on a synthetic grasping task with a toy feature space.
//!
//! An "image" is a set of points, each with a descriptor (unit vector) and an orientation.
//! Object type A (needs two fingers) and type B (needs three) each show one point with a
//! characteristic descriptor, oriented at the object's azimuth φ; the correct hand angle is
//! φ + a type-specific offset. Clutter points have random descriptors and orientations.
//! Features are descriptor prototypes sampled from image points (value = best cosine
//! similarity, orientation of the best point); expansion adds a second prototype from another
//! point (value = min of the two best similarities).

use preshape::learn::von_mises::{circular_distance, folded_distance, wrap};
use preshape::learn::{
    AbsentScore, AzimuthFold, ClassChoice, FeatureSpace, FingerClass, GraspRecord, LearnerParams, QualityNeighbourhood,
    QualityPool, Recommendation, Unrecognised, VisualLearner,
};
use preshape::rng::{standard_normal, stream, PreshapeRng, Stage};
use rand::RngExt;
use serde::{Deserialize, Serialize};

const D: usize = 6;
const OFFSETS: [f64; 2] = [0.7, -1.2];
const RIGHT_CLASS: [FingerClass; 2] = [FingerClass::Two, FingerClass::Three];

struct Point {
    desc: [f64; D],
    orientation: f64,
}

struct Image {
    points: Vec<Point>,
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
struct Proto(Vec<[f64; D]>);

struct Toy;

fn cos_sim(a: &[f64; D], b: &[f64; D]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>().max(0.0)
}

fn unit(rng: &mut PreshapeRng) -> [f64; D] {
    let mut v = [0.0; D];
    v.iter_mut().for_each(|x| *x = standard_normal(rng));
    let n = v.iter().map(|x| x * x).sum::<f64>().sqrt();
    v.map(|x| x / n)
}

fn characteristic(t: usize) -> [f64; D] {
    let mut v = [0.0; D];
    v[t] = 1.0;
    v
}

impl Toy {
    fn best(&self, p: &[f64; D], image: &Image, skip: Option<usize>) -> Option<(usize, f64)> {
        image
            .points
            .iter()
            .enumerate()
            .filter(|(i, _)| Some(*i) != skip)
            .map(|(i, q)| (i, cos_sim(p, &q.desc)))
            .max_by(|a, b| a.1.total_cmp(&b.1))
    }
}

impl FeatureSpace for Toy {
    type Feature = Proto;
    type Image = Image;

    fn evaluate(&self, f: &Proto, image: &Image) -> Option<(f64, f64)> {
        let (i, s) = self.best(&f.0[0], image, None)?;
        let v = f.0[1..].iter().map(|p| self.best(p, image, Some(i)).map_or(0.0, |b| b.1)).fold(s, f64::min);
        Some((v, image.points[i].orientation))
    }

    fn sample(&self, image: &Image, rng: &mut PreshapeRng) -> Option<Proto> {
        if image.points.is_empty() {
            return None;
        }
        Some(Proto(vec![image.points[rng.random_range(0..image.points.len())].desc]))
    }

    fn expand(&self, f: &Proto, image: &Image, rng: &mut PreshapeRng) -> Option<Proto> {
        let (i, _) = self.best(&f.0[0], image, None)?;
        if image.points.len() < 2 || f.0.len() >= 3 {
            return None;
        }
        let mut j = rng.random_range(0..image.points.len() - 1);
        if j >= i {
            j += 1;
        }
        let mut parts = f.0.clone();
        parts.push(image.points[j].desc);
        Some(Proto(parts))
    }
}

/// One trial's world: object type, its azimuth, the image.
fn world(seed: u64, trial: u64) -> (usize, f64, Image) {
    let mut rng = stream(seed, trial, Stage::Object);
    let t = rng.random_range(0..2usize);
    let phi = wrap(rng.random::<f64>() * std::f64::consts::TAU);
    let mut desc = characteristic(t);
    desc.iter_mut().for_each(|x| *x += 0.05 * standard_normal(&mut rng));
    let n = desc.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut points =
        vec![Point { desc: desc.map(|x| x / n), orientation: wrap(phi + 0.03 * standard_normal(&mut rng)) }];
    for _ in 0..5 {
        let d = unit(&mut rng);
        points.push(Point { desc: d, orientation: wrap(rng.random::<f64>() * std::f64::consts::TAU) });
    }
    let k = rng.random_range(0..points.len());
    points.swap(0, k);
    (t, phi, Image { points })
}

/// Simulated haptic outcome: converges to the correct angle (3 % failures); μ0 low for the right class.
fn grasp(seed: u64, trial: u64, t: usize, phi: f64, class: FingerClass, azimuth: f64) -> GraspRecord {
    let mut rng = stream(seed, trial, Stage::Controller);
    let right = wrap(phi + OFFSETS[t]);
    let failed = rng.random::<f64>() < 0.03;
    let base = if class == RIGHT_CLASS[t] { 0.15 } else { 0.6 };
    let mu0 = base + 0.05 * rng.random::<f64>() + 0.1 * (circular_distance(azimuth, right) > 0.5) as u8 as f64;
    GraspRecord {
        class,
        azimuth,
        final_azimuth: (!failed).then(|| wrap(right + 0.03 * standard_normal(&mut rng))),
        mu0: (!failed).then_some(mu0),
        probes: 3,
    }
}

/// One recommend → grasp → learn cycle; returns (recommendation, executed azimuth, type, φ).
fn step(learner: &mut VisualLearner<Proto>, seed: u64, trial: u64) -> (Recommendation, f64, usize, f64) {
    let (t, phi, image) = world(seed, trial);
    let mut cue = stream(seed, trial, Stage::Cue);
    let rec = learner.recommend(&Toy, &image, &mut cue);
    let azimuth = rec.azimuth.unwrap_or_else(|| wrap(cue.random::<f64>() * std::f64::consts::TAU));
    let g = grasp(seed, trial, t, phi, rec.class, azimuth);
    let mut lr = stream(seed, trial, Stage::Learn);
    learner.learn(&Toy, &image, &rec, &g, &mut lr);
    (rec, azimuth, t, phi)
}

/// Angles are compared modulo the symmetry of the grasp the learner models (π for two
/// fingers, 2π/3 for three; a full circle with `azimuth_fold = "full_circle"`): a hand turned by
/// that period makes the same contacts.
#[test]
fn learns_angles_and_finger_classes() {
    let trials = 400;
    for (seed, symmetric) in (1u64..=10).map(|s| (s, true)).chain((1u64..=4).map(|s| (s, false))) {
        let azimuth_fold = if symmetric { AzimuthFold::HandSymmetry } else { AzimuthFold::FullCircle };
        let params = LearnerParams { azimuth_fold, ..LearnerParams::default() };
        let mut learner = VisualLearner::new(params).unwrap();
        let (mut good_angle, mut good_class, mut counted) = (0, [0, 0], [0, 0]);
        for trial in 0..trials {
            if trial == 300 {
                learner.set_frozen(true);
            }
            let (rec, azimuth, t, phi) = step(&mut learner, seed, trial);
            if trial >= 300 {
                let right = wrap(phi + OFFSETS[t]);
                let fold = learner.fold(rec.class);
                if rec.azimuth.is_some() && folded_distance(azimuth, right, fold) < learner.t_delta_theta() {
                    good_angle += 1;
                }
                counted[t] += 1;
                good_class[t] += (rec.class == RIGHT_CLASS[t]) as usize;
            }
        }
        let n = (trials - 300) as f64;
        let sizes = [learner.features(FingerClass::Two).len(), learner.features(FingerClass::Three).len()];
        assert!(
            good_angle as f64 >= 0.9 * n,
            "seed {seed} ({symmetric}): angle right in {good_angle}/{n}, sets {sizes:?}"
        );
        for t in 0..2 {
            assert!(
                good_class[t] as f64 >= 0.9 * counted[t] as f64,
                "seed {seed} ({symmetric}) type {t}: {good_class:?}/{counted:?}"
            );
        }
        assert!(sizes.iter().all(|&s| s <= learner.params.feature_cap));
        // The most used feature of each class models that class's object offset.
        let all = learner.summaries();
        for (t, class) in RIGHT_CLASS.iter().enumerate() {
            let top = all.iter().filter(|s| s.class == *class).max_by_key(|s| (s.times_chosen, s.id)).unwrap();
            let fold = learner.fold(*class);
            assert!(folded_distance(top.offset.unwrap(), OFFSETS[t], fold) < 5f64.to_radians(), "{top:?}");
            if !symmetric {
                assert!(circular_distance(top.offset.unwrap(), OFFSETS[t]) < 5f64.to_radians(), "{top:?}");
            }
        }
    }
}

#[test]
fn both_classes_are_explored() {
    let mut learner = VisualLearner::new(LearnerParams::default()).unwrap();
    let mut used = [0usize; 2];
    for trial in 0..20 {
        let (rec, ..) = step(&mut learner, 9, trial);
        used[rec.class.index()] += 1;
    }
    assert!(used[0] >= 3 && used[1] >= 3, "{used:?}");
    // An untried class scores 0 and is tried next, whatever the coin says.
    let mut fresh = VisualLearner::<Proto>::new(LearnerParams::default()).unwrap();
    let (_, _, image) = world(9, 0);
    let rec = fresh.recommend(&Toy, &image, &mut stream(9, 0, Stage::Cue));
    assert_eq!(rec.scores, [0.0, 0.0]);
    let g = GraspRecord { class: rec.class, azimuth: 0.0, final_azimuth: Some(1.0), mu0: Some(0.4), probes: 1 };
    fresh.learn(&Toy, &image, &rec, &g, &mut stream(9, 0, Stage::Learn));
    fresh.set_frozen(true); // no ε-exploration: the score rule alone
    for k in 0..10 {
        let next = fresh.recommend(&Toy, &image, &mut stream(9, k, Stage::Cue));
        assert_ne!(next.class, rec.class);
        assert!(next.azimuth.is_none());
    }
}

#[test]
fn restored_learner_decides_identically() {
    let seed = 4;
    let mut a = VisualLearner::new(LearnerParams::default()).unwrap();
    for trial in 0..120 {
        step(&mut a, seed, trial);
    }
    let json = serde_json::to_string(&a).unwrap();
    let mut b: VisualLearner<Proto> = serde_json::from_str(&json).unwrap();
    assert_eq!(a, b);
    for trial in 120..170 {
        let (ra, za, ..) = step(&mut a, seed, trial);
        let (rb, zb, ..) = step(&mut b, seed, trial);
        assert_eq!(ra, rb, "trial {trial}");
        assert_eq!(za.to_bits(), zb.to_bits());
    }
    assert_eq!(a, b);
}

#[test]
fn frozen_learner_does_not_change() {
    let mut a = VisualLearner::new(LearnerParams::default()).unwrap();
    for trial in 0..60 {
        step(&mut a, 5, trial);
    }
    a.set_frozen(true);
    let before = a.clone();
    for trial in 60..80 {
        step(&mut a, 5, trial);
    }
    assert_eq!(a, before);
}

#[test]
fn feature_sets_and_instance_lists_stay_bounded() {
    let params = LearnerParams {
        feature_cap: 8,
        instance_cap: 40,
        prune_period: 10,
        prune_min_age: 20,
        ..LearnerParams::default()
    };
    let mut learner = VisualLearner::new(params).unwrap();
    let mut added = 0;
    for trial in 0..200 {
        let before: usize = FingerClass::ALL.iter().map(|&c| learner.features(c).len()).sum();
        step(&mut learner, 6, trial);
        let after: usize = FingerClass::ALL.iter().map(|&c| learner.features(c).len()).sum();
        added += after.saturating_sub(before);
        for c in FingerClass::ALL {
            let state = &learner.classes[c.index()];
            assert!(state.features.len() <= 8, "{}", state.features.len());
            assert!(state.instances.len() <= 40);
            let oldest = state.instances.front().map_or(0, |i| i.seq);
            assert!(state
                .features
                .iter()
                .all(|f| f.occurrences.len() <= 40 && f.occurrences.iter().all(|o| o.seq >= oldest)));
        }
    }
    assert!(added > 10, "the learner kept adding features: {added}");
    // The summaries serialise and parse back unchanged.
    let summaries = learner.summaries();
    let json = serde_json::to_string(&summaries).unwrap();
    let back: Vec<preshape::learn::FeatureSummary<Proto>> = serde_json::from_str(&json).unwrap();
    assert_eq!(back, summaries);
}

/// A recommendation measures every feature of the class it recommends, and of the other class
/// every feature that could have changed it: a feature left out is neither usable-present
/// (positive score, a component, f_f > α_f) nor quality-present (a quality mean and f_f above
/// the quality threshold). Learning a grasp of the other class measures the rest and learns
/// as if everything had been measured.
#[test]
fn recommendations_measure_what_can_matter() {
    let mut left_out = 0;
    for (name, p) in rule_sets() {
        left_out += measured_what_can_matter(&p, name);
    }
    assert!(left_out > 0, "no feature was left out: the test tests nothing");
}

/// The default rules, each other class-choice rule, the coin for unrecognised images, the
/// all-features quality neighbourhood, the nearest-by-other absent score, and the dissertation's rules throughout.
fn rule_sets() -> Vec<(&'static str, LearnerParams)> {
    let d = LearnerParams::default;
    // Ê(μ0) reads no quality estimate, so it takes the pool of all occurrences.
    let rule = |class_choice: ClassChoice| {
        let pool = if class_choice.by_quality() { d().quality_pool } else { QualityPool::AllOccurrences };
        LearnerParams { class_choice, quality_pool: pool, ..d() }
    };
    vec![
        ("default", d()),
        ("local_mean_mu0", rule(ClassChoice::LocalMeanMu0)),
        ("lowest_expected_mu0", rule(ClassChoice::LowestExpectedMu0)),
        ("expected_mu0_of_best", rule(ClassChoice::ExpectedMu0OfBest)),
        ("coin", LearnerParams { unrecognised: Unrecognised::Coin, ..d() }),
        (
            "all_features",
            LearnerParams {
                quality_neighbourhood: QualityNeighbourhood::AllFeatures,
                quality_pool: QualityPool::AllOccurrences,
                ..d()
            },
        ),
        ("nearest_by_other", LearnerParams { absent_score: AbsentScore::NearestByOther, ..d() }),
        ("dissertation_literal", LearnerParams::dissertation_literal()),
    ]
}

/// [`recommendations_measure_what_can_matter`] under the rules `p`; returns how many features
/// were left out.
fn measured_what_can_matter(p: &LearnerParams, name: &str) -> usize {
    let mut learner = VisualLearner::new(p.clone()).unwrap();
    for trial in 0..150 {
        step(&mut learner, 8, trial);
    }
    let mut left_out = 0;
    for trial in 150..190 {
        let (_, _, image) = world(8, trial);
        let rec = learner.recommend(&Toy, &image, &mut stream(8, trial, Stage::Cue));
        for c in FingerClass::ALL {
            let measured: Vec<u64> = rec.measurements[c.index()].iter().map(|m| m.id).collect();
            for f in learner.features(c) {
                let full = Toy.evaluate(&f.feature, &image);
                if measured.contains(&f.id) {
                    let m = rec.measurements[c.index()].iter().find(|m| m.id == f.id).unwrap();
                    assert_eq!(Some((m.response, m.orientation)), full);
                    continue;
                }
                assert!(rec.unmeasured[c.index()].contains(&f.id) || full.is_none());
                assert_ne!(c, rec.class, "the recommended class is measured in full");
                left_out += 1;
                let Some((r, _)) = full else { continue };
                assert!(!f.usable(r, p.min_component_points, p.ksd_confidence), "{name} {trial}: feature {}", f.id);
                assert!(f.quality_mu0.is_none() || r <= f.quality.alpha, "{name} {trial}: feature {}", f.id);
            }
        }
        // A grasp of the other class learns from all of that class's features.
        let other = FingerClass::ALL[1 - rec.class.index()];
        let g = GraspRecord { class: other, azimuth: 0.3, final_azimuth: Some(0.4), mu0: Some(0.2), probes: 2 };
        let mut a = learner.clone();
        a.learn(&Toy, &image, &rec, &g, &mut stream(8, trial, Stage::Learn));
        let mut full = rec.clone();
        let feats = learner.features(other);
        full.measurements[other.index()] = feats
            .iter()
            .filter_map(|f| {
                let (response, orientation) = Toy.evaluate(&f.feature, &image)?;
                Some(preshape::learn::Measurement {
                    id: f.id,
                    response,
                    orientation,
                    prediction: f.predict(orientation, p.min_component_points),
                })
            })
            .collect();
        full.unmeasured[other.index()].clear();
        let mut b = learner.clone();
        b.learn(&Toy, &image, &full, &g, &mut stream(8, trial, Stage::Learn));
        assert_eq!(a, b, "{name} trial {trial}");
    }
    left_out
}

/// Every rule set learns within its caps, and a learner restored from its state decides as
/// the original does.
#[test]
fn every_rule_set_learns_within_its_caps_and_restores_exactly() {
    for (name, p) in rule_sets() {
        let mut learner = VisualLearner::new(LearnerParams { feature_cap: 8, instance_cap: 60, ..p }).unwrap();
        for trial in 0..160 {
            step(&mut learner, 4, trial);
        }
        let sizes = FingerClass::ALL.map(|c| learner.features(c).len());
        // (The dissertation's rules without ε-exploration may never try one class on-line.)
        assert!(sizes.iter().all(|&n| n <= 8) && sizes.iter().sum::<usize>() > 0, "{name}: {sizes:?}");
        let mut restored: VisualLearner<Proto> =
            serde_json::from_str(&serde_json::to_string(&learner).unwrap()).unwrap();
        assert_eq!(restored, learner, "{name}");
        for trial in 160..180 {
            let a = step(&mut learner, 4, trial).0;
            let b = step(&mut restored, 4, trial).0;
            assert_eq!(a, b, "{name} trial {trial}");
        }
    }
}

/// A world of type A (its characteristic point; two fingers good, three poor) and type C (no
/// characteristic point, clutter only; three fingers good, two good on three in four): the
/// images the two-finger features do not recognise are C's. Returns (type, image, μ0 of the
/// two classes, the final hand azimuth the controller converges to).
fn world_with_unrecognisable(seed: u64, trial: u64) -> (usize, Image, [f64; 2], f64) {
    let mut rng = stream(seed, trial, Stage::Object);
    let t = rng.random_range(0..2usize);
    let phi = wrap(rng.random::<f64>() * std::f64::consts::TAU);
    let mut points = Vec::new();
    if t == 0 {
        points.push(Point { desc: characteristic(0), orientation: phi });
    }
    // Clutter has no component along A's characteristic direction.
    while points.len() < 6 {
        let mut d = unit(&mut rng);
        d[0] = 0.0;
        let n = d.iter().map(|x| x * x).sum::<f64>().sqrt();
        points.push(Point { desc: d.map(|x| x / n), orientation: wrap(rng.random::<f64>() * std::f64::consts::TAU) });
    }
    let mu0 = if t == 0 { [0.15, 0.6] } else { [if rng.random::<f64>() < 0.75 { 0.15 } else { 0.6 }, 0.15] };
    (t, Image { points }, mu0, wrap(phi + OFFSETS[0]))
}

/// Where neither class's features recognise an image, a class is judged by its grasps of such
/// images (`absent_score = "by_other_class"`): the three-finger class, poor on the A objects it
/// was sent to by exploration, wins the C objects, which it always grasps well and two fingers
/// grasp well three times in four. Tested after 400 learning episodes on six seeds, against
/// the previous rule (`"own_features"`); the split helps, but does not always win, and
/// `"nearest_by_other"` (the other class's readings instead of one bit) helps more. All three
/// run under the default quality pool (the frozen learner reads each feature by the images it
/// passed).
#[test]
fn a_silent_class_is_judged_on_images_like_this_one() {
    let run = |absent_score, seed: u64| {
        let p = LearnerParams { absent_score, ..LearnerParams::default() };
        let mut learner = VisualLearner::new(p).unwrap();
        let mut right = [[0usize; 2]; 2];
        for trial in 0..500 {
            if trial == 400 {
                learner.set_frozen(true);
            }
            let (t, image, mu0, theta_h) = world_with_unrecognisable(seed, trial);
            let mut cue = stream(seed, trial, Stage::Cue);
            let rec = learner.recommend(&Toy, &image, &mut cue);
            let azimuth = rec.azimuth.unwrap_or_else(|| wrap(cue.random::<f64>() * std::f64::consts::TAU));
            let m = mu0[rec.class.index()];
            let g = GraspRecord { class: rec.class, azimuth, final_azimuth: Some(theta_h), mu0: Some(m), probes: 3 };
            learner.learn(&Toy, &image, &rec, &g, &mut stream(seed, trial, Stage::Learn));
            if trial >= 400 {
                right[t][0] += (rec.class == [FingerClass::Two, FingerClass::Three][t]) as usize;
                right[t][1] += 1;
            }
        }
        right.map(|[k, n]| k as f64 / n as f64)
    };
    let (mut by_other, mut own, mut nearest) = (Vec::new(), Vec::new(), Vec::new());
    for seed in 1..=6 {
        by_other.push(run(AbsentScore::ByOtherClass, seed));
        own.push(run(AbsentScore::OwnFeatures, seed));
        nearest.push(run(AbsentScore::NearestByOther, seed));
    }
    eprintln!(
        "right class (A, C) per seed: by_other_class {by_other:?}, own_features {own:?}, nearest_by_other {nearest:?}"
    );
    let mean_c = |r: &[[f64; 2]]| r.iter().map(|x| x[1]).sum::<f64>() / r.len() as f64;
    assert!(by_other.iter().chain(&own).chain(&nearest).all(|r| r[0] >= 0.9), "A: {by_other:?} {own:?} {nearest:?}");
    // Scored over all its uncovered grasps, three fingers carry their explored grasps of A and
    // lose the C objects on three seeds of six (0.43 of them on average; 0.35 when the frozen
    // learner read every occurrence, `quality_pool = "all_occurrences"`); split by what the
    // other class saw, they win every C on two seeds and most on two more (0.66, 0.65). What
    // is left: grasps taken before the two-finger class recognised anything count as
    // "silent", and those include explored grasps of A (on seed 2 enough to lose every C).
    assert!(mean_c(&by_other) >= mean_c(&own) + 0.2, "{own:?} against {by_other:?}");
    assert!(by_other.iter().filter(|r| r[1] >= 0.9).count() >= 2, "{by_other:?}");
    // Judged by the grasps nearest in what the two-finger features read (`nearest_by_other`),
    // the early explored grasps of A no longer sit beside the C images: three fingers win
    // 0.97 of the C objects on average (0.89 on the worst seed; 0.875 and 0.49 with every
    // occurrence read), against 0.66.
    assert!(mean_c(&nearest) >= mean_c(&by_other) + 0.15, "{by_other:?} against {nearest:?}");
}
