//! Point queries on convex prisms, where rapier's ball-against-convex contacts start.
//!
//! parry's own `ConvexPolyhedron` answers them with GJK in f32, and at centimetre sizes in
//! metres it says some points well outside a prism are inside: a fingertip sphere near such a
//! prism got a deep, spurious contact (fingertips up to 20 mm inside, objects shoved by more
//! than 5 mm in 8–12 % of polygon grasps, before the fix). Scaled by 10, no point is
//! misjudged: a tolerance, not the support function. That failing case stays as an ignored
//! reproduction (`cargo test --release --test convex_hull_queries -- --ignored`). Our objects
//! use `ExactHull` instead, whose projection is exact over the face planes and polygons; the
//! tests below hold it to the planes everywhere and to closed-form distances.

use rapier3d::math::Vector;
use rapier3d::parry::query::PointProjection;
use rapier3d::parry::query::PointQuery;
use rapier3d::parry::shape::{ConvexPolyhedron, SharedShape};

use preshape::object::exact_hull::ExactHull;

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

/// The prism's vertices of a cross-section, as `ObjectSpec::local_shape` builds them.
fn prism_points(section: &[[f64; 2]]) -> Vec<Vector> {
    let h = HEIGHT as f32;
    section
        .iter()
        .flat_map(|v| [Vector::new(v[0] as f32, v[1] as f32, -h / 2.0), Vector::new(v[0] as f32, v[1] as f32, h / 2.0)])
        .collect()
}

/// parry's own prism of a cross-section.
fn prism(section: &[[f64; 2]]) -> SharedShape {
    SharedShape::convex_hull(&prism_points(section)).expect("a convex prism")
}

/// Our prism of a cross-section, as the objects' colliders are built.
fn exact_prism(section: &[[f64; 2]]) -> ExactHull {
    ExactHull::from_points(&prism_points(section)).expect("a convex prism")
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
fn misjudged(cp: &ConvexPolyhedron, project: impl Fn(Vector) -> PointProjection) -> usize {
    let mut s: u64 = 12345;
    let mut uniform = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 33) as f32 / (1u64 << 31) as f32) * 2.0 - 1.0
    };
    (0..20_000)
        .filter(|_| {
            let p = Vector::new(0.06 * uniform(), 0.06 * uniform(), 0.02 * uniform());
            let d = plane_distance(cp, p);
            d.abs() > 1e-4 && project(p).is_inside != (d < 0.0)
        })
        .count()
}

/// A cube's prism is judged right everywhere (the control: the query is right on the shapes
/// of the papers' scenes, whose lift tests show no penetration above 0.063 mm).
#[test]
fn a_cube_prism_is_judged_right() {
    let cube = prism(&[[0.025, 0.025], [-0.025, 0.025], [-0.025, -0.025], [0.025, -0.025]]);
    let cp = cube.as_convex_polyhedron().unwrap();
    assert_eq!(misjudged(cp, |p| cp.project_local_point(p, true)), 0);
}

/// The 7-gon prism: parry misjudges 134 of the points (measured), among them the fingertip
/// centre 8.5 mm outside the prism that the grasp's step 890 reads as 8.5 mm inside.
#[test]
#[ignore = "a known problem in parry's own convex point query; our objects use ExactHull"]
fn parry_judges_the_seven_gon_prism_right() {
    let shape = prism(&SECTION);
    let cp = shape.as_convex_polyhedron().unwrap();
    assert!(!cp.project_local_point(TIP, true).is_inside, "the fingertip centre is outside");
    assert_eq!(misjudged(cp, |p| cp.project_local_point(p, true)), 0);
}

/// The fingertip centre of step 890 (m, body frame), 8.5 mm outside the 7-gon prism.
const TIP: Vector = Vector::new(-0.00916649, -0.04127847, -5.7321042e-5);

/// `ExactHull` judges every point around the 7-gon prism as its face planes do, and the
/// fingertip centre that parry calls inside is outside, 8.52 mm from the prism.
#[test]
fn the_exact_hull_judges_the_seven_gon_prism_right() {
    let hull = exact_prism(&SECTION);
    let cp = hull.polyhedron();
    assert!((plane_distance(cp, TIP) - 0.00852).abs() < 1e-4);
    let proj = hull.project_local_point(TIP, true);
    assert!(!proj.is_inside);
    assert!(((proj.point - TIP).length() - plane_distance(cp, TIP)).abs() < 1e-6);
    assert_eq!(misjudged(cp, |p| hull.project_local_point(p, true)), 0);
}

/// The distance from a point to a prism is the 2-D distance to its cross-section combined
/// with the height overshoot (a prism is the product of a polygon and an interval), and the
/// inside depth is the nearest of the side and cap planes.
fn worst_distance_error(section: &[[f64; 2]], points: usize, seed: u64) -> f32 {
    let hull = exact_prism(section);
    let half = (HEIGHT / 2.0) as f32;
    let edges: Vec<(Vector, Vector)> = (0..section.len())
        .map(|k| {
            let (a, b) = (section[k], section[(k + 1) % section.len()]);
            (Vector::new(a[0] as f32, a[1] as f32, 0.0), Vector::new(b[0] as f32, b[1] as f32, 0.0))
        })
        .collect();
    // Signed 2-D distance to the (counter-clockwise) section: > 0 outside.
    let section_distance = |x: f32, y: f32| {
        let q = Vector::new(x, y, 0.0);
        let nearest = edges
            .iter()
            .map(|&(a, b)| {
                let t = ((q - a).dot(b - a) / (b - a).length_squared()).clamp(0.0, 1.0);
                (a + (b - a) * t - q).length()
            })
            .fold(f32::MAX, f32::min);
        let inside = edges.iter().all(|&(a, b)| (b - a).cross(q - a).z >= 0.0);
        if inside {
            -nearest
        } else {
            nearest
        }
    };
    let mut s: u64 = seed;
    let mut uniform = move || {
        s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        ((s >> 33) as f32 / (1u64 << 31) as f32) * 2.0 - 1.0
    };
    let mut worst = 0.0f32;
    for _ in 0..points {
        let p = Vector::new(0.06 * uniform(), 0.06 * uniform(), 0.04 * uniform());
        let (dxy, dz) = (section_distance(p.x, p.y), p.z.abs() - half);
        let expected =
            if dxy <= 0.0 && dz <= 0.0 { dxy.max(dz) } else { (dxy.max(0.0).powi(2) + dz.max(0.0).powi(2)).sqrt() };
        let proj = hull.project_local_point(p, false);
        let d = (proj.point - p).length() * if proj.is_inside { -1.0 } else { 1.0 };
        worst = worst.max((d - expected).abs());
    }
    worst
}

/// `ExactHull` agrees with the prism's closed form to 1e-6 m on 20,000 points around the
/// 7-gon.
#[test]
fn exact_hull_distances_match_the_prism_closed_form() {
    let worst = worst_distance_error(&SECTION, 20_000, 777);
    assert!(worst < 1e-6, "worst distance error {worst} m");
}

/// The same on 40 random convex polygons as the novel scene draws them (4–7 vertices) and
/// the regular 5–8-gons, 2,000 points each.
#[test]
fn exact_hull_distances_match_on_sampled_polygons() {
    use preshape::object::params::IrregularParams;
    use preshape::object::polygon::{regular, sample_irregular};
    use preshape::rng::{stream, Stage};
    let params = IrregularParams::default();
    let mut sections: Vec<Vec<[f64; 2]>> =
        (0..40u64).map(|k| sample_irregular(&params, &mut stream(k, 0, Stage::Object))).collect();
    sections.extend((5..=8).map(|n| regular(n, 0.03)));
    for (k, section) in sections.iter().enumerate() {
        let worst = worst_distance_error(section, 2_000, 1000 + k as u64);
        assert!(worst < 1e-6, "section {k} ({} vertices): worst distance error {worst} m", section.len());
    }
}

/// A finely tessellated hull (a 64-, 256- and 400-sided prism, as a user mesh of a cylinder
/// would be): parry merges its nearly parallel side triangles into a few faces that keep their
/// first triangle's plane (millimetres off), so `ExactHull` falls back to the hull's own
/// triangles and stays exact.
#[test]
fn exact_hull_stays_exact_on_finely_tessellated_hulls() {
    use preshape::object::polygon::regular;
    for n in [64, 256, 400] {
        let worst = worst_distance_error(&regular(n, 0.03), 4_000, 5 + n as u64);
        assert!(worst < 1e-6, "{n}-gon prism: worst distance error {worst} m");
    }
}
