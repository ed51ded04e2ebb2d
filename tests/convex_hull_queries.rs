//! A known problem, kept as a reproduction: parry's point query on some convex prisms says a
//! point well outside is inside. rapier's ball-against-convex contacts rest on the same
//! projection, so a fingertip sphere near such a prism can get a deep, spurious contact: the
//! README's "A known physics problem on polygons" (fingertips reported up to 20 mm inside,
//! objects shoved by more than 5 mm in 8–12 % of polygon grasps). Not fixed yet. GJK on the
//! prism's (correct) support function gives the same wrong answer, and with the prism and the
//! points scaled by 10 none is misjudged: an f32 tolerance at centimetre sizes in metres.
//!
//! `cargo test --release --test convex_hull_queries -- --ignored` runs the failing case.

use rapier3d::math::Vector;
use rapier3d::parry::query::PointQuery;
use rapier3d::parry::shape::{ConvexPolyhedron, SharedShape};

/// The cross-section of `grasp --scene scenes/novel.toml --object irregular --fingers 3
/// --seed 22` (m, body frame), whose prism misjudges the fingertip centre at step 890.
const SECTION: [[f64; 2]; 7] = [
    [0.007637769387354233, -0.0307437065251811],
    [0.02759806252016255, -0.012019657421672214],
    [0.02744869613993521, 0.023134596981699954],
    [-0.0033926672049060702, 0.03514483607422709],
    [-0.028124907509889906, 0.010959830920905366],
    [-0.026162737738092075, -0.02218096093585942],
    [-0.012183978970276009, -0.03305360886717452],
];
const HEIGHT: f64 = 0.044393582599069996;

/// The prism of a cross-section, built as `ObjectSpec::local_shape` builds it.
fn prism(section: &[[f64; 2]]) -> SharedShape {
    let h = HEIGHT as f32;
    let pts: Vec<Vector> = section
        .iter()
        .flat_map(|v| [Vector::new(v[0] as f32, v[1] as f32, -h / 2.0), Vector::new(v[0] as f32, v[1] as f32, h / 2.0)])
        .collect();
    SharedShape::convex_hull(&pts).expect("a convex prism")
}

/// The signed distance of `p` to the polyhedron by its face planes (exact for a convex
/// polyhedron: > 0 outside).
fn plane_distance(cp: &ConvexPolyhedron, p: Vector) -> f32 {
    cp.faces()
        .iter()
        .map(|f| {
            let first = cp.vertices_adj_to_face()[f.first_vertex_or_edge as usize] as usize;
            (p - cp.points()[first]).dot(f.normal)
        })
        .fold(f32::MIN, f32::max)
}

/// How many of 20,000 seeded points in a 12 × 12 × 4 cm box around the prism (those not
/// within 0.1 mm of its surface) parry calls inside when the planes put them outside, or
/// the reverse.
fn misjudged(shape: &SharedShape) -> usize {
    let cp = shape.as_convex_polyhedron().expect("a convex polyhedron");
    let mut s: u64 = 12345;
    let mut uniform = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 33) as f32 / (1u64 << 31) as f32) * 2.0 - 1.0
    };
    (0..20_000)
        .filter(|_| {
            let p = Vector::new(0.06 * uniform(), 0.06 * uniform(), 0.02 * uniform());
            let d = plane_distance(cp, p);
            d.abs() > 1e-4 && cp.project_local_point(p, true).is_inside != (d < 0.0)
        })
        .count()
}

/// A cube's prism is judged right everywhere (the control: the query is right on the shapes
/// of the papers' scenes, whose lift tests show no penetration above 0.063 mm).
#[test]
fn a_cube_prism_is_judged_right() {
    let cube = prism(&[[0.025, 0.025], [-0.025, 0.025], [-0.025, -0.025], [0.025, -0.025]]);
    assert_eq!(misjudged(&cube), 0);
}

/// The 7-gon prism: parry misjudges 134 of the points (measured), among them the fingertip
/// centre 8.5 mm outside the prism that the grasp's step 890 reads as 8.5 mm inside.
#[test]
#[ignore = "a known problem in parry's convex point query, not fixed (README, novel objects)"]
fn a_seven_gon_prism_is_judged_right() {
    let shape = prism(&SECTION);
    let cp = shape.as_convex_polyhedron().unwrap();
    let tip = Vector::new(-0.00916649, -0.04127847, -5.7321042e-5);
    assert!((plane_distance(cp, tip) - 0.00852).abs() < 1e-4);
    assert!(!cp.project_local_point(tip, true).is_inside, "the fingertip centre is outside");
    assert_eq!(misjudged(&shape), 0);
}
