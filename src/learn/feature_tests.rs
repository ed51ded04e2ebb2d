//! Unit tests of `learn::feature` (a file of their own to keep `feature.rs` short).

use super::*;
use crate::learn::von_mises::sample;
use crate::learn::LearnerParams;
use crate::rng::{stream, Stage};
use rand::RngExt;

/// A three-finger feature whose hand offset is 0.4 rad modulo 2π/3: θ_H is drawn at any
/// of the three equivalent azimuths, yet one component models it and predictions land
/// within a few degrees of an equivalent.
#[test]
fn folded_offsets_need_one_component() {
    let p = LearnerParams::default();
    let mut rng = stream(3, 0, Stage::Learn);
    let mut f = LearnedFeature::new(0, (), 0).with_fold(3);
    for seq in 0..90u64 {
        let theta_f: f64 = rng.random::<f64>() * std::f64::consts::TAU;
        let k = (seq % 3) as f64;
        let theta_h = wrap(theta_f + 0.4 + k * std::f64::consts::TAU / 3.0 + sample(0.0, 400.0, &mut rng));
        let pred = f.predict(theta_f, p.min_component_points);
        f.record(seq, (0.9, theta_f), pred, (Some(theta_h), 0.1));
        f.refit(p.t_delta_theta(0), &p, &mut rng);
    }
    assert!(f.threshold.ksd > 0.5, "{:?}", f.threshold);
    let off = f.hand_offset(p.min_component_points).unwrap();
    assert!(folded_distance(off, 0.4, 3) < 3f64.to_radians(), "{off}");
    let correct = f.occurrences.iter().filter(|o| o.error.is_some_and(|e| e < 10f64.to_radians())).count();
    assert!(correct >= 75, "{correct}");
}

/// Quality threshold: responses above 0.8 come with good grasps (μ0 0.1), below with poor
/// ones (1.0); α lands between and the quality mean is that of the good grasps. Without a
/// single poor grasp the feature says nothing.
#[test]
fn quality_threshold_separates_good_from_poor() {
    let p = LearnerParams::default();
    let mut rng = stream(4, 0, Stage::Learn);
    let mut f = LearnedFeature::new(0, (), 0).with_fold(2);
    let mut only_good = LearnedFeature::new(1, (), 0).with_fold(2);
    for seq in 0..60u64 {
        let good = seq % 2 == 0;
        let r = if good { 0.85 + 0.1 * rng.random::<f64>() } else { 0.5 + 0.25 * rng.random::<f64>() };
        let mu0 = if good { 0.1 } else { 1.0 };
        f.record(seq, (r, 0.0), None, (Some(0.3), mu0));
        only_good.record(seq, (0.9, 0.0), None, (Some(0.3), 0.1));
    }
    f.refit(p.t_delta_theta(0), &p, &mut rng);
    only_good.refit(p.t_delta_theta(0), &p, &mut rng);
    assert!(f.quality.alpha > 0.75 && f.quality.alpha < 0.85, "{:?}", f.quality);
    assert!((f.quality.ksd - 1.0).abs() < 1e-12);
    assert!((f.quality_mu0.unwrap() - 0.1).abs() < 1e-12);
    assert!(only_good.quality_mu0.is_none());
}

/// The incrementally kept response order and the refit memo change nothing: a feature
/// refitted after every record/expiry equals one rebuilt from its serialized occurrences
/// (no cache) and refitted with the same random stream, and a repeated refit is a no-op.
#[test]
fn cached_order_and_memo_match_a_fresh_refit() {
    let p = LearnerParams::default();
    let mut rng = stream(7, 0, Stage::Learn);
    let mut f = LearnedFeature::new(0, (), 0).with_fold(2);
    for seq in 0..200u64 {
        let r: f64 = (rng.random::<f64>() * 20.0).floor() / 20.0; // ties in the responses
        let theta_f: f64 = rng.random::<f64>() * std::f64::consts::TAU;
        let theta_h = if r > 0.6 { wrap(theta_f + 0.3 + sample(0.0, 200.0, &mut rng)) } else { theta_f + 2.0 * r };
        let pred = f.predict(theta_f, p.min_component_points);
        f.record(seq, (r, theta_f), pred, (Some(theta_h), if r > 0.6 { 0.1 } else { 0.8 }));
        f.forget_before(seq.saturating_sub(120));
        let mut fresh: LearnedFeature<()> = serde_json::from_str(&serde_json::to_string(&f).unwrap()).unwrap();
        let (mut r1, mut r2) = (rng.clone(), rng.clone());
        f.refit(p.t_delta_theta(0), &p, &mut r1);
        fresh.refit(p.t_delta_theta(0), &p, &mut r2);
        assert_eq!(serde_json::to_string(&f).unwrap(), serde_json::to_string(&fresh).unwrap(), "seq {seq}");
        assert_eq!(r1, r2, "random streams diverged at seq {seq}");
        let before = serde_json::to_string(&f).unwrap();
        let mut r3 = r1.clone();
        f.refit(p.t_delta_theta(0), &p, &mut r1);
        fresh.refit(p.t_delta_theta(0), &p, &mut r3);
        assert_eq!(serde_json::to_string(&f).unwrap(), serde_json::to_string(&fresh).unwrap(), "seq {seq}");
        assert!(f.memo.is_none() || serde_json::to_string(&f).unwrap() == before);
        rng = r1;
    }
    assert!(f.threshold.ksd > 0.0 && f.quality.ksd > 0.0);
}
