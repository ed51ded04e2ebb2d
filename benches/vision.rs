//! Feature-space speed: measuring a 128×128 image (scale space + salient points) and
//! evaluating 100 three-primitive compounds on it.
use criterion::{criterion_group, criterion_main, Criterion};
use preshape::rng::PreshapeRng;
use preshape::vision::generate::sample_edgel_pair;
use preshape::vision::{expand_feature, Feature, Measurements, VisionParams};
use rand::SeedableRng;

#[path = "../tests/vision_support/mod.rs"]
mod vision_support;
use vision_support::{prism_image, Prism};

fn bench(c: &mut Criterion) {
    let p = VisionParams::default();
    let img = prism_image(Prism::Square, 0.3, 1.0, [0.0, 0.0], 1);
    c.bench_function("measurements_128x128", |b| b.iter(|| Measurements::new(std::hint::black_box(&img), &p).unwrap()));

    let m = Measurements::new(&img, &p).unwrap();
    let src = Measurements::new(&prism_image(Prism::Square, 1.0, 1.0, [3.0, -2.0], 2), &p).unwrap();
    let mut rng = PreshapeRng::seed_from_u64(3);
    let mut feats: Vec<Feature> = Vec::new();
    while feats.len() < 100 {
        if let Some(f) = sample_edgel_pair(&src, &p, &mut rng).and_then(|f| expand_feature(&f, &src, &p, &mut rng)) {
            feats.push(f);
        }
    }
    c.bench_function("evaluate_100_three_primitive_compounds", |b| {
        b.iter(|| feats.iter().map(|f| f.evaluate(&m).map(|r| r.value).unwrap_or(0.0)).sum::<f64>())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
