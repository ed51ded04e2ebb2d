//! How rapier 0.36 steps a multibody by the type of its root body, on a bare one-link arm
//! (no hand): the reason `world::mounts` pins the fingers' mounts as *fixed* bodies and never
//! as kinematic ones.
//!
//! A link of 20 g, its centre of mass 2 cm from a revolute joint (inertia I = 1.1e-5 kg·m²
//! about the joint), follows a position target ramped at 10 rad/s through a force-based motor
//! (k = 5 N·m/rad, c = 0.05 N·m·s/rad), without gravity or joint damping: I θ'' = k (10 t − θ)
//! − c θ', whose solution turns 0.07947 rad in 16 ms. Rooted on a fixed body, or on a heavy
//! dynamic body welded to a fixed one, rapier turns it 0.07981 rad at dt = 0.1 ms. Rooted on a
//! kinematic body it turns 0.11223 rad (1.41×): the island solver collects a multibody with a
//! non-dynamic root once for link 0 when that body is in the island, which a kinematic body
//! is, and once more for link 1, and so integrates it twice.

use rapier3d::dynamics::{JointAxis, MotorModel};
use rapier3d::prelude::*;

/// The root the arm hangs from.
#[derive(Clone, Copy, Debug)]
enum Root {
    Fixed,
    Kinematic,
    /// A 0.5 kg free body welded to a fixed one by an impulse joint.
    WeldedDynamic,
}

/// The link's angle (rad) after 16 ms of the ramp, stepped at `dt`.
fn angle_after_ramp(root: Root, dt: f32) -> f32 {
    let mut w = PhysicsWorld::new();
    w.gravity = Vector::ZERO;
    w.integration_parameters.dt = dt;
    let base = w.insert_body(match root {
        Root::Kinematic => RigidBodyBuilder::kinematic_position_based(),
        _ => RigidBodyBuilder::fixed(),
    });
    let parent = match root {
        Root::WeldedDynamic => {
            let mount = w.insert_body(RigidBodyBuilder::dynamic().additional_mass_properties(MassProperties::new(
                Vector::ZERO,
                0.5,
                Vector::splat(1e-3),
            )));
            w.impulse_joints.insert(base, mount, FixedJointBuilder::new(), true);
            mount
        }
        _ => base,
    };
    let link = w.insert_body(RigidBodyBuilder::dynamic().additional_mass_properties(MassProperties::new(
        Vector::new(0.02, 0.0, 0.0),
        0.02,
        Vector::new(1e-7, 3e-6, 3e-6),
    )));
    let joint = RevoluteJointBuilder::new(Vector::Z)
        .motor_model(MotorModel::ForceBased)
        .motor_position(0.0, 5.0, 0.05)
        .motor_max_force(100.0);
    let handle = w.multibody_joints.insert(parent, link, joint.build(), true).expect("a tree");
    if let Some((mb, _)) = w.multibody_joints.get_mut(handle) {
        mb.damping_mut().fill(0.0);
    }
    let steps = (0.016 / dt).round() as usize;
    for s in 1..=steps {
        if let Some((mb, id)) = w.multibody_joints.get_mut(handle) {
            if let Some(l) = mb.link_mut(id) {
                l.joint.data.set_motor_position(JointAxis::AngX, 10.0 * s as f32 * dt, 5.0, 0.05);
            }
        }
        w.step();
    }
    let (axis, angle) = w.bodies[link].rotation().to_axis_angle();
    angle * axis.z.signum()
}

/// θ(16 ms) of the arm's equation of motion (see the module doc), integrated at 1 µs.
fn closed_form_angle() -> f64 {
    let (inertia, k, c) = (1.1e-5, 5.0, 0.05);
    let (mut theta, mut omega, h) = (0.0f64, 0.0f64, 1e-6);
    for s in 0..16_000 {
        let t = s as f64 * h;
        omega += (k * (10.0 * t - theta) - c * omega) / inertia * h;
        theta += omega * h;
    }
    theta
}

#[test]
fn a_fixed_root_and_a_welded_dynamic_root_follow_the_equation_of_motion() {
    let exact = closed_form_angle();
    let fixed = angle_after_ramp(Root::Fixed, 1e-4) as f64;
    assert!((fixed / exact - 1.0).abs() < 0.01, "fixed root: {fixed} rad against {exact}");
    for dt in [1e-4, 2e-3] {
        let fixed = angle_after_ramp(Root::Fixed, dt);
        let welded = angle_after_ramp(Root::WeldedDynamic, dt);
        assert!((fixed / welded - 1.0).abs() < 1e-3, "dt {dt}: fixed {fixed} rad, welded dynamic {welded} rad");
    }
}

/// The reproduction of rapier's double integration: fails today (0.1122 against 0.0798 rad).
#[test]
#[ignore = "rapier 0.36 integrates a multibody with a kinematic root twice per step"]
fn a_kinematic_root_steps_like_a_fixed_one() {
    let fixed = angle_after_ramp(Root::Fixed, 1e-4);
    let kinematic = angle_after_ramp(Root::Kinematic, 1e-4);
    assert!((kinematic / fixed - 1.0).abs() < 0.01, "kinematic {kinematic} rad, fixed {fixed} rad");
}
