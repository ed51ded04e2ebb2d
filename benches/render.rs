//! Milliseconds per default overhead image on one core (128×128 px, 2×2 supersampling).

use criterion::{criterion_group, criterion_main, Criterion};
use preshape::object::{Category, ObjectParams, ObjectSpec};
use preshape::render::target::TracedObject;
use preshape::render::{RenderParams, Renderer};
use preshape::rng::{stream, Stage};

fn bench_render(c: &mut Criterion) {
    let params = RenderParams::default();
    let renderer = Renderer::new(&params).expect("default render parameters are valid");
    let objects: Vec<ObjectSpec> = Category::ALL
        .iter()
        .map(|&cat| ObjectSpec::sample_category(&ObjectParams::default(), cat, &mut stream(1, 0, Stage::Object)))
        .collect();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().expect("a one-thread pool");
    let s = params.supersample;
    let mut group = c.benchmark_group(format!("render_{}x{}_{}x{}ss_1thread", params.width, params.height, s, s));
    for o in &objects {
        group.bench_function(o.category.name(), |b| {
            let mut episode = 0;
            b.iter(|| {
                episode += 1;
                let mut rng = stream(7, episode, Stage::Render);
                pool.install(|| renderer.render(o, &mut rng))
            })
        });
    }
    let soft = RenderParams { area_light_radius_deg: 3.0, ..params.clone() };
    let soft_renderer = Renderer::new(&soft).expect("valid");
    group.bench_function(format!("cube_area_light_{}rays", soft.area_light_samples), |b| {
        b.iter(|| pool.install(|| soft_renderer.render(&objects[0], &mut stream(7, 0, Stage::Render))))
    });
    // The tracer alone, with the closed-form casts and with parry's GJK casts (the reference).
    let parry_cube = TracedObject::with_parry_casts(&objects[0]);
    group.bench_function("cube_trace_only_closed_form", |b| {
        b.iter(|| pool.install(|| renderer.trace(&objects[0], &mut stream(7, 0, Stage::Render))))
    });
    group.bench_function("cube_trace_only_parry_casts", |b| {
        b.iter(|| pool.install(|| renderer.trace_target(&parry_cube, &mut stream(7, 0, Stage::Render))))
    });
    group.finish();
}

criterion_group!(benches, bench_render);
criterion_main!(benches);
