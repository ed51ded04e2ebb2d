//! The sensor model and determinism: measured pixel noise, same seed → same bytes,
//! different seed → different noise, no dependence on the thread count.

use preshape::object::{Category, ObjectParams, ObjectSpec};
use preshape::render::projection::{shadow_polygon, signed_distance_convex, silhouette_polygon};
use preshape::render::{render_object, sensor, RenderParams, Renderer};
use preshape::rng::{stream, Stage};

fn object(cat: Category, seed: u64) -> ObjectSpec {
    ObjectSpec::sample_category(&ObjectParams::default(), cat, &mut stream(seed, 0, Stage::Object))
}

/// Indices of pixels that see flat, lit table: ≥ 4 px from the silhouette and from the shadow.
fn lit_table(renderer: &Renderer, o: &ObjectSpec) -> Vec<usize> {
    let cam = renderer.camera();
    let sil = silhouette_polygon(o, cam);
    let shadow = shadow_polygon(o, renderer.params().light_direction());
    let m = 4.0 / cam.pixels_per_metre(0.0);
    (0..(cam.width() * cam.height()) as usize)
        .filter(|&i| {
            let p = [(i as u32 % cam.width()) as f64, (i as u32 / cam.width()) as f64];
            signed_distance_convex(&sil, p) > 4.0 && signed_distance_convex(&shadow, cam.pixel_to_table(p)) > m
        })
        .collect()
}

#[test]
fn measured_noise_sigma_matches_the_configuration() {
    for (k, sigma) in [0.01, 0.02, 0.05].into_iter().enumerate() {
        let params = RenderParams { noise_sigma: sigma, texture_amplitude: 0.0, ..RenderParams::default() };
        let renderer = Renderer::new(&params).unwrap();
        let o = object(Category::Triangle, k as u64);
        let img = renderer.render(&o, &mut stream(k as u64, 0, Stage::Render));
        let patch = lit_table(&renderer, &o);
        assert!(patch.len() > 8000, "{} px", patch.len());
        let vals: Vec<f64> = patch.iter().map(|&i| img.as_raw()[i] as f64 / 255.0).collect();
        let n = vals.len() as f64;
        let mean = vals.iter().sum::<f64>() / n;
        let sd = (vals.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
        let lit = params.table_albedo * (params.ambient + params.light_intensity * params.light_direction()[2]);
        assert!((mean - lit).abs() < 1.0 / 255.0, "σ {sigma}: mean {mean} vs lit {lit}");
        assert!((sd / sigma - 1.0).abs() < 0.10, "σ {sigma}: measured {sd}");
        // Gaussian, not uniform: about 68 % within one σ.
        let within = vals.iter().filter(|v| (*v - mean).abs() <= sigma).count() as f64 / n;
        assert!((within - 0.683).abs() < 0.04, "σ {sigma}: {within} within 1σ");
    }
}

#[test]
fn same_seed_same_bytes_different_seed_different_noise() {
    let params = RenderParams::default();
    let renderer = Renderer::new(&params).unwrap();
    let o = object(Category::Cube, 1);
    let a = renderer.render(&o, &mut stream(5, 3, Stage::Render));
    let b = renderer.render(&o, &mut stream(5, 3, Stage::Render));
    assert_eq!(a.as_raw(), b.as_raw());
    let one_shot = render_object(&o, &params, &mut stream(5, 3, Stage::Render)).unwrap();
    assert_eq!(a.as_raw(), one_shot.as_raw());
    let c = renderer.render(&o, &mut stream(6, 3, Stage::Render));
    let differing = a.as_raw().iter().zip(c.as_raw()).filter(|(x, y)| x != y).count();
    assert!(differing > a.as_raw().len() / 2, "only {differing} pixels differ");
    // The table texture is part of the seeded randomness too.
    let (ta, tc) =
        (renderer.trace(&o, &mut stream(5, 3, Stage::Render)), renderer.trace(&o, &mut stream(6, 3, Stage::Render)));
    assert_ne!(ta.radiance, tc.radiance);
    assert_eq!(ta.coverage, tc.coverage);
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let params = RenderParams { area_light_radius_deg: 2.0, ..RenderParams::default() };
    let renderer = Renderer::new(&params).unwrap();
    let o = object(Category::Cylinder, 2);
    let run = |threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
        pool.install(|| renderer.render(&o, &mut stream(8, 0, Stage::Render)))
    };
    let one = run(1);
    assert_eq!(one.as_raw(), run(2).as_raw());
    assert_eq!(one.as_raw(), run(3).as_raw());
}

#[test]
fn without_noise_and_blur_the_image_is_the_quantised_trace() {
    let params = RenderParams { noise_sigma: 0.0, blur_sigma: 0.0, ..RenderParams::default() };
    let renderer = Renderer::new(&params).unwrap();
    let o = object(Category::Cube, 4);
    let img = renderer.render(&o, &mut stream(1, 0, Stage::Render));
    let traced = renderer.trace(&o, &mut stream(1, 0, Stage::Render));
    assert_eq!(img.as_raw(), sensor::quantise(&traced.radiance).as_raw());
    // Blur on: edges soften but the image mean is kept (edge-replicating borders, flat table there).
    let blurred = sensor::gaussian_blur(&traced.radiance, 1.0);
    let mean = |v: &[f32]| v.iter().map(|x| *x as f64).sum::<f64>() / v.len() as f64;
    assert!((mean(blurred.as_raw()) - mean(traced.radiance.as_raw())).abs() < 1e-3);
    // The steepest edge step flattens (a σ = 1 px Gaussian spreads a step over ~2.5 px).
    let steepest =
        |v: &[f32]| v.chunks(128).flat_map(|r| r.windows(2)).map(|w| (w[1] - w[0]).abs()).fold(0.0, f32::max);
    assert!(steepest(blurred.as_raw()) < 0.6 * steepest(traced.radiance.as_raw()));
}
