//! A fingertip press on a 50 mm cube, reported in full so that another simulator can
//! reproduce it (`tools/crosscheck/press.py` rebuilds it in MuJoCo).
//!
//! The world is the one an experiment grasps in: the scene's hand parameters (with the
//! fingertip sensors noiseless), a cube of the scene's density centred at the origin, the
//! pre-shape `haptics::run_grasp` makes for the two-finger controller (`FingerSet::Pair01`,
//! hand azimuth 0, fingertips at mid-height on the circle of `arm.open_radius`; `--fingers 3`
//! takes the triple), and the guarded approaches of the fingers in order, each of which ends
//! by commanding a press with `hand.hold_force` through `hand.press_stiffness`. The press then
//! runs for `--press-time` seconds; the steady normal force of each fingertip is the mean of
//! `exact_contact(i).force` over the last 0.1 s. Last, the lift test with `arm.grip_force`.
//!
//! ```text
//! cargo run --release --example press -- [--json] [--fingers 2|3] [--set KEY=VALUE ...]
//! cargo run --release --example press -- --time-steps 2000 [--repeats 5] [--json]
//! ```
//!
//! The timing mode steps the pressing hand (after `--settle-time` seconds) N steps per repeat
//! and reports the median µs per world step.

use std::time::Instant;

use anyhow::{bail, Context, Result};
use clap::Parser;
use preshape::hand::{Approach, Fingertips, HandModel, NUM_FINGERS};
use preshape::haptics::FingerSet;
use preshape::object::{Category, CrossSection, ObjectSpec};
use preshape::rng::{stream, Stage};
use preshape::scene::Scene;
use preshape::world::table::TABLE_FRICTION;
use preshape::world::GraspWorld;
use serde_json::{json, Value};

/// Side (and height) of the cube (m).
const SIDE: f64 = 0.05;

/// Window over which the steady force is averaged (s).
const STEADY_WINDOW: f64 = 0.1;

#[derive(Parser, Debug)]
#[command(about = "A fingertip press and lift on a 50 mm cube, reported for a cross-check")]
struct Args {
    /// Print one JSON object instead of a table.
    #[arg(long)]
    json: bool,
    /// Fingers taking part: 2 (thumb and finger 1, `Pair01`) or 3 (`Triple`).
    #[arg(long, default_value_t = 2)]
    fingers: usize,
    /// Simulated time of the press after the approaches (s).
    #[arg(long, default_value_t = 0.5)]
    press_time: f64,
    /// Timing mode: time this many world steps per repeat with the fingers pressing.
    #[arg(long)]
    time_steps: Option<usize>,
    /// Timing mode: number of repeats (the median is reported).
    #[arg(long, default_value_t = 5)]
    repeats: usize,
    /// Timing mode: simulated time the press settles before timing (s).
    #[arg(long, default_value_t = 0.2)]
    settle_time: f64,
    /// Diagnosis: contact natural frequency (Hz) of rapier's soft contacts during the press, set
    /// after the approaches (rapier's default 30 Hz; 60 Hz against fixed bodies).
    #[arg(long)]
    contact_hz: Option<f32>,
    /// Diagnosis: contact damping ratio during the press (rapier's default 10).
    #[arg(long)]
    contact_zeta: Option<f32>,
    /// Diagnosis: rapier's normalized allowed linear error (penetration slop, times the scene's
    /// length unit of 0.01 m) during the press (default 0.005, i.e. 0.05 mm).
    #[arg(long)]
    allowed_error: Option<f32>,
    /// Diagnosis: solver iterations (substeps) during the press; by default the scene's
    /// `hand.search_solver_iterations`, since pressing is part of the haptic search.
    #[arg(long)]
    press_iterations: Option<usize>,
    /// Scene override KEY=VALUE on the embedded default scene (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    overrides: Vec<String>,
}

fn cube(density: f64) -> ObjectSpec {
    let h = SIDE / 2.0;
    ObjectSpec {
        category: Category::Cube,
        section: CrossSection::Polygon(vec![[-h, -h], [h, -h], [h, h], [-h, h]]),
        height: SIDE,
        center: [0.0, 0.0],
        azimuth: 0.0,
        albedo: 0.5,
        density,
    }
}

/// The world after the pre-shape and the guarded approaches of `set`, every finger touching.
fn pressed_world(scene: &Scene, set: FingerSet) -> Result<(GraspWorld, ObjectSpec)> {
    let object = cube(scene.objects.density);
    let params = scene.hand.clone().noiseless();
    let mut w = GraspWorld::new(&object, &HandModel::default_model(), &params, stream(1, 0, Stage::Sensor))
        .context("building the grasp world")?;
    w.preshape(object.center, object.height / 2.0, scene.arm.open_radius, &set.placements(0.0))
        .context("pre-shaping the hand")?;
    for &i in set.fingers() {
        match w.approach(i).with_context(|| format!("approach of finger {i}"))? {
            Approach::Touch(_) => {}
            Approach::Miss { travel } => bail!("finger {i} missed the cube after {:.1} mm", travel * 1e3),
        }
    }
    Ok((w, object))
}

/// Fingertip penetration of finger `i` (m): the tip radius minus the signed distance from the
/// tip sphere's centre to the cube's surface (negative: a gap). `GraspWorld::tip_clearance` is
/// a parry distance, which is 0 for every penetration depth, hence the point query here.
fn penetration(w: &GraspWorld, i: usize) -> f64 {
    let centre = w.tip_position(i);
    let c = rapier3d::math::Vector::new(centre[0] as f32, centre[1] as f32, centre[2] as f32);
    let collider = w.physics.bodies.get(w.object_body()).and_then(|b| b.colliders().first().copied());
    collider
        .and_then(|h| w.physics.colliders.get(h))
        .map_or(f64::NAN, |co| w.model().tip_radius - co.shape().distance_to_point(co.position(), c, false) as f64)
}

/// The friction force on fingertip `i` (N): the tangential impulses of its contact with the
/// cube over `dt`, summed as vectors within each manifold (one tangent basis) and as magnitudes
/// across manifolds.
fn friction_force(w: &GraspWorld, i: usize, dt: f64) -> f64 {
    let Some(cube) = w.physics.bodies.get(w.object_body()).and_then(|b| b.colliders().first().copied()) else {
        return f64::NAN;
    };
    w.physics.contact_pair(w.tip_collider(i), cube).map_or(0.0, |pair| {
        pair.solver_manifolds()
            .iter()
            .map(|m| {
                let t = m.points.iter().fold([0.0f64; 2], |a, p| {
                    [a[0] + p.data.tangent_impulse[0] as f64, a[1] + p.data.tangent_impulse[1] as f64]
                });
                t[0].hypot(t[1]) / dt
            })
            .sum()
    })
}

/// Applies the diagnostic integration parameters (`--contact-hz` etc.) to the world.
fn apply_diagnosis(w: &mut GraspWorld, args: &Args) -> Value {
    let ip = &mut w.physics.integration_parameters;
    if let Some(hz) = args.contact_hz {
        ip.contact_softness.natural_frequency = hz;
        ip.static_contact_softness.natural_frequency = 2.0 * hz;
    }
    if let Some(z) = args.contact_zeta {
        ip.contact_softness.damping_ratio = z;
        ip.static_contact_softness.damping_ratio = z;
    }
    if let Some(e) = args.allowed_error {
        ip.normalized_allowed_linear_error = e;
    }
    if let Some(n) = args.press_iterations {
        ip.num_solver_iterations = n;
    }
    json!({
        "contact_hz": ip.contact_softness.natural_frequency,
        "static_contact_hz": ip.static_contact_softness.natural_frequency,
        "contact_zeta": ip.contact_softness.damping_ratio,
        "allowed_linear_error": ip.normalized_allowed_linear_error * ip.length_unit,
        "solver_iterations": ip.num_solver_iterations,
        "changed": args.contact_hz.is_some() || args.contact_zeta.is_some() || args.allowed_error.is_some()
            || args.press_iterations.is_some(),
    })
}

fn steps_for(time: f64, dt: f64) -> usize {
    (time / dt).round().max(1.0) as usize
}

fn pose_json(p: &rapier3d::math::Pose) -> Value {
    let (t, q) = (p.translation, p.rotation);
    json!({ "position": [t.x, t.y, t.z], "quaternion_wxyz": [q.w, q.x, q.y, q.z] })
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

fn time_steps(scene: &Scene, set: FingerSet, args: &Args, n: usize) -> Result<Value> {
    let (mut w, _) = pressed_world(scene, set)?;
    let contact_model = apply_diagnosis(&mut w, args);
    for _ in 0..steps_for(args.settle_time, scene.hand.dt) {
        w.step();
    }
    let mut per_step = Vec::with_capacity(args.repeats);
    for _ in 0..args.repeats.max(1) {
        let t0 = Instant::now();
        for _ in 0..n {
            w.step();
        }
        per_step.push(t0.elapsed().as_secs_f64() * 1e6 / n as f64);
    }
    let touching = set.fingers().iter().all(|&i| w.exact_contact(i).is_some());
    if !touching {
        bail!("a fingertip lost contact while the steps were timed");
    }
    Ok(json!({
        "mode": "timing",
        "fingers": set.count(),
        "steps": n,
        "repeats": per_step.len(),
        "dt": scene.hand.dt,
        "solver_iterations": w.physics.integration_parameters.num_solver_iterations,
        "contact_model": contact_model,
        "us_per_step": per_step.clone(),
        "us_per_step_median": median(per_step),
    }))
}

fn press(scene: &Scene, set: FingerSet, args: &Args) -> Result<Value> {
    let p = &scene.hand;
    let (mut w, object) = pressed_world(scene, set)?;
    let r = w.model().tip_radius;
    let active: Vec<usize> = set.fingers().to_vec();
    // The state the press starts from (what another simulator starts from).
    let q_start: Vec<[f64; 3]> = (0..NUM_FINGERS).map(|i| w.joint_angles(i)).collect();
    let targets: Vec<[f64; 3]> = (0..NUM_FINGERS).map(|i| w.target(i)).collect();
    let cube_start = w.object_pose();
    let start_force: Vec<Option<f64>> = (0..NUM_FINGERS).map(|i| w.exact_contact(i).map(|c| c.force)).collect();
    let steps_after_approach = w.steps();
    let contact_model = apply_diagnosis(&mut w, args);

    let n = steps_for(args.press_time, p.dt);
    let window = steps_for(STEADY_WINDOW, p.dt).min(n);
    let traces = || -> Vec<Vec<f64>> { (0..NUM_FINGERS).map(|_| Vec::with_capacity(n)).collect() };
    let (mut trace, mut pen_trace, mut friction_trace) = (traces(), traces(), traces());
    for _ in 0..n {
        w.step();
        for i in 0..NUM_FINGERS {
            trace[i].push(w.exact_contact(i).map_or(0.0, |c| c.force));
            pen_trace[i].push(penetration(&w, i));
            friction_trace[i].push(friction_force(&w, i, p.dt));
        }
    }
    let mean_last = |v: &[f64]| v[v.len() - window..].iter().sum::<f64>() / window as f64;
    let fingers: Vec<Value> = (0..NUM_FINGERS)
        .map(|i| {
            let c = w.exact_contact(i);
            let pressing = active.contains(&i);
            json!({
                "finger": i,
                "active": pressing,
                "joints_start": q_start[i],
                "joints_end": w.joint_angles(i),
                "target": targets[i],
                "stiffness": if pressing { p.press_stiffness } else { p.motor_stiffness },
                "force_at_touch_end": start_force[i],
                "steady_force": mean_last(&trace[i]),
                "force_trace": trace[i],
                "penetration": mean_last(&pen_trace[i]),
                "steady_friction": mean_last(&friction_trace[i]),
                "tip_position": w.tip_position(i),
                "contact_normal": c.map(|c| c.normal),
                "contact_point": c.map(|c| c.position),
            })
        })
        .collect();
    let cube_end = w.object_pose();
    let palm = w.palm_pose();
    let palm_body = w.palm_body_pose();
    let lift = w.lift_test(scene.arm.grip_force);
    Ok(json!({
        "mode": "press",
        "scene_overrides": args.overrides,
        "urdf": "robots/stanford_jpl_hand.urdf",
        "fingers_pressing": active,
        "dt": p.dt,
        "solver_iterations": p.search_solver_iterations,
        "lift_solver_iterations": p.solver_iterations,
        "contact_model": contact_model,
        "gravity": [0.0, 0.0, -9.81],
        "hand_gravity_compensated": true,
        "press_time": n as f64 * p.dt,
        "steady_window": window as f64 * p.dt,
        "steps_in_approaches": steps_after_approach,
        "palm": { "x": palm.x, "y": palm.y, "z": palm.z, "azimuth": palm.azimuth },
        "palm_body": { "x": palm_body.x, "y": palm_body.y, "z": palm_body.z, "azimuth": palm_body.azimuth },
        "cube": {
            "side": SIDE,
            "height": object.height,
            "mass": object.mass(),
            "density": object.density,
            "pose_start": pose_json(&cube_start),
            "pose_end": pose_json(&cube_end),
        },
        "tip_radius": r,
        "friction": {
            "fingertip": p.fingertip_friction,
            "table": TABLE_FRICTION,
            "object": preshape::world::grasp_world::OBJECT_FRICTION,
            "combine": "min (fingertip-object = fingertip, table-object = table)",
        },
        "motor": {
            "model": "rapier MotorModel::ForceBased position motor: tau = K (q* - q) - C qdot, |tau| <= max",
            "stiffness": p.motor_stiffness,
            "press_stiffness": p.press_stiffness,
            "damping": p.motor_damping,
            "max_torque": p.motor_max_torque,
        },
        "press": { "hold_force": p.hold_force, "touch_force": p.touch_force },
        "lift": {
            "grip_force": scene.arm.grip_force,
            "squeeze_time": p.squeeze_time,
            "lift_height": p.lift_height,
            "lift_time": p.lift_time,
            "hold_time": p.hold_time,
            "grip_tangential_stiffness": p.grip_tangential_stiffness,
            "grip_tangential_damping": p.grip_tangential_damping,
            "grip_motor_stiffness": p.grip_motor_stiffness,
            "grip_motor_damping": p.grip_motor_damping,
            "max_slip": p.max_slip,
            "held": lift.held,
            "rise": lift.rise,
            "slip": lift.slip,
        },
        "fingers": fingers,
    }))
}

fn print_table(v: &Value) {
    if v["mode"] == "timing" {
        println!(
            "{} fingers pressing, {} steps x {} repeats, dt {} s: median {:.1} us per step",
            v["fingers"],
            v["steps"],
            v["repeats"],
            v["dt"],
            v["us_per_step_median"].as_f64().unwrap_or(f64::NAN)
        );
        return;
    }
    let f = |x: &Value| x.as_f64().unwrap_or(f64::NAN);
    println!(
        "press on a {:.0} mm cube of {:.1} g, dt {} s, mu_sim {}",
        f(&v["cube"]["side"]) * 1e3,
        f(&v["cube"]["mass"]) * 1e3,
        v["dt"],
        v["friction"]["fingertip"]
    );
    println!("finger  steady force (N)  friction (N)  penetration (mm)");
    for fi in v["fingers"].as_array().into_iter().flatten().filter(|fi| fi["active"] == true) {
        println!(
            "{:>6}  {:>16.4}  {:>12.4}  {:>16.4}",
            fi["finger"],
            f(&fi["steady_force"]),
            f(&fi["steady_friction"]),
            f(&fi["penetration"]) * 1e3
        );
    }
    let l = &v["lift"];
    println!(
        "lift with {} N grip: held {}, rise {:.1} mm, slip {:.2} mm",
        l["grip_force"],
        l["held"],
        f(&l["rise"]) * 1e3,
        f(&l["slip"]) * 1e3
    );
}

fn main() -> Result<()> {
    let args = Args::parse();
    let scene = preshape::experiment::inputs::load_scene(None, &args.overrides)?;
    let set = match args.fingers {
        2 => FingerSet::Pair01,
        3 => FingerSet::Triple,
        n => bail!("--fingers must be 2 or 3, not {n}"),
    };
    let out = match args.time_steps {
        Some(0) => bail!("--time-steps must be positive"),
        Some(n) => time_steps(&scene, set, &args, n)?,
        None => press(&scene, set, &args)?,
    };
    if args.json {
        println!("{out}");
    } else {
        print_table(&out);
    }
    Ok(())
}
