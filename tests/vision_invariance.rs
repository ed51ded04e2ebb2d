//! Rotation invariance, scale tolerance and specificity of sampled features on prism images.
mod vision_support;

use preshape::rng::PreshapeRng;
use preshape::vision::generate::{sample_edgel_pair, sample_texel};
use preshape::vision::{expand_feature, Feature, Measurements, SalientKind, VisionParams};
use rand::SeedableRng;
use vision_support::{angle_diff, median, prism_image, prism_image_shadowed, Prism};

const N: usize = 24;

fn measure(prism: Prism, angle: f64, zoom: f64, seed: u64) -> Measurements {
    Measurements::new(&prism_image(prism, angle, zoom, [0.0, 0.0], seed), &VisionParams::default()).unwrap()
}

/// `N` features of each family (texels, 2-edgel compounds, 3-primitive compounds) from `m`.
fn sample_families(m: &Measurements, seed: u64) -> [Vec<Feature>; 3] {
    let p = VisionParams::default();
    let mut rng = PreshapeRng::seed_from_u64(seed);
    let texels: Vec<Feature> = (0..N).filter_map(|_| sample_texel(m, &mut rng)).collect();
    let pairs: Vec<Feature> = (0..N).filter_map(|_| sample_edgel_pair(m, &p, &mut rng)).collect();
    let triples: Vec<Feature> = pairs.iter().filter_map(|f| expand_feature(f, m, &p, &mut rng)).collect();
    [texels, pairs, triples]
}

const FAMILIES: [&str; 3] = ["texels", "2-edgel compounds", "3-primitive compounds"];

fn measure_shadowed(prism: Prism, angle: f64, seed: u64, shadow: Option<[f64; 2]>) -> Measurements {
    let img = prism_image_shadowed(prism, angle, 1.0, [0.0, 0.0], seed, shadow);
    Measurements::new(&img, &VisionParams::default()).unwrap()
}

#[test]
fn values_and_orientations_survive_rotation() {
    let base = 0.1;
    // Without and with a cast shadow that keeps its direction while the object turns (as in
    // the renderer's views); the per-feature fraction is only required without the shadow.
    for (prism, shadow) in [
        (Prism::Square, None),
        (Prism::Triangle, None),
        (Prism::Square, Some([6.0, 4.0])),
        (Prism::Triangle, Some([6.0, 4.0])),
    ] {
        let m0 = measure_shadowed(prism, base, 1, shadow);
        let fam = sample_families(&m0, 7);
        let period = std::f64::consts::TAU / prism.symmetry() as f64;
        for deg in [30.0f64, 60.0, 90.0, 145.0] {
            let rot = deg.to_radians();
            let m = measure_shadowed(prism, base + rot, 2 + deg as u64, shadow);
            for (k, fs) in fam.iter().enumerate() {
                assert!(fs.len() >= 20, "{prism:?}: only {} {}", fs.len(), FAMILIES[k]);
                let mut vals = Vec::new();
                let mut errs = Vec::new();
                for f in fs {
                    let a = f.evaluate(&m0).expect("reference points in the source image");
                    let b = f.evaluate(&m).expect("reference points in the rotated image");
                    vals.push(b.value);
                    // A symmetric prism maps onto itself under 2π/n, so the best match may be
                    // an equivalent part: compare modulo the symmetry period.
                    errs.push(angle_diff(b.orientation - a.orientation, rot, period).to_degrees());
                }
                let within = errs.iter().filter(|&&e| e <= 5.0).count() as f64 / errs.len() as f64;
                let (mv, me) = (median(&vals), median(&errs));
                assert!(mv >= 0.9, "{prism:?} {shadow:?} {deg}° {}: median value {mv:.3}", FAMILIES[k]);
                assert!(me <= 5.0, "{prism:?} {shadow:?} {deg}° {}: median orientation error {me:.1}°", FAMILIES[k]);
                // Texels at a symmetry centre (the prism's centroid blob) have no defined gradient
                // orientation (Chomat's rule then reads noise), so the fraction is checked on
                // compounds only.
                eprintln!(
                    "{prism:?} shadow {shadow:?} {deg}° {}: median {mv:.3}, orientation error median {me:.1}°, {:.0} % within 5°",
                    FAMILIES[k],
                    100.0 * within
                );
                assert!(
                    k == 0 || shadow.is_some() || within >= 0.75,
                    "{prism:?} {deg}° {}: only {:.0} % within 5°",
                    FAMILIES[k],
                    100.0 * within
                );
            }
        }
    }
}

#[test]
fn values_tolerate_zoom() {
    for prism in [Prism::Square, Prism::Triangle] {
        let m0 = measure(prism, 0.3, 1.0, 3);
        let fam = sample_families(&m0, 9);
        for zoom in [0.8, 1.25] {
            let m = measure(prism, 0.3, zoom, 4);
            for (k, fs) in fam.iter().enumerate() {
                let vals: Vec<f64> = fs.iter().map(|f| f.evaluate(&m).unwrap().value).collect();
                let mv = median(&vals);
                assert!(mv >= 0.85, "{prism:?} zoom {zoom} {}: median value {mv:.3}", FAMILIES[k]);
                eprintln!("{prism:?} zoom {zoom} {}: median value {mv:.3}", FAMILIES[k]);
            }
            // Scale covariance of the salient points themselves: the prism's central blob
            // (its strongest) changes scale with the zoom. (Matched texels need not be the same
            // texel: blob-like texels are similar to each other, so no per-feature check.)
            let blob = |m: &Measurements| {
                m.salient_points()
                    .iter()
                    .filter(|p| p.kind == SalientKind::Blob)
                    .max_by(|a, b| a.strength.total_cmp(&b.strength))
                    .map(|p| p.scale)
                    .expect("a blob")
            };
            let ratio = blob(&m) / blob(&m0);
            assert!((ratio / zoom).log2().abs() < 0.25, "{prism:?} zoom {zoom}: central blob scale ratio {ratio:.2}");
        }
    }
}

#[test]
fn compounds_prefer_their_own_category() {
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    for (src, other) in [(Prism::Square, Prism::Triangle), (Prism::Triangle, Prism::Square)] {
        let mut same = Vec::new();
        let mut diff = Vec::new();
        for (i, angle) in [0.2, 1.3].into_iter().enumerate() {
            let m0 = measure(src, angle, 1.0, 20 + i as u64);
            let fam = sample_families(&m0, 5 + i as u64);
            let compounds: Vec<&Feature> = fam[1].iter().chain(&fam[2]).collect();
            for (j, (a, z)) in [(0.7, 0.9), (2.0, 1.0), (2.9, 1.1)].into_iter().enumerate() {
                let ms = measure(src, a, z, 40 + j as u64);
                let md = measure(other, a, z, 50 + j as u64);
                for f in &compounds {
                    same.push(f.evaluate(&ms).unwrap().value);
                    diff.push(f.evaluate(&md).unwrap().value);
                }
            }
        }
        let (s, d) = (mean(&same), mean(&diff));
        eprintln!(
            "{src:?} compounds: mean {s:.3} on {src:?}, {d:.3} on {other:?} ({} features x 3 images)",
            same.len() / 3
        );
        assert!(s > d + 0.02, "{src:?} compounds: {s:.3} on {src:?} vs {d:.3} on {other:?}");
    }
}

#[test]
fn features_round_trip_through_serde_and_are_deterministic() {
    let m = measure(Prism::Square, 0.4, 1.0, 5);
    let a = sample_families(&m, 3);
    let b = sample_families(&m, 3);
    assert_eq!(a, b);
    for f in a.iter().flatten() {
        let text = serde_json::to_string(f).unwrap();
        let back: Feature = serde_json::from_str(&text).unwrap();
        assert_eq!(&back, f);
        assert_eq!(back.evaluate(&m), f.evaluate(&m));
    }
    // A feature sampled from an image matches itself perfectly there.
    for f in a.iter().flatten() {
        assert!(f.evaluate(&m).unwrap().value > 0.999);
    }
    // Malformed data is rejected rather than evaluated.
    let mut bad = a[1][0].clone();
    bad.reference.response.pop();
    assert!(bad.evaluate(&m).is_none());
}
