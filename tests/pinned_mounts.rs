//! Pinning the fingers' mounts while the palm is still (`hand.pin_mounts`, `world::mounts`)
//! is a change of algebra, not of physics: the same blind grasps, run with the mounts pinned
//! and with them dynamic throughout, reach the same μ0 and the same lift verdicts. (Probing is
//! chaotic, so a rare grasp takes another path after a last-bit difference; over 1,000 novel
//! grasps the two gave the same good, held and shove rates: docs/physics.md, "Pinned mounts".)

use preshape::cue::{Blind, Cue};
use preshape::experiment::episode::{Phase, Pipeline};
use preshape::learn::FingerClass;
use preshape::object::Category;
use preshape::rng::Stage;

/// (μ0, capped at 10 where none was found, and held) of `n` blind grasps of each original category with each finger class.
fn grasps(pin: bool, seed: u64, n: u64) -> Vec<(f64, Option<bool>)> {
    let set = vec![format!("hand.pin_mounts={pin}")];
    let scene = preshape::experiment::inputs::load_scene(None, &set).unwrap();
    let p = Pipeline::new(&scene, seed).unwrap();
    let mut out = Vec::new();
    for cat in [Category::Cube, Category::Triangle, Category::Cylinder] {
        for class in [FingerClass::Two, FingerClass::Three] {
            for i in 0..n {
                let trial = p.trial(Phase::Train.key(i), Some(cat));
                let d = Blind { class }.recommend(&trial.view(), &mut p.rng(trial.key, Stage::Cue));
                let r = p.grasp(&trial, &d.preshape).unwrap();
                out.push((r.outcome.mu0.unwrap_or(f64::INFINITY).min(10.0), r.lift.as_ref().map(|l| l.held)));
            }
        }
    }
    out
}

/// 24 grasps each way: the median μ0 difference is under 0.005 and at most two grasps differ
/// by more than 0.02 or in their lift verdict (measured on this seed: median 0.0005, one grasp 0.055 apart).
#[test]
fn pinned_mounts_give_the_grasps_of_dynamic_mounts() {
    let pinned = grasps(true, 5, 4);
    let dynamic = grasps(false, 5, 4);
    let mut diffs: Vec<f64> = pinned.iter().zip(&dynamic).map(|(a, b)| (a.0 - b.0).abs()).collect();
    let apart = pinned.iter().zip(&dynamic).filter(|(a, b)| (a.0 - b.0).abs() > 0.02 || a.1 != b.1).count();
    diffs.sort_by(f64::total_cmp);
    let median = diffs[diffs.len() / 2];
    assert!(median < 0.005, "median μ0 difference {median}");
    assert!(apart <= 2, "{apart} of {} grasps differ in μ0 by more than 0.02 or in their lift verdict", diffs.len());
    let held = pinned.iter().filter(|g| g.1 == Some(true)).count();
    assert!(held >= 4, "only {held} pinned grasps were held: the lift did not run");
}
