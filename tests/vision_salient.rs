//! Scale selection and salient-point localisation on analytic images.
mod vision_support;

use preshape::vision::{Measurements, SalientKind, VisionParams};
use vision_support::{Scene, Shape};

#[test]
fn disc_blob_scale_is_radius_over_root_two() {
    let params = VisionParams::default();
    for r in [3.0, 4.5, 6.0, 8.0, 11.0, 15.0, 20.0] {
        let mut s = Scene::new(128, 128);
        let c = [63.3, 64.6];
        s.shapes.push(Shape::Disc(c, r, 0.8));
        let m = Measurements::new(&s.render(), &params).unwrap();
        let best = m
            .salient_points()
            .iter()
            .filter(|p| p.kind == SalientKind::Blob)
            .max_by(|a, b| a.strength.total_cmp(&b.strength))
            .expect("a blob");
        let expect = r / 2f64.sqrt();
        let octaves = (best.scale / expect).log2().abs();
        eprintln!("disc r={r}: σ={:.2} expected {expect:.2} ({octaves:.3} octaves)", best.scale);
        // Required: within half an octave; the sub-level refinement achieves ~0.06.
        assert!(octaves <= 0.15, "r={r}: σ={:.2}, expected {expect:.2}", best.scale);
        let d = (best.x - c[0]).hypot(best.y - c[1]);
        assert!(d < 1.0, "r={r}: blob at ({:.2}, {:.2})", best.x, best.y);
    }
}

#[test]
fn step_edge_edgels_lie_on_the_edge() {
    // A straight step edge through the image at an oblique angle, with noise.
    let mut s = Scene::new(96, 96);
    let (a, b) = ([10.0, -40.0], [70.0, 140.0]); // edge line, darker region to its left
    s.shapes.push(Shape::Polygon(vec![a, b, [200.0, 140.0], [200.0, -40.0]], 0.8));
    s.noise = 0.01;
    let m = Measurements::new(&s.render(), &VisionParams::default()).unwrap();
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    let len = dx.hypot(dy);
    let normal = (dx / len, -dy / len); // unit normal (to the right of a→b is +x-ish)
    let edgels: Vec<_> = m.salient_points().iter().filter(|p| p.kind == SalientKind::Edgel).collect();
    assert!(edgels.len() > 60, "only {} edgels along a 90 px edge", edgels.len());
    let mut on_edge = 0;
    for p in &edgels {
        let dist = ((p.x - a[0]) * dy - (p.y - a[1]) * dx).abs() / len;
        if dist <= 1.0 {
            on_edge += 1;
            // The gradient points from dark (left) to bright (right): along (dy, -dx)/len.
            let g = (p.orientation.cos(), p.orientation.sin());
            let cosang = g.0 * (dy / len) + g.1 * (-dx / len);
            assert!(cosang > 0.99, "edgel orientation off by {:.1}°", cosang.acos().to_degrees());
        }
    }
    let _ = normal;
    // Noise-only edgels away from the edge must be rare.
    assert!(on_edge as f64 >= 0.95 * edgels.len() as f64, "{on_edge} of {} edgels on the edge", edgels.len());
}

#[test]
fn square_corners_are_found_as_corners() {
    let mut s = Scene::new(128, 128);
    let v = [[48.0, 48.0], [80.0, 48.0], [80.0, 80.0], [48.0, 80.0]];
    s.shapes.push(Shape::Polygon(v.to_vec(), 0.75));
    let m = Measurements::new(&s.render(), &VisionParams::default()).unwrap();
    let corners: Vec<_> = m.salient_points().iter().filter(|p| p.kind == SalientKind::Corner).collect();
    for c in v {
        // The γ-normalised corner maximum sits inside the corner, on its bisector, about one
        // scale away from the vertex (a property of s_corner, not of the implementation).
        let p = corners
            .iter()
            .min_by(|a, b| (a.x - c[0]).hypot(a.y - c[1]).total_cmp(&(b.x - c[0]).hypot(b.y - c[1])))
            .expect("corners");
        let (dx, dy) = (p.x - c[0], p.y - c[1]);
        let d = dx.hypot(dy);
        assert!(d < p.scale, "corner near {c:?} is {d:.1} px away at σ = {:.1}", p.scale);
        let inward = (64.0 - c[0], 64.0 - c[1]);
        let cos_bisector = (dx * inward.0 + dy * inward.1) / (d * inward.0.hypot(inward.1));
        assert!(cos_bisector > 0.99, "corner off the bisector of {c:?}");
        // Chomat's orientation: the gradient points along the bisector (dark outside → bright inside).
        let g = (p.orientation.cos(), p.orientation.sin());
        let cos_g = (g.0 * inward.0 + g.1 * inward.1) / inward.0.hypot(inward.1);
        assert!(cos_g > 0.97, "corner orientation off the bisector at {c:?}: cos {cos_g:.3}");
    }
}

#[test]
fn measurements_are_deterministic_and_validate_params() {
    let mut s = Scene::new(64, 64);
    s.shapes.push(Shape::Disc([30.0, 33.0], 9.0, 0.9));
    let img = s.render();
    let p = VisionParams::default();
    let a = Measurements::new(&img, &p).unwrap();
    let b = Measurements::new(&img, &p).unwrap();
    assert_eq!(a.salient_points(), b.salient_points());
    // Projected texels occupy distinct pixels (one intrinsic scale per salient point).
    let mut px: Vec<(i64, i64)> = a
        .salient_points()
        .iter()
        .filter(|p| p.kind != SalientKind::Edgel)
        .map(|p| (p.x.round() as i64, p.y.round() as i64))
        .collect();
    let n = px.len();
    px.sort();
    px.dedup();
    assert!(n > 0 && px.len() == n);
    let bad = VisionParams { edgel_threshold: 2.0, ..p.clone() };
    assert!(Measurements::new(&img, &bad).is_err());
    assert!(Measurements::new(&image::GrayImage::new(4, 4), &p).is_err());
    let text = toml::to_string(&p).unwrap();
    assert_eq!(toml::from_str::<VisionParams>(&text).unwrap(), p);
}

#[test]
fn pure_noise_yields_few_edgels() {
    let mut s = Scene::new(128, 128);
    s.noise = 0.02;
    s.gradient = [0.001, 0.0];
    let m = Measurements::new(&s.render(), &VisionParams::default()).unwrap();
    let n = m.count(SalientKind::Edgel);
    assert!(n < 30, "{n} edgels on pure noise");
}
