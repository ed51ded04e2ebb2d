//! A grasp's world steps are counted by the motion that took them (`world::motion_steps`),
//! and every step is counted once.

mod world_support;
use world_support::preshaped_pair;

use preshape::hand::{Approach, Fingertips, HandParams};
use preshape::haptics::FingerSet;

#[test]
fn each_motion_counts_its_own_steps() {
    let params = HandParams::default();
    let set = FingerSet::Pair01;
    let mut w = preshaped_pair(&params);
    let s = w.motion_steps();
    // The unfolding alone: each fingertip's ≥ 40 mm line at a mean 0.5 m/s, a smooth step
    // lasting 1.5× as long, then the motors' 10 ms settle.
    let unfold = (1.5 * 0.040 / params.preshape_speed / params.dt).floor() as u64;
    let settle = (params.settle_time / params.dt).round() as u64;
    assert!(s.preshape >= unfold + settle, "{} pre-shape steps", s.preshape);
    assert_eq!(s.total(), s.preshape);
    for &i in set.fingers() {
        assert!(matches!(w.approach(i).unwrap(), Approach::Touch(_)));
    }
    let a = w.motion_steps();
    assert_eq!(a.preshape, s.preshape);
    // The last `slowdown_distance` (2 mm) of each approach at 0.05 m/s: ≥ 20 steps each.
    let slow = (params.slowdown_distance / params.approach_speed / params.dt).floor() as u64;
    assert!(a.approach >= 2 * slow, "{} approach steps", a.approach);
    let tangential = 0.004;
    match w.probe(0, [0.0, tangential, 0.0]).unwrap() {
        Approach::Touch(_) => {}
        other => panic!("the probe ended {other:?}"),
    }
    let p = w.motion_steps();
    // Its retract (3 mm) and tangential move (4 mm) at `move_speed`, then an approach.
    let moves = ((params.probe_retract + tangential) / params.move_speed / params.dt).floor() as u64;
    assert!(p.probe >= moves, "{} probe steps", p.probe);
    assert!(p.approach > a.approach);
    let lift = w.lift_test(2.0);
    let l = w.motion_steps();
    assert!(lift.held);
    // The squeeze and the raise at least (the hold may end early once decided).
    let raise = ((params.squeeze_time + params.lift_time) / params.dt).floor() as u64;
    assert!(l.lift >= raise, "{} lift steps", l.lift);
    assert_eq!((l.preshape, l.approach, l.probe), (p.preshape, p.approach, p.probe));
    // Every further step is counted once, in the motion the world is in (still the lift).
    for _ in 0..7 {
        w.step();
    }
    let after = w.motion_steps();
    assert_eq!((after.lift, after.total()), (l.lift + 7, l.total() + 7));
}

/// `preshape grasp --json` reports the grasp's steps by motion: every motion of a lifted
/// grasp took steps.
#[test]
fn the_grasp_command_reports_its_steps() {
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_preshape"))
        .args(["grasp", "--object", "cube", "--fingers", "2", "--seed", "1", "--azimuth", "10", "--json", "--quiet"])
        .output()
        .expect("binary runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let steps = &v["world_steps"];
    for k in ["preshape", "approach", "lift"] {
        assert!(steps[k].as_u64().is_some_and(|n| n > 0), "{k}: {steps}");
    }
    assert!(v["lift"].is_object(), "the grasp was not lifted: {v}");
}
