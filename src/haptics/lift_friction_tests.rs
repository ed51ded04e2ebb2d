//! Unit tests of `haptics::lift_friction` (a file of their own to keep `lift_friction.rs` short).

use super::*;

fn antipodal(f: f64) -> Vec<LiftContact> {
    vec![
        LiftContact { position: [-0.02, 0.0, 0.0], normal: [1.0, 0.0, 0.0], normal_force: f, spin_radius: 0.0 },
        LiftContact { position: [0.02, 0.0, 0.0], normal: [-1.0, 0.0, 0.0], normal_force: f, spin_radius: 0.0 },
    ]
}

#[test]
fn degenerate_input_is_none_without_panic() {
    let one = &antipodal(1.0)[..1];
    assert_eq!(lift_friction(one, [0.0; 3], [0.0, 0.0, 1.0]).value, None);
    assert_eq!(lift_friction(&[], [0.0; 3], [0.0, 0.0, 1.0]).value, None);
    let mut cs = antipodal(1.0);
    cs[1].normal_force = 0.0;
    assert_eq!(lift_friction(&cs, [0.0; 3], [0.0, 0.0, 1.0]).value, None);
    cs[1].normal_force = -1.0;
    assert_eq!(lift_friction(&cs, [0.0; 3], [0.0, 0.0, 1.0]).value, None);
    let mut cs = antipodal(1.0);
    cs[0].position[2] = f64::NAN;
    assert_eq!(lift_friction(&cs, [0.0; 3], [0.0, 0.0, 1.0]).value, None);
    let mut cs = antipodal(1.0);
    cs[0].normal = [0.0; 3];
    assert_eq!(lift_friction(&cs, [0.0; 3], [0.0, 0.0, 1.0]).value, None);
    cs[0].normal = [f64::INFINITY, 0.0, 0.0];
    assert_eq!(lift_friction(&cs, [0.0; 3], [0.0, 0.0, 1.0]).value, None);
    cs[0].normal = [1.0, 0.0, 0.0];
    cs[0].normal_force = f64::NAN;
    assert_eq!(lift_friction(&cs, [0.0; 3], [0.0, 0.0, 1.0]).value, None);
    let cs = antipodal(1.0);
    assert_eq!(lift_friction(&cs, [f64::NAN; 3], [0.0, 0.0, 1.0]).value, None);
    assert_eq!(lift_friction(&cs, [0.0; 3], [0.0, f64::INFINITY, 1.0]).value, None);
    // Two fingers on the same point are one contact.
    let mut cs = antipodal(1.0);
    cs[1].position = cs[0].position;
    let r = lift_friction(&cs, [0.0; 3], [0.0, 0.0, 1.0]);
    assert_eq!(r.value, None);
    assert_eq!(r.tangential.len(), 2);
}

#[test]
fn two_contacts_on_one_face_are_infeasible() {
    // Both normals +x: the net 2 N push cannot be cancelled by friction ⊥ x.
    let cs = [
        LiftContact { position: [-0.02, -0.01, 0.0], normal: [1.0, 0.0, 0.0], normal_force: 1.0, spin_radius: 0.0 },
        LiftContact { position: [-0.02, 0.01, 0.0], normal: [1.0, 0.0, 0.0], normal_force: 1.0, spin_radius: 0.0 },
    ];
    let r = lift_friction(&cs, [0.0; 3], [0.0, 0.0, 0.5]);
    assert_eq!(r.value, None);
    assert!((r.residual - 2.0).abs() < 1e-9, "{r:?}");
}
