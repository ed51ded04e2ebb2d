//! Geometric compounds (Algorithm 3.6): link geometry and translation behaviour.
mod vision_support;

use preshape::rng::PreshapeRng;
use preshape::vision::generate::sample_edgel_pair;
use preshape::vision::{
    expand_feature, Feature, Link, Measurements, Placement, Primitive, PrimitiveKind, VisionParams,
};
use rand::{RngExt, SeedableRng};
use vision_support::{prism_image, Prism};

#[test]
fn link_follows_algorithm_3_6_and_inverts() {
    let mut rng = PreshapeRng::seed_from_u64(11);
    for _ in 0..200 {
        let prev = Placement {
            position: [rng.random_range(0.0..100.0), rng.random_range(0.0..100.0)],
            orientation: rng.random_range(0.0..std::f64::consts::TAU),
            scale: rng.random_range(0.5..10.0),
        };
        let l = Link {
            distance: rng.random_range(0.1..20.0),
            direction: rng.random_range(0.0..std::f64::consts::TAU),
            rotation: rng.random_range(0.0..std::f64::consts::TAU),
            scale_ratio: rng.random_range(0.3..3.0),
        };
        let next = l.apply(&prev);
        let a = prev.orientation + l.direction;
        let expect = [
            prev.position[0] + prev.scale * l.distance * a.cos(),
            prev.position[1] + prev.scale * l.distance * a.sin(),
        ];
        assert!((next.position[0] - expect[0]).abs() < 1e-9 && (next.position[1] - expect[1]).abs() < 1e-9);
        assert!((next.scale - prev.scale * l.scale_ratio).abs() < 1e-9);
        let back = Link::between(&prev, &next);
        let again = back.apply(&prev);
        assert!((again.position[0] - next.position[0]).abs() < 1e-9);
        assert!((again.position[1] - next.position[1]).abs() < 1e-9);
        assert!(
            (again.orientation - next.orientation)
                .rem_euclid(std::f64::consts::TAU)
                .min((next.orientation - again.orientation).rem_euclid(std::f64::consts::TAU))
                < 1e-9
        );
        assert!((again.scale - next.scale).abs() < 1e-9);
    }
}

#[test]
fn compounds_follow_a_translated_object() {
    let p = VisionParams::default();
    let m0 = Measurements::new(&prism_image(Prism::Square, 0.5, 1.0, [0.0, 0.0], 1), &p).unwrap();
    let shift = [9.0, -6.0];
    let m1 = Measurements::new(&prism_image(Prism::Square, 0.5, 1.0, shift, 2), &p).unwrap();
    let mut rng = PreshapeRng::seed_from_u64(2);
    let mut moved = 0;
    let mut total = 0;
    for _ in 0..20 {
        let Some(f) = sample_edgel_pair(&m0, &p, &mut rng).and_then(|f| expand_feature(&f, &m0, &p, &mut rng)) else {
            continue;
        };
        assert_eq!(f.len(), 3);
        assert!(f.evaluate(&m0).unwrap().value > 0.999);
        let b = f.evaluate(&m1).unwrap();
        assert!(b.value > 0.9, "value {:.3} after translation", b.value);
        // The best match lies on the moved object (the square is symmetric and its edges are
        // straight, so the match may be an equivalent part rather than the very same one).
        total += 1;
        let c = [64.0 + shift[0], 64.0 + shift[1]];
        let r = (b.position[0] - c[0]).hypot(b.position[1] - c[1]);
        let circum = 0.050 * vision_support::PX_PER_M / 2f64.sqrt();
        if r <= circum + 2.0 {
            moved += 1;
        }
    }
    assert!(total >= 15 && moved == total, "{moved} of {total} matches on the moved object");
}

#[test]
fn feature_without_reference_points_has_no_value() {
    let p = VisionParams::default();
    let flat = image::GrayImage::from_pixel(64, 64, image::Luma([90]));
    let m = Measurements::new(&flat, &p).unwrap();
    assert!(m.salient_points().is_empty());
    let f = Feature { reference: Primitive { kind: PrimitiveKind::Edgel, response: vec![1.0, 0.0] }, chain: vec![] };
    assert!(f.evaluate(&m).is_none());
}

/// The branch-and-bound evaluation of a compound equals the plain maximum of `value_at` over
/// the reference points (first point on ties), bit for bit: compounds of 2 to 6 primitives
/// grown on one image, evaluated on it and on other images (strong and weak matches), and
/// with the stored vectors perturbed and some zeroed (values tied at 0); and above floors.
#[test]
fn bounded_evaluation_equals_the_plain_maximum() {
    let p = VisionParams::default();
    let images: Vec<Measurements> = [(Prism::Square, 0.3, 1), (Prism::Triangle, 1.1, 2), (Prism::Square, 2.0, 3)]
        .iter()
        .map(|&(prism, angle, seed)| Measurements::new(&prism_image(prism, angle, 1.0, [2.0, -3.0], seed), &p).unwrap())
        .collect();
    let plain = |f: &Feature, m: &Measurements| {
        let mut buf = Vec::new();
        let mut best: Option<(f64, usize)> = None;
        for &i in m.indices_of(f.reference.kind) {
            let v = f.value_at(m, i, &mut buf);
            if best.is_none_or(|(bv, _)| v > bv) {
                best = Some((v, i));
            }
        }
        best
    };
    let mut rng = PreshapeRng::seed_from_u64(5);
    let mut checked = 0;
    for trial in 0..60 {
        let m0 = &images[trial % images.len()];
        let Some(mut f) = preshape::vision::sample_feature(m0, &p, &mut rng) else { continue };
        for _ in 0..(1 + trial % 5) {
            if let Some(g) = expand_feature(&f, m0, &p, &mut rng) {
                f = g;
            }
        }
        if trial % 3 == 1 {
            for (_, prim) in f.chain.iter_mut() {
                prim.response.iter_mut().for_each(|v| *v += 0.3 * (rng.random::<f64>() - 0.5));
            }
        }
        if trial % 7 == 3 {
            f.reference.response.iter_mut().for_each(|v| *v = 0.0);
        }
        for m in &images {
            let got = f.evaluate(m).map(|b| (b.value.to_bits(), b.reference));
            let want = plain(&f, m).map(|(v, i)| (v.to_bits(), i));
            assert_eq!(got, want, "trial {trial}: {} primitives", f.len());
            checked += (f.len() > 1) as usize;
            // Above a floor: the same match when the value exceeds it, else nothing.
            for floor in [0.0, 0.5, 0.8, 0.95, want.map_or(0.0, |w| f64::from_bits(w.0)), 2.0] {
                let above = f.evaluate_above(m, floor).map(|b| (b.value.to_bits(), b.reference));
                assert_eq!(above, want.filter(|w| f64::from_bits(w.0) > floor), "trial {trial}, floor {floor}");
            }
        }
    }
    assert!(checked > 100, "{checked}");
}

/// Expansion stops at `max_primitives`: a compound of that many primitives is not grown.
#[test]
fn expansion_stops_at_the_largest_compound() {
    let p = VisionParams { max_primitives: 3, ..VisionParams::default() };
    let m = Measurements::new(&prism_image(Prism::Square, 0.4, 1.0, [0.0, 0.0], 4), &p).unwrap();
    let mut rng = PreshapeRng::seed_from_u64(9);
    let mut grown = 0;
    for _ in 0..20 {
        let Some(mut f) = sample_edgel_pair(&m, &p, &mut rng) else { continue };
        while let Some(g) = expand_feature(&f, &m, &p, &mut rng) {
            f = g;
        }
        assert!(f.len() <= 3, "{}", f.len());
        grown += (f.len() == 3) as usize;
    }
    assert!(grown > 0);
}
