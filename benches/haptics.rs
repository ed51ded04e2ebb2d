//! Haptics benchmarks: the exact μ0 solve and full controller runs on the geometric hand.
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use preshape::haptics::mu0::{mu0, RESIDUAL_TOL};
use preshape::haptics::wrench::{GraspWrench, LENGTH_FLOOR};
use preshape::haptics::{run_grasp, ControllerParams, FingerSet, GeometricHand, GeometricHandParams, GraspPlan};
use preshape::object::{Category, ObjectParams, ObjectSpec};
use preshape::rng::{stream, Stage};

fn bench_mu0(c: &mut Criterion) {
    let a = 0.025;
    let three = GraspWrench::new(
        &[[-a, 0.003, 0.025], [a, -0.002, 0.025], [0.004, -a, 0.025]],
        &[[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 1.0, 0.0]],
        LENGTH_FLOOR,
    )
    .unwrap();
    c.bench_function("mu0/three_planar_contacts", |b| b.iter(|| mu0(black_box(&three), RESIDUAL_TOL)));
    // Four generic contacts: null(G_t) has dimension 2, so the clarabel cone program runs.
    let four = GraspWrench::new(
        &[[0.02, 0.0, 0.01], [-0.02, 0.005, 0.0], [0.0, 0.02, -0.01], [0.004, -0.02, 0.012]],
        &[[-1.0, 0.1, 0.2], [1.0, -0.2, 0.1], [0.1, -1.0, 0.3], [0.2, 1.0, -0.1]],
        LENGTH_FLOOR,
    )
    .unwrap();
    c.bench_function("mu0/four_contacts_socp", |b| b.iter(|| mu0(black_box(&four), RESIDUAL_TOL)));
}

fn bench_grasp(c: &mut Criterion) {
    let params = ControllerParams::default();
    let objects: Vec<ObjectSpec> = Category::ALL
        .iter()
        .enumerate()
        .map(|(i, &cat)| {
            ObjectSpec::sample_category(&ObjectParams::default(), cat, &mut stream(1, i as u64, Stage::Object))
        })
        .collect();
    for set in [FingerSet::Pair01, FingerSet::Triple] {
        c.bench_function(&format!("grasp/geometric_{}_fingers_all_categories", set.count()), |b| {
            b.iter(|| {
                let mut probes = 0;
                for (i, spec) in objects.iter().enumerate() {
                    let mut hand = GeometricHand::new(spec, GeometricHandParams::default()).unwrap();
                    let plan = GraspPlan {
                        center: spec.center,
                        contact_height: spec.height / 2.0,
                        open_radius: 0.07,
                        fingers: set,
                        azimuth: 0.7 + i as f64,
                    };
                    probes += run_grasp(&mut hand, black_box(&plan), &params).probes;
                }
                probes
            })
        });
    }
}

/// Full physical grasps as the experiments run them: a fresh rapier world, pre-shape,
/// approaches, probes until convergence, and the lift test (one core, default scene).
fn bench_physical_grasp(c: &mut Criterion) {
    use preshape::cue::Preshape;
    use preshape::experiment::episode::{Phase, Pipeline};
    use preshape::learn::FingerClass;
    let scene = preshape::scene::Scene::default().check().unwrap();
    let p = Pipeline::new(&scene, 1).unwrap();
    let mut g = c.benchmark_group("grasp");
    g.sample_size(20);
    for (cat, class) in [(Category::Cube, FingerClass::Two), (Category::Triangle, FingerClass::Three)] {
        let trial = p.trial(Phase::Train.key(3), Some(cat));
        let preshape = Preshape { class, azimuth: 0.4, cued: false, feature_id: None };
        let probes = p.grasp(&trial, &preshape).unwrap().outcome.probes;
        g.bench_function(format!("physical_{}_fingers_{cat}_{probes}_probes_with_lift", class.fingers()), |b| {
            b.iter(|| p.grasp(black_box(&trial), &preshape).unwrap().outcome.probes)
        });
    }
    g.finish();
}

criterion_group!(benches, bench_mu0, bench_grasp, bench_physical_grasp);
criterion_main!(benches);
