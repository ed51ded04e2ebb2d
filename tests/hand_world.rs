//! The grasp world: simulated poses vs FK, guarded approaches, closing, determinism, lift.

use preshape::hand::{Approach, Fingertips, HandModel, HandParams, LiftHold, Placement, SensedContact};
use preshape::object::{Category, CrossSection, ObjectSpec};
use preshape::rng::{stream, Stage};
use preshape::world::GraspWorld;

fn square(side: f64, azimuth: f64, center: [f64; 2]) -> ObjectSpec {
    let h = side / 2.0;
    ObjectSpec {
        category: Category::Cube,
        section: CrossSection::Polygon(vec![[-h, -h], [h, -h], [h, h], [-h, h]]),
        height: 0.05,
        center,
        azimuth,
        albedo: 0.5,
        density: 600.0,
    }
}

fn cylinder(r: f64, center: [f64; 2]) -> ObjectSpec {
    ObjectSpec {
        category: Category::Cylinder,
        section: CrossSection::Circle(r),
        height: 0.05,
        center,
        azimuth: 0.0,
        albedo: 0.5,
        density: 600.0,
    }
}

fn world(o: &ObjectSpec, noise: bool, seed: u64) -> GraspWorld {
    let p = HandParams { sensor_noise: noise, ..HandParams::default() };
    GraspWorld::new(o, &HandModel::default_model(), &p, stream(seed, 0, Stage::Sensor)).unwrap()
}

fn angle_deg(a: [f64; 3], b: [f64; 3]) -> f64 {
    let d = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    d.clamp(-1.0, 1.0).acos().to_degrees()
}

fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

fn touch(a: Approach) -> SensedContact {
    match a {
        Approach::Touch(c) => c,
        Approach::Miss { travel } => panic!("missed after {travel} m"),
    }
}

fn to_world(w: &GraspWorld, p: [f64; 3]) -> [f64; 3] {
    w.palm_pose().to_world(p)
}

#[test]
fn simulated_link_poses_agree_with_fk_after_the_motors_settle() {
    let o = square(0.05, 0.0, [0.0, 0.0]);
    let mut w = world(&o, false, 1);
    // Targets inside the workspace, away from the object (radius 45 mm, 40 mm below the palm).
    let cmds: [[f64; 3]; 3] = [[0.045, 0.01, -0.04], [-0.02, 0.045, -0.035], [-0.03, -0.04, -0.045]];
    let qs: Vec<_> = (0..3).map(|i| w.model().fingers[i].ik(cmds[i], 0.0).unwrap()).collect();
    for (i, q) in qs.iter().enumerate() {
        w.command(i, *q);
    }
    for _ in 0..150 {
        w.step();
    }
    for (i, q) in qs.iter().enumerate() {
        let fk = w.model().fingers[i].chain_points(q);
        let sim = w.link_origins(i);
        for k in 0..3 {
            let e = dist(to_world(&w, fk[k]), sim[k]);
            assert!(
                e < 1e-3,
                "finger {i} point {k}: sim {:?} fk {:?} ({e} m) q {:?} target {q:?}",
                sim[k],
                to_world(&w, fk[k]),
                w.joint_angles(i)
            );
        }
        // The joints themselves reached the commanded angles.
        let qa = w.joint_angles(i);
        for k in 0..3 {
            assert!((qa[k] - q[k]).abs() < 0.01, "finger {i} joint {k}: {} vs {}", qa[k], q[k]);
        }
    }
}

/// Approaches one finger onto the face whose outward normal has azimuth `face_az`; checks the
/// sensed point and normal against the face's geometry.
fn approach_face(o: &ObjectSpec, finger: usize, face_az: f64, expect_point: [f64; 3]) -> SensedContact {
    let mut w = world(o, false, 1);
    let z = o.height / 2.0;
    w.preshape(o.center, z, 0.05, &[Placement { finger, azimuth: face_az }]).unwrap();
    let c = touch(w.approach(finger).unwrap());
    let inward = [-face_az.cos(), -face_az.sin(), 0.0];
    let ang = angle_deg(c.normal, inward);
    assert!(ang < 5.0, "finger {finger} face {face_az}: normal {:?} is {ang}° off", c.normal);
    let e = dist(c.position, expect_point);
    assert!(e < 1e-3, "finger {finger} face {face_az}: point {:?} vs {expect_point:?} ({e} m)", c.position);
    assert!(c.force > w.params().touch_force);
    assert!(w.object_shift() < 5e-4, "touch pushed the object by {} m", w.object_shift());
    c
}

#[test]
fn guarded_approach_onto_each_cube_face_senses_point_and_normal() {
    let phi = 0.3;
    let o = square(0.05, phi, [0.004, -0.003]);
    for k in 0..4 {
        let az = phi + k as f64 * std::f64::consts::FRAC_PI_2;
        let p = [o.center[0] + 0.025 * az.cos(), o.center[1] + 0.025 * az.sin(), o.height / 2.0];
        approach_face(&o, 0, az, p);
    }
    // The side-by-side fingers alone (the palm orients to their nominal azimuths).
    for finger in [1, 2] {
        let az = phi + std::f64::consts::PI;
        let p = [o.center[0] + 0.025 * az.cos(), o.center[1] + 0.025 * az.sin(), o.height / 2.0];
        approach_face(&o, finger, az, p);
    }
}

#[test]
fn guarded_approach_onto_a_cylinder_senses_point_and_normal() {
    let o = cylinder(0.026, [-0.005, 0.006]);
    for az in [0.0, 1.1, 2.5, -2.0] {
        let p = [o.center[0] + 0.026 * f64::cos(az), o.center[1] + 0.026 * f64::sin(az), o.height / 2.0];
        approach_face(&o, 0, az, p);
    }
}

#[test]
fn a_miss_reports_the_travel() {
    let o = square(0.05, 0.0, [0.0, 0.0]);
    let mut w = world(&o, false, 1);
    // Aim past the object: the grasp centre is 70 mm to the side, so the path misses it.
    w.preshape([0.0, 0.07], 0.025, 0.04, &[Placement { finger: 0, azimuth: 0.0 }]).unwrap();
    match w.approach(0).unwrap() {
        Approach::Miss { travel } => assert!(travel > 0.02, "{travel}"),
        a => panic!("expected a miss, got {a:?}"),
    }
    assert!(matches!(w.approach(2), Err(preshape::hand::MotionError::NotPreshaped(2))));
}

fn close_three(seed: u64, noise: bool) -> (Vec<SensedContact>, f64) {
    let o = square(0.05, 0.2, [0.003, 0.002]);
    let mut w = world(&o, noise, seed);
    let th = 0.2;
    let pl: Vec<Placement> =
        (0..3).map(|i| Placement { finger: i, azimuth: th + i as f64 * 2.0 * std::f64::consts::PI / 3.0 }).collect();
    w.preshape(o.center, o.height / 2.0, 0.05, &pl).unwrap();
    let cs: Vec<SensedContact> = (0..3).map(|i| touch(w.approach(i).unwrap())).collect();
    for _ in 0..100 {
        w.step();
    }
    (cs, w.object_shift())
}

#[test]
fn closing_three_fingers_on_a_resting_cube_barely_moves_it() {
    let (cs, shift) = close_three(1, false);
    assert_eq!(cs.len(), 3);
    assert!(shift < 2e-3, "the cube moved {shift} m");
}

#[test]
fn the_same_seed_gives_bit_identical_contacts_and_another_seed_differs() {
    let (a, sa) = close_three(7, true);
    let (b, sb) = close_three(7, true);
    assert_eq!(a, b);
    assert_eq!(sa.to_bits(), sb.to_bits());
    let (c, _) = close_three(8, true);
    assert_ne!(a, c);
    // Different seeds give different objects.
    let params = preshape::object::ObjectParams::default();
    let o1 = ObjectSpec::sample(&params, &mut stream(1, 0, Stage::Object));
    let o2 = ObjectSpec::sample(&params, &mut stream(2, 0, Stage::Object));
    assert_ne!(o1, o2);
}

#[test]
fn probe_moves_the_contact_tangentially() {
    let o = square(0.05, 0.0, [0.0, 0.0]);
    let mut w = world(&o, false, 1);
    w.preshape(
        [0.0, 0.0],
        0.025,
        0.05,
        &[Placement { finger: 0, azimuth: 0.0 }, Placement { finger: 1, azimuth: std::f64::consts::PI }],
    )
    .unwrap();
    let c0 = touch(w.approach(0).unwrap());
    touch(w.approach(1).unwrap());
    let c1 = touch(w.probe(0, [0.0, 0.008, 0.0]).unwrap());
    assert!((c1.position[1] - c0.position[1] - 0.008).abs() < 1e-3, "{:?} -> {:?}", c0.position, c1.position);
    assert!((c1.position[0] - 0.025).abs() < 1e-3);
    assert!(w.sense(0).is_some());
}

/// Two fingers (0 and 1) on opposite faces of `o` across x, then the lift test with `grip` N.
fn antipodal_lift(o: &ObjectSpec, p: &HandParams, grip: f64) -> preshape::world::LiftOutcome {
    let mut w = GraspWorld::new(o, &HandModel::default_model(), p, stream(1, 0, Stage::Sensor)).unwrap();
    w.preshape(
        [0.0, 0.0],
        0.025,
        0.05,
        &[Placement { finger: 0, azimuth: 0.0 }, Placement { finger: 1, azimuth: std::f64::consts::PI }],
    )
    .unwrap();
    touch(w.approach(0).unwrap());
    touch(w.approach(1).unwrap());
    w.lift_test(grip)
}

fn lift(mu: f64, grip: f64) -> preshape::world::LiftOutcome {
    let p = HandParams { fingertip_friction: mu, sensor_noise: false, ..HandParams::default() };
    antipodal_lift(&square(0.05, 0.0, [0.0, 0.0]), &p, grip)
}

#[test]
fn lift_test_holds_with_friction_and_drops_without() {
    // Antipodal grasp (μ0 = 0): holds with μ_sim = 0.5 and a 2 N grip (capacity 2 N > 0.74 N weight).
    let held = lift(0.5, 2.0);
    assert!(held.held, "{held:?}");
    assert!((held.rise - 0.05).abs() < 0.01, "{held:?}");
    // Nearly frictionless fingertips (capacity 2·0.05·2 N = 0.2 N < 0.74 N): the object slips out.
    let dropped = lift(0.05, 2.0);
    assert!(!dropped.held, "{dropped:?}");
}

fn triangle_lift(mu: f64) -> preshape::world::LiftOutcome {
    let r = 0.055 / 3f64.sqrt();
    let vs = [90f64, 210.0, 330.0].map(|a| [r * a.to_radians().cos(), r * a.to_radians().sin()]);
    let o = ObjectSpec {
        category: Category::Triangle,
        section: CrossSection::Polygon(vs.to_vec()),
        height: 0.05,
        center: [0.0, 0.0],
        azimuth: 0.0,
        albedo: 0.5,
        density: 600.0,
    };
    let p = HandParams { fingertip_friction: mu, sensor_noise: false, ..HandParams::default() };
    let mut w = GraspWorld::new(&o, &HandModel::default_model(), &p, stream(1, 0, Stage::Sensor)).unwrap();
    // Two fingers on the midpoints of two faces: μ0 = tan 30° ≈ 0.577 (docs/algorithms.md §4).
    let (a, b) = (30f64.to_radians(), 150f64.to_radians());
    w.preshape([0.0, 0.0], 0.025, 0.045, &[Placement { finger: 0, azimuth: a }, Placement { finger: 1, azimuth: b }])
        .unwrap();
    touch(w.approach(0).unwrap());
    touch(w.approach(1).unwrap());
    w.lift_test(2.0)
}

#[test]
fn a_two_finger_triangle_grasp_needs_more_than_mu0_to_lift_and_slips_without_it() {
    // μ0 = tan 30° ≈ 0.577 without load; gravity and the lift's acceleration need more.
    let lift = triangle_lift(0.3);
    let mu_lift = preshape::experiment::episode::predicted_lift_friction(&lift);
    assert!(mu_lift.is_none_or(|m| m > 30f64.to_radians().tan()), "{mu_lift:?}");
    assert!(!lift.held, "{lift:?}");
}

#[test]
fn every_sampled_object_is_touched_by_two_and_three_finger_preshapes() {
    let params = preshape::object::ObjectParams::default();
    for seed in 0..12u64 {
        let o = ObjectSpec::sample(&params, &mut stream(seed, 0, Stage::Object));
        let th = seed as f64 * 0.7;
        let radius = o.circumradius() + 0.012;
        let two = [Placement { finger: 0, azimuth: th }, Placement { finger: 1, azimuth: th + std::f64::consts::PI }];
        let three: Vec<Placement> = (0..3)
            .map(|i| Placement { finger: i, azimuth: th + i as f64 * 2.0 * std::f64::consts::PI / 3.0 })
            .collect();
        for pl in [&two[..], &three[..]] {
            let mut w = world(&o, true, seed);
            w.preshape(o.center, o.height / 2.0, radius, pl)
                .unwrap_or_else(|e| panic!("seed {seed} {}: {e}", o.category));
            for p in pl {
                let c = touch(w.approach(p.finger).unwrap());
                assert!((c.position[2] - o.height / 2.0).abs() < 0.004, "seed {seed}: contact height {c:?}");
            }
            assert!(w.object_shift() < 2e-3, "seed {seed} {}: shift {}", o.category, w.object_shift());
        }
    }
}

/// A cube gripped by two fingers 3 mm beside its centre of mass, lifted with μ_sim = 0.8.
fn offset_lift(patch_radius: f64, hold: LiftHold) -> preshape::world::LiftOutcome {
    let p = HandParams {
        fingertip_friction: 0.8,
        sensor_noise: false,
        spin_patch_radius: patch_radius,
        lift_hold: hold,
        ..HandParams::default()
    };
    antipodal_lift(&square(0.05, 0.0, [0.0, 0.003]), &p, 2.0)
}

#[test]
fn soft_fingertips_stop_the_swing_that_point_contacts_allow() {
    // The load's moment about the contact axis: m (g + a) · 3 mm ≈ 1.6 N · 3 mm = 4.9 mN·m at
    // the lift's peak. Two 3 mm patches resist 2 · (3π/16) · 0.8 · 3 mm · 2 N = 5.7 mN·m, so
    // the cube stays put: held rigidly, as the rigid balance predicts. Point contacts resist
    // nothing, and the cube swings until its centre of mass hangs under the axis (90°): not
    // held rigidly, and no friction could hold it so; held if swinging counts, as the swung
    // balance predicts.
    let soft = offset_lift(0.003, LiftHold::Rigid);
    assert!(soft.rotation < HandParams::default().max_lift_rotation_deg.to_radians() && soft.held, "soft: {soft:?}");
    let mu = preshape::experiment::episode::predicted_lift_friction(&soft).expect("feasible");
    assert!(mu < 0.8, "{mu} {soft:?}");
    let point = offset_lift(0.0, LiftHold::Rigid);
    assert!(point.rotation > 45f64.to_radians() && !point.held, "point: {point:?}");
    assert_eq!(preshape::experiment::episode::predicted_lift_friction(&point), None, "{point:?}");
    let swinging = offset_lift(0.0, LiftHold::Swing);
    assert!(swinging.rotation > 45f64.to_radians() && swinging.held, "swing: {swinging:?}");
    let mu = preshape::experiment::episode::predicted_lift_friction(&swinging).expect("feasible");
    assert!(mu < 0.8, "{mu} {swinging:?}");
}

#[test]
fn a_stuck_fingertip_patch_does_not_creep() {
    // The cube's centre of mass 2 mm beside the contact axis: the load's moment about it,
    // m (g + a) · 2 mm ≈ 4 mN·m even at the lift's peak, is 70 % of what the two 3 mm patches
    // resist (5.7 mN·m), so they never slide in rotation, and the cube turns only as far as
    // the compliant grip tilts (0.49° measured). A patch that only cancelled the spin it read
    // let gravity's moment turn the cube by moment·dt²/I every step: 1.32° over the full hold.
    let p =
        HandParams { fingertip_friction: 0.8, sensor_noise: false, lift_early_exit: false, ..HandParams::default() };
    let lift = antipodal_lift(&square(0.05, 0.0, [0.0, 0.002]), &p, 2.0);
    assert!(lift.held, "{lift:?}");
    assert!(lift.rotation < 0.8f64.to_radians(), "turned {:.2}°: {lift:?}", lift.rotation.to_degrees());
}
