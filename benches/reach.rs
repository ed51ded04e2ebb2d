//! The reach cue's cost: Saxena features of one 128² view, one view's probability map, the
//! triangulation of one object from all views, and training the classifier (rendering 40
//! objects in every view, features, the Newton fit; one held-out object), on all threads.

use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use preshape::experiment::episode::{Phase, Pipeline};
use preshape::experiment::reach::{camera_rig, train_reach, trial_views};
use preshape::experiment::Silent;
use preshape::reach::features::FeatureMaps;
use preshape::scene;

fn bench(c: &mut Criterion) {
    let s = scene::load_str(
        scene::DEFAULT_SCENE,
        scene::DEFAULT_SCENE_NAME,
        &["reach.train_objects=40".into(), "reach.check_objects=1".into()],
    )
    .unwrap();
    let p = Pipeline::new(&s, 1).unwrap();
    let rig = camera_rig(&p);
    let trial = p.trial(Phase::ReachCheck.key(0), None);
    let views = trial_views(&p, &rig, &trial);
    let (reach, _) = train_reach(&p, &Silent).unwrap();
    let images = views.images(&trial.image);
    c.bench_function("reach/features_one_view", |b| b.iter(|| FeatureMaps::new(black_box(&views.oblique[0]), 8, 2)));
    c.bench_function("reach/probability_map_one_view", |b| {
        b.iter(|| reach.classifier.probability_map(black_box(&views.oblique[0])))
    });
    c.bench_function("reach/locate_one_object", |b| b.iter(|| reach.locate(black_box(&images))));
    let mut g = c.benchmark_group("reach_training");
    g.sample_size(10);
    g.bench_function("train_40_objects", |b| b.iter(|| train_reach(&p, &Silent).unwrap()));
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
