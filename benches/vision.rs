//! Feature-space speed: measuring a 128×128 image (scale space + salient points), its two
//! parts alone (with reused scratch memory), and evaluating 100 three-primitive compounds.
use criterion::{criterion_group, criterion_main, Criterion};
use preshape::rng::PreshapeRng;
use preshape::vision::filters::Plane;
use preshape::vision::generate::sample_edgel_pair;
use preshape::vision::pyramid::FilterScratch;
use preshape::vision::saliency::{salient_points, SalientScratch};
use preshape::vision::scale_space::{scale_count, ScaleSpace};
use preshape::vision::{expand_feature, Feature, Measurements, VisionParams};
use rand::SeedableRng;

#[path = "../tests/vision_support/mod.rs"]
mod vision_support;
use vision_support::{prism_image, Prism};

fn bench(c: &mut Criterion) {
    let p = VisionParams::default();
    let img = prism_image(Prism::Square, 0.3, 1.0, [0.0, 0.0], 1);
    c.bench_function("measurements_128x128", |b| b.iter(|| Measurements::new(std::hint::black_box(&img), &p).unwrap()));
    let plane = Plane::from_gray(&img);
    let n = scale_count(p.sigma_0, p.max_sigma_fraction * 128.0);
    let (mut space, mut scratch) = (ScaleSpace::default(), FilterScratch::default());
    c.bench_function("scale_space_128x128", |b| {
        b.iter(|| space.recompute(std::hint::black_box(&plane), p.sigma_0, n, &mut scratch))
    });
    let mut sal = SalientScratch::default();
    c.bench_function("salient_points_128x128", |b| {
        b.iter(|| salient_points(std::hint::black_box(&space), &p, &mut sal))
    });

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
