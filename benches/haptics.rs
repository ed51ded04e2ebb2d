//! Haptics benchmarks: the exact μ0 solve and full controller runs on the geometric hand.
use std::hint::black_box;

use criterion::{criterion_group, criterion_main, Criterion};
use preshape::haptics::mu0::{mu0, RESIDUAL_TOL};
use preshape::haptics::wrench::{GraspWrench, LENGTH_FLOOR};
use preshape::haptics::{run_grasp, ControllerParams, FingerSet, GeometricHand, GeometricHandParams, GraspPlan};
use preshape::rng::{stream, Stage};
use preshape::world::{Category, ObjectParams, ObjectSpec};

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

criterion_group!(benches, bench_mu0, bench_grasp);
criterion_main!(benches);
