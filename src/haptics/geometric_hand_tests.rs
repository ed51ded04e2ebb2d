//! Unit tests of `haptics::geometric_hand` (a file of their own to keep `geometric_hand.rs` short).

use super::*;
use crate::object::Category;
use std::f64::consts::PI;

fn square(side: f64) -> ObjectSpec {
    let h = side / 2.0;
    ObjectSpec {
        category: Category::Cube,
        section: CrossSection::Polygon(vec![[-h, -h], [h, -h], [h, h], [-h, h]]),
        height: 0.05,
        center: [0.0, 0.0],
        azimuth: 0.0,
        albedo: 0.7,
        density: 600.0,
    }
}

fn place(f: usize, az: f64) -> Placement {
    Placement { finger: f, azimuth: az }
}

#[test]
fn approach_hits_the_face_with_its_normal() {
    let mut hand = GeometricHand::new(&square(0.05), GeometricHandParams::default()).unwrap();
    hand.preshape([0.0, 0.01], 0.025, 0.08, &[place(0, 0.0), place(1, PI)]).unwrap();
    let Approach::Touch(c) = hand.approach(0).unwrap() else { panic!("miss") };
    assert!((c.position[0] - 0.025).abs() < 1e-12 && (c.position[1] - 0.01).abs() < 1e-12);
    assert!((c.normal[0] + 1.0).abs() < 1e-12 && c.normal[1].abs() < 1e-12);
    assert_eq!(hand.sense(0), Some(c));
    assert_eq!(hand.sense(1), None);
    assert!(matches!(hand.approach(2), Err(MotionError::NotPreshaped(2))));
}

#[test]
fn vertex_hit_along_bisector_gets_the_bisector_normal() {
    let mut hand = GeometricHand::new(&square(0.05), GeometricHandParams::default()).unwrap();
    hand.preshape([0.0, 0.0], 0.025, 0.08, &[place(0, PI / 4.0)]).unwrap();
    let Approach::Touch(c) = hand.approach(0).unwrap() else { panic!("miss") };
    let s = std::f64::consts::FRAC_1_SQRT_2;
    assert!((c.normal[0] + s).abs() < 1e-9 && (c.normal[1] + s).abs() < 1e-9, "{c:?}");
    // Off the bisector the limit normal tilts toward the approach direction's side.
    let m = rounded_vertex_normal([1.0, 0.0], [0.0, 1.0], [-(0.3f64.cos()), -(0.3f64.sin())]);
    assert!((m[0].hypot(m[1]) - 1.0).abs() < 1e-12);
    assert!(m[0] > 0.0 && m[1] > 0.0);
}

#[test]
fn probe_slides_across_an_edge_onto_the_next_face() {
    let mut hand = GeometricHand::new(&square(0.05), GeometricHandParams::default()).unwrap();
    hand.preshape([0.0, 0.0], 0.025, 0.08, &[place(0, 0.0)]).unwrap();
    hand.approach(0).unwrap();
    // Slide 40 mm up along the +x face: the tip ends above the corner and approaches toward the centre.
    let Approach::Touch(c) = hand.probe(0, [0.0, 0.04, 0.0]).unwrap() else { panic!("miss") };
    // Tip (0.03, 0.04) toward the origin enters through the top face y = 0.025.
    assert!((c.position[1] - 0.025).abs() < 1e-12, "{c:?}");
    assert!((c.normal[1] + 1.0).abs() < 1e-12);
}

#[test]
fn sphere_tip_touches_vertices_with_intermediate_normals() {
    let params = GeometricHandParams { tip_radius: 0.008, ..Default::default() };
    let mut hand = GeometricHand::new(&square(0.05), params).unwrap();
    hand.preshape([0.0, 0.0], 0.025, 0.1, &[place(0, 0.7)]).unwrap();
    let Approach::Touch(c) = hand.approach(0).unwrap() else { panic!("miss") };
    assert!((c.position[0] - 0.025).abs() < 1e-9 && (c.position[1] - 0.025).abs() < 1e-9, "{c:?}");
    let tip = hand.tip(0).unwrap();
    assert!(((tip[0] - 0.025).hypot(tip[1] - 0.025) - 0.008).abs() < 1e-9);
    assert!(c.normal[0] < -0.1 && c.normal[1] < -0.1);
}

#[test]
fn sensor_noise_is_seeded_and_sized() {
    let params =
        GeometricHandParams { position_noise: 0.001, normal_noise_deg: 3.0, noise_seed: 4, ..Default::default() };
    let read = |params: &GeometricHandParams| {
        let mut hand = GeometricHand::new(&square(0.05), params.clone()).unwrap();
        hand.preshape([0.0, 0.0], 0.025, 0.08, &[place(0, 0.0)]).unwrap();
        hand.approach(0).unwrap();
        (0..400).map(|_| hand.sense(0).unwrap()).collect::<Vec<_>>()
    };
    let a = read(&params);
    assert_eq!(a, read(&params));
    let n = a.len() as f64;
    let sd_y = (a.iter().map(|c| c.position[1].powi(2)).sum::<f64>() / n).sqrt();
    assert!((sd_y - 0.001).abs() < 0.0002, "{sd_y}");
    let ang = (a.iter().map(|c| (-c.normal[0]).clamp(-1.0, 1.0).acos().powi(2)).sum::<f64>() / n).sqrt();
    // Two tangential components of std σ: RMS tilt σ·√2.
    assert!((ang.to_degrees() - 3.0 * 2f64.sqrt()).abs() < 0.6, "{}", ang.to_degrees());
}

#[test]
fn circle_and_misses() {
    let spec = ObjectSpec { section: CrossSection::Circle(0.02), category: Category::Cylinder, ..square(0.05) };
    let mut hand = GeometricHand::new(&spec, GeometricHandParams::default()).unwrap();
    hand.preshape([0.005, 0.0], 0.025, 0.08, &[place(0, PI / 2.0), place(1, 0.0)]).unwrap();
    let Approach::Touch(c) = hand.approach(0).unwrap() else { panic!("miss") };
    assert!((c.position[0].hypot(c.position[1]) - 0.02).abs() < 1e-12);
    assert!((c.normal[0] * c.position[0] + c.normal[1] * c.position[1] + 0.02).abs() < 1e-12);
    // Above the object: a miss after travelling to the axis.
    hand.preshape([0.0, 0.0], 0.07, 0.08, &[place(0, 0.0)]).unwrap();
    assert!(matches!(hand.approach(0).unwrap(), Approach::Miss { .. }));
    // A degenerate object is refused.
    let flat = ObjectSpec { section: CrossSection::Polygon(vec![[0.0, 0.0]]), ..square(0.05) };
    assert!(GeometricHand::new(&flat, GeometricHandParams::default()).is_err());
    // A pre-shape inside the object is refused.
    assert!(hand.preshape([0.0, 0.0], 0.025, 0.01, &[place(0, 0.0)]).is_err());
}
