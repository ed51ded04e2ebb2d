//! The fingers' free-space dynamics against MuJoCo: one joint of a parked finger follows a
//! ramped position target, and its motion matches MuJoCo's on the same URDF and motor law
//! (`tools/crosscheck/finger_response.py`, whose output is stored below). This pins down the
//! hand's multibody model: each finger hangs from a dynamic mount held to the palm by a joint,
//! or, with `hand.pin_mounts`, from a mount pinned to the palm (a fixed body) while the palm
//! is still; both answer alike. A finger rooted on a *kinematic* body instead answers too fast:
//! rapier integrates such a multibody twice per step (a one-link arm turns 1.41× as far as its
//! equation of motion says, `tests/rapier_multibody_root.rs`).

use preshape::hand::{HandModel, HandParams};
use preshape::object::{Category, CrossSection, ObjectSpec};
use preshape::rng::{stream, Stage};
use preshape::world::GraspWorld;

/// The target's increase per sampling interval (rad) and the interval (s).
const RAMP: f64 = 0.02;
const INTERVAL: f64 = 0.002;

fn cube() -> ObjectSpec {
    ObjectSpec {
        category: Category::Cube,
        section: CrossSection::Polygon(vec![[-0.025, -0.025], [0.025, -0.025], [0.025, 0.025], [-0.025, 0.025]]),
        height: 0.05,
        center: [0.0, 0.0],
        azimuth: 0.0,
        albedo: 0.5,
        density: 600.0,
    }
}

/// Finger 0's parked joints and its flex1 joint's displacement at the end of each of `samples`
/// intervals of the ramp, simulated with step `dt` (and the search's substeps, free space
/// being part of the search).
fn flex1_response(dt: f64, samples: usize) -> ([f64; 3], Vec<f64>) {
    flex1_response_substeps(dt, samples, HandParams::default().search_solver_iterations)
}

/// [`flex1_response`] with `substeps` solver iterations per step.
fn flex1_response_substeps(dt: f64, samples: usize, substeps: usize) -> ([f64; 3], Vec<f64>) {
    flex1_response_with(
        HandParams { dt, sensor_noise: false, search_solver_iterations: substeps, ..HandParams::default() },
        samples,
    )
}

/// [`flex1_response`] under the hand parameters `p`.
fn flex1_response_with(p: HandParams, samples: usize) -> ([f64; 3], Vec<f64>) {
    let dt = p.dt;
    let mut w = GraspWorld::new(&cube(), &HandModel::default_model(), &p, stream(1, 0, Stage::Sensor)).unwrap();
    let q0 = w.joint_angles(0);
    let per = (INTERVAL / dt).round() as usize;
    let mut out = Vec::new();
    for k in 0..samples {
        for j in 0..per {
            let mut q = q0;
            q[1] += RAMP * (k as f64 + j as f64 / per as f64);
            w.command(0, q);
            w.step();
        }
        out.push(w.joint_angles(0)[1] - q0[1]);
    }
    (q0, out)
}

/// `python3 tools/crosscheck/finger_response.py --q0 0.0,-1.399999976158142,0.30000001192092896`
/// (MuJoCo 4.2.0, fixed palm, dt 10 µs): flex1's displacement (rad) after each 2 ms.
const MUJOCO_FLEX1: [f64; 8] = [0.000465, 0.002725, 0.007483, 0.01493, 0.02495, 0.037259, 0.051508, 0.067333];

/// The parked finger 0 the reference was computed from.
const PARKED: [f64; 3] = [0.0, -1.399999976158142, 0.30000001192092896];

#[test]
fn a_finger_answers_its_motor_as_in_mujoco() {
    // At 0.1 ms the step's own lag is negligible; rapier's answer is then the model's.
    let (q0, response) = flex1_response(1e-4, MUJOCO_FLEX1.len());
    for (a, b) in q0.iter().zip(PARKED) {
        assert!((a - b).abs() < 1e-6, "the parked pose moved: {q0:?}, the reference is for {PARKED:?}");
    }
    let scale = MUJOCO_FLEX1[MUJOCO_FLEX1.len() - 1];
    for (k, (r, m)) in response.iter().zip(MUJOCO_FLEX1).enumerate() {
        assert!((r - m).abs() <= 0.02 * scale, "after {} ms: {r:.6} rad against MuJoCo's {m:.6}", 2 * (k + 1));
    }
    let last = response[response.len() - 1];
    assert!((last / scale - 1.0).abs() < 0.02, "after 16 ms: {last:.6} rad against MuJoCo's {scale:.6}");
}

#[test]
fn the_experiments_step_lags_the_continuous_answer_by_a_bounded_amount() {
    // At the experiments' 2 ms step the implicit motor lags: with the search's one substep
    // 0.0540 rad after 16 ms against 0.0668 at 0.1 ms (−19 %), with two substeps (the lift's)
    // 0.0572 (−15 %); the lag shrinks with the step (the answer converges).
    let (_, two) = flex1_response_substeps(0.002, 8, 2);
    let (_, coarse) = flex1_response(0.002, 8);
    assert!(coarse[7] < two[7], "a second substep should reduce the lag: {} vs {}", coarse[7], two[7]);
    let (_, mid) = flex1_response(0.0005, 8);
    let (_, fine) = flex1_response(1e-4, 8);
    let (c, m, f) = (coarse[7], mid[7], fine[7]);
    assert!(c < m && m < f, "{c} {m} {f}");
    assert!((c / f - 1.0).abs() < 0.2, "2 ms lags the converged answer by more than 20 %: {c} vs {f}");
    assert!((m / f - 1.0).abs() < 0.06, "{m} vs {f}");
    assert!((two[7] / f - 1.0).abs() < 0.16, "two substeps at 2 ms lag by more than 16 %: {} vs {f}", two[7]);
}

#[test]
fn a_pinned_mount_and_a_dynamic_mount_move_the_finger_alike() {
    // The palm stays still here, so with `pin_mounts` the mounts are pinned (fixed bodies);
    // without it (the default) they stay dynamic bodies held by their joints. Measured at 0.1 ms:
    // 0.066778 rad after 16 ms either way (to 1e-6). At the experiments' 2 ms step the dynamic
    // mount's joint gives a little and lags 1.1 % more: 0.053996 against 0.054617 pinned.
    for (dt, tolerance) in [(1e-4, 0.001), (0.002, 0.015)] {
        let base = HandParams { dt, sensor_noise: false, ..HandParams::default() };
        let (_, pinned) = flex1_response_with(HandParams { pin_mounts: true, ..base.clone() }, 8);
        let (_, free) = flex1_response_with(HandParams { pin_mounts: false, ..base }, 8);
        for (k, (a, b)) in pinned.iter().zip(&free).enumerate() {
            assert!(
                (a - b).abs() <= tolerance * free[7],
                "dt {dt}, after {} ms: pinned {a:.6} rad, dynamic {b:.6}",
                2 * (k + 1)
            );
        }
    }
}
