//! One learning update of the visual learner: refit all features of a class (Algorithm 6.1
//! for each) at 200 features × 1000 instances.

use std::f64::consts::TAU;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use preshape::learn::von_mises::{sample, wrap};
use preshape::learn::{FingerClass, LearnedFeature, LearnerParams, VisualLearner};
use preshape::rng::{stream, Stage};
use rand::RngExt;

/// 20 characteristic features (strong on a third of the images, consistent offset) and 180
/// clutter features (responses and offsets unrelated), each with 1000 recorded occurrences.
fn learner() -> VisualLearner<u64> {
    let mut l = VisualLearner::new(LearnerParams::default()).unwrap();
    let mut rng = stream(1, 0, Stage::Learn);
    let cls = &mut l.classes[FingerClass::Two.index()];
    for id in 0..200u64 {
        let mut f = LearnedFeature::new(id, id, 0);
        let good = id < 20;
        let offset = rng.random::<f64>() * TAU;
        for seq in 0..1000u64 {
            let theta_h = wrap(rng.random::<f64>() * TAU);
            let strong = good && rng.random::<f64>() < 0.33;
            let response = if strong { 0.8 + 0.2 * rng.random::<f64>() } else { 0.8 * rng.random::<f64>() };
            let orientation =
                if strong { wrap(theta_h - sample(offset, 40.0, &mut rng)) } else { wrap(rng.random::<f64>() * TAU) };
            let prediction = Some(wrap(orientation + offset));
            let mu0 = if strong { 0.2 } else { 0.6 };
            f.record(seq, (response, orientation), prediction, (Some(theta_h), mu0));
        }
        cls.features.push(f);
    }
    cls.next_seq = 1000;
    l
}

fn bench(c: &mut Criterion) {
    let cold = learner();
    let mut warm = cold.clone();
    let mut rng = stream(2, 0, Stage::Learn);
    warm.refit_class(FingerClass::Two, &mut rng);
    let mut g = c.benchmark_group("learn");
    g.sample_size(10);
    g.bench_function("refit_class_200x1000_first_fit", |b| {
        b.iter_batched(
            || cold.clone(),
            |mut l| {
                l.refit_class(FingerClass::Two, &mut rng);
                black_box(l)
            },
            BatchSize::LargeInput,
        )
    });
    g.bench_function("refit_class_200x1000_update", |b| {
        b.iter(|| {
            warm.refit_class(FingerClass::Two, &mut rng);
            black_box(&warm);
        })
    });
    // The same update after one new occurrence per feature and one expiry (every feature's data
    // changed: no refit can be skipped), as after a learning episode at the instance cap.
    let mut moving = warm.clone();
    let mut data_rng = stream(3, 0, Stage::Learn);
    g.bench_function("refit_class_200x1000_changed", |b| {
        b.iter(|| {
            let cls = &mut moving.classes[FingerClass::Two.index()];
            let seq = cls.next_seq;
            cls.next_seq += 1;
            for f in cls.features.iter_mut() {
                let (r, o, h): (f64, f64, f64) = (data_rng.random(), data_rng.random(), data_rng.random());
                f.record(seq, (r, o * TAU), Some(wrap(o * TAU + 1.0)), (Some(wrap(h * TAU)), 0.6));
                f.forget_before(seq - 999);
            }
            moving.refit_class(FingerClass::Two, &mut rng);
            black_box(&moving);
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
