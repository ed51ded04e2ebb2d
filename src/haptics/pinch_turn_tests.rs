use super::*;

fn contact(position: [f64; 3], normal: [f64; 3]) -> LiftContact {
    LiftContact { position, normal, normal_force: 2.0, spin_radius: 0.0 }
}

/// Two contacts on the faces of a 60° vertex at the origin (faces at ±30° from +x, the object
/// at x > 0), `r1` and `r2` from the vertex, pushing along the inward face normals.
fn vertex_pinch(r1: f64, r2: f64) -> (Vec<LiftContact>, Vec<[f64; 3]>) {
    let (s, c) = 30f64.to_radians().sin_cos();
    let contacts = vec![contact([r1 * c, r1 * s, 0.02], [s, -c, 0.0]), contact([r2 * c, -r2 * s, 0.02], [s, c, 0.0])];
    let push = contacts.iter().map(|c| c.normal).collect();
    (contacts, push)
}

#[test]
fn a_vertex_pinch_turns_by_the_closed_form() {
    // sin θ* = f (r2 − r1) / (2 f ρ): 1 mm of imbalance and 8 mm spheres turn it by 3.58°.
    let (contacts, push) = vertex_pinch(0.020, 0.021);
    let turn = pinch_turn(&contacts, &push, &[true, true], 0.008).unwrap();
    let expected = (0.001f64 / 0.016).asin();
    assert!((turn - expected).abs() < 1e-9, "{} vs {}", turn.to_degrees(), expected.to_degrees());
    // Balanced about the vertex: no turn.
    let (contacts, push) = vertex_pinch(0.022, 0.022);
    assert!(pinch_turn(&contacts, &push, &[true, true], 0.008).unwrap() < 1e-9);
    // Beyond 2ρ of imbalance there is no equilibrium.
    let (contacts, push) = vertex_pinch(0.005, 0.030);
    assert_eq!(pinch_turn(&contacts, &push, &[true, true], 0.008), Some(std::f64::consts::FRAC_PI_2));
}

#[test]
fn opposed_pushes_and_edge_contacts_are_not_pinches() {
    // A cube squeezed across two faces, contacts offset along them: the lines across the
    // pushes are parallel, the free motion a shift along the squeeze.
    let contacts =
        vec![contact([-0.025, 0.004, 0.02], [1.0, 0.0, 0.0]), contact([0.025, -0.003, 0.02], [-1.0, 0.0, 0.0])];
    let push: Vec<[f64; 3]> = contacts.iter().map(|c| c.normal).collect();
    assert_eq!(pinch_turn(&contacts, &push, &[true, true], 0.008), None);
    // Faces 6° from parallel: the lines meet ~0.5 m away, far beyond the grasp.
    let a = 3f64.to_radians();
    let tilted = vec![
        contact([-0.025, 0.004, 0.02], [a.cos(), a.sin(), 0.0]),
        contact([0.025, -0.003, 0.02], [-a.cos(), a.sin(), 0.0]),
    ];
    let push: Vec<[f64; 3]> = tilted.iter().map(|c| c.normal).collect();
    assert_eq!(pinch_turn(&tilted, &push, &[true, true], 0.008), None);
    // A fingertip on an edge rolls around it instead: the model does not apply.
    let (contacts, push) = vertex_pinch(0.020, 0.021);
    assert_eq!(pinch_turn(&contacts, &push, &[true, false], 0.008), None);
    assert_eq!(pinch_turn(&contacts[..1], &push[..1], &[true], 0.008), None);
}
