//! Unit tests of `object::spec` (a file of their own to keep `spec.rs` short).
use super::*;
use crate::object::params::CategoryMix;
use crate::object::sections::triangle_angles;
use crate::rng::{stream, Stage};

#[test]
fn sampled_objects_respect_their_distributions() {
    let params = ObjectParams::default();
    for seed in 0..200 {
        let mut rng = stream(seed, 0, Stage::Object);
        let o = ObjectSpec::sample(&params, &mut rng);
        assert!((0.038..=0.062).contains(&o.height), "{o:?}");
        assert!(o.center[0].abs() <= 0.024 + 1e-12);
        let gt = o.ground_truth();
        match o.category {
            Category::Cube => {
                assert_eq!(gt.face_normals.len(), 4);
                // Opposite faces of a parallelogram are exactly antiparallel.
                let (n0, n2) = (gt.face_normals[0], gt.face_normals[2]);
                assert!((n0[0] + n2[0]).abs() < 1e-9 && (n0[1] + n2[1]).abs() < 1e-9);
            }
            Category::Triangle => {
                let vs = match &o.section {
                    CrossSection::Polygon(v) => v.clone(),
                    _ => unreachable!(),
                };
                let side = |i: usize, j: usize| (vs[i][0] - vs[j][0]).hypot(vs[i][1] - vs[j][1]);
                let ang = triangle_angles([side(1, 2), side(0, 2), side(0, 1)]).unwrap();
                for a in ang {
                    assert!((50.0 - 1e-6..=70.0 + 1e-6).contains(&a.to_degrees()), "{ang:?}");
                }
            }
            Category::Cylinder => assert!(gt.face_normals.is_empty()),
            _ => unreachable!("the default mix has the papers' categories only"),
        }
        // Normals point away from the centre.
        for (n, m) in gt.face_normals.iter().zip(&gt.face_midpoints) {
            assert!(n[0] * (m[0] - o.center[0]) + n[1] * (m[1] - o.center[1]) > 0.0);
        }
    }
}

#[test]
fn novel_categories_have_their_shapes() {
    let params = ObjectParams::default();
    for seed in 0..100 {
        let mut rng = stream(seed, 0, Stage::Object);
        let rect = ObjectSpec::sample_category(&params, Category::Rectangle, &mut rng);
        let CrossSection::Polygon(vs) = &rect.section else { panic!("a rectangle is a polygon") };
        let side = |i: usize| (vs[i][0] - vs[(i + 1) % 4][0]).hypot(vs[i][1] - vs[(i + 1) % 4][1]);
        let aspect = side(0) / side(1);
        assert!((1.2 - 1e-9..=2.0 + 1e-9).contains(&aspect), "aspect {aspect}");
        assert_eq!(rect.ground_truth().symmetry, Some(2));
        let poly = ObjectSpec::sample_category(&params, Category::Polygon, &mut rng);
        let gt = poly.ground_truth();
        assert!((5..=8).contains(&gt.vertices.len()));
        assert_eq!(gt.symmetry, Some(gt.vertices.len() as u32));
        let irr = ObjectSpec::sample_category(&params, Category::Irregular, &mut rng);
        let CrossSection::Polygon(vs) = &irr.section else { panic!("an irregular prism is a polygon") };
        assert!(crate::object::polygon::interior_angles_deg(vs).is_some(), "convex");
        for o in [&rect, &poly, &irr] {
            for (n, m) in o.ground_truth().face_normals.iter().zip(&o.ground_truth().face_midpoints) {
                assert!(n[0] * (m[0] - o.center[0]) + n[1] * (m[1] - o.center[1]) > 0.0);
            }
        }
    }
}

#[test]
fn the_mix_is_exact_for_extreme_weights() {
    let mix = |cube, triangle, cylinder| CategoryMix {
        cube,
        triangle,
        cylinder,
        rectangle: 0.0,
        polygon: 0.0,
        irregular: 0.0,
        mesh: 0.0,
    };
    let below_one = 1.0 - f64::EPSILON / 2.0;
    // The largest draw never lands on a category of weight 0.
    assert_eq!(mix(1.0, 1.0, 0.0).choose(below_one), Category::Triangle);
    assert_eq!(mix(1.0, 0.0, 0.0).choose(below_one), Category::Cube);
    assert_eq!(mix(0.0, 1.0, 0.0).choose(0.0), Category::Triangle);
    assert_eq!(mix(5e-324, 0.0, 0.0).choose(0.7), Category::Cube);
    let m = mix(1e308, 1e308, 0.0);
    assert_eq!((m.choose(0.25), m.choose(0.75)), (Category::Cube, Category::Triangle));
    // The default weights choose as the plain cumulative sum does (results unchanged).
    let m = mix(1.0, 1.0, 1.0);
    for (u, c) in [(0.3, Category::Cube), (0.5, Category::Triangle), (0.7, Category::Cylinder)] {
        assert_eq!(m.choose(u), c);
    }
}

#[test]
fn mass_follows_density_and_volume() {
    let params = ObjectParams::default();
    let mut rng = stream(1, 0, Stage::Object);
    let o = ObjectSpec::sample_category(&params, Category::Cylinder, &mut rng);
    let r = match o.section {
        CrossSection::Circle(r) => r,
        _ => unreachable!(),
    };
    assert!((o.mass() - PI * r * r * o.height * 600.0).abs() < 1e-12);
}

#[test]
fn shapes_have_the_sampled_extent() {
    let params = ObjectParams::default();
    let mut rng = stream(2, 0, Stage::Object);
    for cat in Category::ALL {
        let o = ObjectSpec::sample_category(&params, cat, &mut rng);
        let (shape, local) = o.local_shape();
        let aabb = shape.compute_aabb(&local);
        let ext = aabb.maxs - aabb.mins;
        assert!((ext.z as f64 - o.height).abs() < 1e-5, "{cat}: {ext:?}");
    }
}
