//! The visual learner's cost.
//!
//! - `refit_class_200x1000_*`: one learning update of a class (Algorithm 6.1 for each of its
//!   features) at 200 features × 1000 occurrences, the size a class reached before the caps.
//! - `step_at_caps/*`: one steady-state on-line step (Algorithm 6.2: recommend, then learn)
//!   of a learner at its default caps — `feature_cap` features per class, each with
//!   `occurrence_cap` occurrences, compounds of `vision.max_primitives` primitives — measured
//!   in a rendered image by the real feature space. `correct` is a step whose grasp confirms
//!   the prediction (no refit, the common case), `refit` one after a poor grasp (every feature
//!   of the class refitted). Each iteration takes the next of 16 images and outcomes, so the
//!   records keep moving as in a run.

use std::f64::consts::TAU;
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use preshape::cue::VisionSpace;
use preshape::experiment::inputs::load_scene;
use preshape::learn::von_mises::{sample, wrap};
use preshape::learn::{FingerClass, GraspRecord, Instance, LearnedFeature, LearnerParams, VisualLearner};
use preshape::object::ObjectSpec;
use preshape::render::Renderer;
use preshape::rng::{stream, Stage};
use preshape::vision::generate::sample_edgel_pair;
use preshape::vision::{expand_feature, Feature, Measurements};
use rand::RngExt;

/// 20 characteristic features (strong on a third of the images, consistent offset) and 180
/// clutter features (responses and offsets unrelated), each with 1000 recorded occurrences.
fn learner() -> VisualLearner<u64> {
    let mut l =
        VisualLearner::new(LearnerParams { feature_cap: 200, occurrence_cap: 1000, ..Default::default() }).unwrap();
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

/// A learner at its default caps on the real feature space, with the images its steps see.
struct AtCaps {
    space: VisionSpace,
    learner: VisualLearner<Feature>,
    images: Vec<Measurements>,
}

fn at_caps() -> AtCaps {
    let scene = load_scene(None, &[]).unwrap();
    let renderer = Renderer::new(&scene.render).unwrap();
    let space = VisionSpace { params: scene.checked_vision().clone(), camera: renderer.camera().clone() };
    let image = |k: u64| {
        let mut rng = stream(9, k, Stage::Object);
        let object = ObjectSpec::sample(&scene.objects, &mut rng);
        Measurements::new(&renderer.render(&object, &mut stream(9, k, Stage::Render)), &scene.vision).unwrap()
    };
    let images: Vec<Measurements> = (0..16).map(image).collect();
    let p = LearnerParams::default();
    let mut learner = VisualLearner::new(p.clone()).unwrap();
    let mut rng = stream(9, 0, Stage::Learn);
    let mut id = 0;
    for c in FingerClass::ALL {
        let fold = learner.fold(c);
        let cls = &mut learner.classes[c.index()];
        // Compounds grown to the largest size on varied images.
        while cls.features.len() < p.feature_cap {
            let src = &images[id as usize % images.len()];
            let Some(mut f) = sample_edgel_pair(src, &scene.vision, &mut rng) else { continue };
            while f.len() < scene.vision.max_primitives {
                match expand_feature(&f, src, &scene.vision, &mut rng) {
                    Some(g) => f = g,
                    None => break,
                }
            }
            let offset = rng.random::<f64>() * TAU;
            let mut lf = LearnedFeature::new(id, f, 0).with_fold(fold);
            for seq in 0..p.occurrence_cap as u64 {
                let present = rng.random::<f64>() < 0.3;
                let response = if present { 0.85 + 0.15 * rng.random::<f64>() } else { 0.85 * rng.random::<f64>() };
                let orientation = wrap(rng.random::<f64>() * TAU);
                let theta_h = if present {
                    wrap(orientation + offset + sample(0.0, 200.0, &mut rng))
                } else {
                    wrap(rng.random::<f64>() * TAU)
                };
                let prediction = Some(wrap(orientation + offset));
                lf.record(seq, (response, orientation), prediction, (Some(theta_h), if present { 0.1 } else { 0.5 }));
            }
            cls.features.push(lf);
            id += 1;
        }
        // The instances the occurrences belong to.
        for seq in 0..p.occurrence_cap as u64 {
            let final_azimuth = Some(wrap(rng.random::<f64>() * TAU));
            cls.instances.push_back(Instance {
                seq,
                episode: seq,
                azimuth: 0.0,
                final_azimuth,
                mu0: Some(0.3),
                probes: 4,
                other_recognised: seq % 2 == 0,
            });
        }
        cls.next_seq = p.occurrence_cap as u64;
        learner.refit_class(c, &mut rng);
    }
    learner.next_id = id;
    learner.episodes = 2000;
    AtCaps { space, learner, images }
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

    let AtCaps { space, learner, images } = at_caps();
    let mut g = c.benchmark_group("step_at_caps");
    g.sample_size(20);
    for (name, poor) in [("correct", false), ("refit", true)] {
        let mut l = learner.clone();
        let mut k = 0u64;
        g.bench_function(name, |b| {
            b.iter(|| {
                let m = &images[k as usize % images.len()];
                let rec = l.recommend(&space, m, &mut stream(4, k, Stage::Cue));
                // The executed grasp lands where the recommendation aimed (or anywhere when
                // blind); `poor` makes it a poor grasp.
                let azimuth = rec.azimuth.unwrap_or(1.0);
                let grasp = GraspRecord {
                    class: rec.class,
                    azimuth,
                    final_azimuth: Some(wrap(azimuth + 0.01)),
                    mu0: Some(if poor { 0.8 } else { 0.1 }),
                    probes: 4,
                };
                let report = l.learn(&space, m, &rec, &grasp, &mut stream(4, k, Stage::Learn));
                k += 1;
                black_box(report)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
