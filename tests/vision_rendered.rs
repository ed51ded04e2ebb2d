//! The feature space on the ray tracer's images (not a test rasteriser): sampled
//! features keep their value when the object turns, and their orientation follows it.

use preshape::object::{Category, ObjectSpec};
use preshape::render::Renderer;
use preshape::rng::{stream, PreshapeRng, Stage};
use preshape::scene::Scene;
use preshape::vision::generate::{sample_edgel_pair, sample_texel};
use preshape::vision::{expand_feature, Feature, Measurements};
use rand::SeedableRng;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// |a − b| modulo `period`, in [0, period/2].
fn angle_diff_mod(a: f64, b: f64, period: f64) -> f64 {
    let d = (a - b).rem_euclid(period);
    d.min(period - d)
}

#[test]
fn rendered_prisms_keep_feature_values_and_orientations_under_rotation() {
    let scene = Scene::default();
    let renderer = Renderer::new(&scene.render).unwrap();
    let camera = renderer.camera();
    for (cat, symmetry) in [(Category::Cube, 4.0), (Category::Triangle, 3.0)] {
        let mut object = ObjectSpec::sample_category(&scene.objects, cat, &mut stream(4, 0, Stage::Object));
        object.center = [0.0, 0.0]; // on the optical axis: rotation is then exactly a rotation of the view
        let image = |obj: &ObjectSpec, k: u64| {
            let img = renderer.render(obj, &mut stream(4, k, Stage::Render));
            Measurements::new(&img, &scene.vision).unwrap()
        };
        let m0 = image(&object, 0);
        let mut rng = PreshapeRng::seed_from_u64(9);
        let mut features: Vec<Feature> = (0..24).filter_map(|_| sample_texel(&m0, &mut rng)).collect();
        let pairs: Vec<Feature> = (0..24).filter_map(|_| sample_edgel_pair(&m0, &scene.vision, &mut rng)).collect();
        let triples: Vec<Feature> =
            pairs.iter().filter_map(|f| expand_feature(f, &m0, &scene.vision, &mut rng)).collect();
        assert!(pairs.len() >= 20 && triples.len() >= 20, "{cat}: {} pairs, {} triples", pairs.len(), triples.len());
        features.extend(pairs);
        features.extend(triples);
        let period = std::f64::consts::TAU / symmetry;
        for deg in [30.0f64, 60.0, 90.0, 145.0] {
            let mut turned = object.clone();
            turned.azimuth += deg.to_radians();
            let m = image(&turned, deg as u64);
            let (mut values, mut errors) = (Vec::new(), Vec::new());
            for f in &features {
                let (a, b) = (f.evaluate(&m0).unwrap(), f.evaluate(&m).unwrap());
                values.push(b.value);
                // World azimuths (the camera flips the image's angle sense).
                let (wa, wb) =
                    (camera.image_angle_to_azimuth(a.orientation), camera.image_angle_to_azimuth(b.orientation));
                errors.push(angle_diff_mod(wb - wa, deg.to_radians(), period).to_degrees());
            }
            let (v, e) = (median(values), median(errors));
            assert!(v >= 0.9, "{cat} turned {deg}°: median value {v}");
            // The median over ~70 features sampled from one pair of renders moves by about a
            // degree between filter implementations of equal accuracy: 1.4–4.2° (mean 3.0°)
            // over these eight cases with 4σ kernels and Catmull–Rom upsampling, 1.2–5.1°
            // (mean 3.05°) with the 5σ renormalised kernels and B-spline pyramid.
            assert!(e <= 6.0, "{cat} turned {deg}°: median orientation error {e}°");
        }
    }
}
