//! Ending the lift test early (`hand.lift_early_exit`, `world::lift_exit`) gives the same
//! verdict as the full hold, and does end lifts early, both by a slide (a failed lift) and by
//! a whole window at rest (a held one), on cubes, triangles and cylinders at low and high
//! friction.

use preshape::cue::{Blind, Cue};
use preshape::experiment::episode::{Phase, Pipeline};
use preshape::haptics::run_grasp;
use preshape::learn::FingerClass;
use preshape::object::Category;
use preshape::rng::Stage;
use preshape::world::{GraspWorld, LiftOutcome};

/// Runs grasp `k` of `cat` and its lift under `sets`; the lift's outcome and its steps.
fn lift(sets: &[String], k: u64, cat: Category) -> Option<(LiftOutcome, u64)> {
    let scene = preshape::experiment::inputs::load_scene(None, sets).unwrap();
    let p = Pipeline::new(&scene, 31).unwrap();
    let class = if k.is_multiple_of(2) { FingerClass::Two } else { FingerClass::Three };
    let trial = p.trial(Phase::Train.key(k), Some(cat));
    let d = Blind { class }.recommend(&trial.view(), &mut p.rng(trial.key, Stage::Cue));
    let mut w = GraspWorld::new(&trial.object, &p.hand, &scene.hand, p.rng(trial.key, Stage::Sensor)).unwrap();
    let out = run_grasp(&mut w, &p.plan(&trial, &d.preshape), &scene.controller);
    if out.contacts.len() < 2 {
        return None;
    }
    let s0 = w.steps();
    let outcome = w.lift_test(scene.arm.grip_force);
    Some((outcome, w.steps() - s0))
}

#[test]
fn early_exit_keeps_every_verdict_and_shortens_held_and_failed_lifts() {
    let (mut lifts, mut failed_early, mut held_early) = (0, 0, 0);
    for mu in ["0.3", "0.8"] {
        let with = |exit: bool| vec![format!("hand.fingertip_friction={mu}"), format!("hand.lift_early_exit={exit}")];
        for (k, cat) in (0..6u64).flat_map(|k| Category::ALL.map(move |c| (k, c))) {
            let (Some((early, steps)), Some((full, full_steps))) =
                (lift(&with(true), k, cat), lift(&with(false), k, cat))
            else {
                continue;
            };
            lifts += 1;
            assert_eq!(early.held, full.held, "μ {mu}, grasp {k} of a {cat:?}: the early exit changed the verdict");
            assert_eq!(early.grip, full.grip, "the lift must start from the same grip");
            if steps < full_steps {
                if early.held {
                    held_early += 1;
                } else {
                    failed_early += 1;
                }
            }
        }
    }
    assert!(lifts >= 30, "only {lifts} lifts");
    assert!(failed_early >= 3 && held_early >= 3, "ended early: {failed_early} failed, {held_early} held");
}
