//! Physics benchmarks: one world step with the hand awake and in contact (three fingers, with
//! the mounts pinned, with the lift's substeps; two fingers with the parked finger asleep and
//! awake), building a grasp's world, one guarded approach (pre-shape + approach), one probe,
//! a full grasp with its lift, the exhaustive ceiling of one object and point projection.
//! Prints the steps each primitive takes.

use std::f64::consts::PI;

use criterion::{criterion_group, criterion_main, BatchSize, Criterion};
use preshape::hand::{Fingertips, HandModel, HandParams, Placement};
use preshape::haptics::{run_grasp, ControllerParams, FingerSet, GraspPlan};
use preshape::object::{Category, CrossSection, ObjectSpec};
use preshape::rng::{stream, Stage};
use preshape::world::GraspWorld;

fn cube() -> ObjectSpec {
    ObjectSpec {
        category: Category::Cube,
        section: CrossSection::Polygon(vec![[-0.025, -0.025], [0.025, -0.025], [0.025, 0.025], [-0.025, 0.025]]),
        height: 0.05,
        center: [0.002, -0.001],
        azimuth: 0.2,
        albedo: 0.5,
        density: 600.0,
    }
}

fn three(th: f64) -> Vec<Placement> {
    (0..3).map(|i| Placement { finger: i, azimuth: th + i as f64 * 2.0 * PI / 3.0 }).collect()
}

fn world() -> GraspWorld {
    world_with(HandParams::default())
}

fn world_with(params: HandParams) -> GraspWorld {
    GraspWorld::new(&cube(), &HandModel::default_model(), &params, stream(1, 0, Stage::Sensor)).unwrap()
}

/// A world whose three fingertips touch the cube after the pre-shape and approaches.
fn in_contact(params: HandParams) -> GraspWorld {
    let o = cube();
    let mut w = world_with(params);
    w.preshape(o.center, 0.025, 0.05, &three(0.2)).unwrap();
    for i in 0..3 {
        w.approach(i).unwrap();
    }
    assert!((0..3).all(|i| w.exact_contact(i).is_some()), "all three fingertips in contact");
    w
}

/// A world whose thumb and finger 1 touch the cube after a two-finger pre-shape and approaches;
/// finger 2 is parked (asleep when `hand.sleep_parked_fingers` is on).
fn two_in_contact(params: HandParams) -> GraspWorld {
    let o = cube();
    let mut w = world_with(params);
    let pair = [Placement { finger: 0, azimuth: 0.2 }, Placement { finger: 1, azimuth: 0.2 + PI }];
    w.preshape(o.center, 0.025, 0.05, &pair).unwrap();
    for i in 0..2 {
        w.approach(i).unwrap();
    }
    assert!((0..2).all(|i| w.exact_contact(i).is_some()), "both fingertips in contact");
    w
}

fn bench(c: &mut Criterion) {
    let o = cube();
    // A step of the haptic search (`hand.search_solver_iterations` substeps), the same with
    // the mounts pinned to the still palm (`hand.pin_mounts`), and the same contact with the
    // lift test's `hand.solver_iterations`.
    let mut w = in_contact(HandParams::default());
    c.bench_function("world_step_hand_in_contact", |b| b.iter(|| w.step()));
    let mut pinned = in_contact(HandParams { pin_mounts: true, ..HandParams::default() });
    c.bench_function("world_step_hand_in_contact_pinned_mounts", |b| b.iter(|| pinned.step()));
    w.physics.integration_parameters.num_solver_iterations = w.params().solver_iterations;
    c.bench_function("world_step_hand_in_contact_lift_substeps", |b| b.iter(|| w.step()));
    // Two fingers pressing, the third parked: asleep (the default) and awake.
    let mut asleep = two_in_contact(HandParams::default());
    assert!(asleep.finger_is_asleep(2), "the parked finger sleeps");
    c.bench_function("world_step_two_fingers_in_contact", |b| b.iter(|| asleep.step()));
    let mut awake = two_in_contact(HandParams { sleep_parked_fingers: false, ..HandParams::default() });
    c.bench_function("world_step_two_fingers_in_contact_parked_awake", |b| b.iter(|| awake.step()));
    // Building a grasp's world: table, object, the hand from its URDF, parked.
    c.bench_function("world_build", |b| b.iter(world));

    let mut w = world();
    let (mut n, mut steps) = (0u64, 0u64);
    c.bench_function("preshape_and_guarded_approach", |b| {
        b.iter(|| {
            w.preshape(o.center, 0.025, 0.05, &three(0.2)).unwrap();
            let s0 = w.steps();
            let a = w.approach(0).unwrap();
            steps += w.steps() - s0;
            n += 1;
            a
        })
    });
    eprintln!("steps per guarded approach: {:.2}", steps as f64 / n as f64);

    // A probe from a fresh three-finger grasp each time (so the object never drifts away
    // over thousands of iterations): lift off, move 4 mm along the face, re-approach.
    let in_contact = || {
        let mut w = world();
        w.preshape(o.center, 0.025, 0.05, &three(0.2)).unwrap();
        for i in 0..3 {
            w.approach(i).unwrap();
        }
        w
    };
    let (mut n, mut steps) = (0u64, 0u64);
    let t = [-(0.2f64).sin(), 0.2f64.cos(), 0.0]; // tangent of the thumb's face
    c.bench_function("probe", |b| {
        b.iter_batched(
            in_contact,
            |mut w| {
                let s0 = w.steps();
                let a = w.probe(0, t.map(|x| x * 0.004)).unwrap();
                steps += w.steps() - s0;
                n += 1;
                a
            },
            BatchSize::LargeInput,
        )
    });
    eprintln!("steps per probe: {:.2}", steps as f64 / n as f64);

    // A full grasp as the experiments run it: fresh world, the probing controller, the lift
    // test (2 N grip, the pipeline's default), alternating two- and three-finger grasps from
    // a few initial azimuths.
    let cp = ControllerParams::default();
    let (mut n, mut steps, mut held) = (0u64, 0u64, 0u64);
    c.bench_function("full_grasp_with_lift", |b| {
        b.iter(|| {
            let fingers = if n % 2 == 0 { FingerSet::Pair01 } else { FingerSet::Triple };
            let plan = GraspPlan {
                center: o.center,
                contact_height: 0.025,
                open_radius: 0.05,
                fingers,
                azimuth: 0.3 + 0.7 * (n % 7) as f64,
            };
            let mut w = world();
            let out = run_grasp(&mut w, &plan, &cp);
            let lift = (out.contacts.len() == fingers.count()).then(|| w.lift_test(2.0));
            steps += w.steps();
            held += lift.as_ref().is_some_and(|l| l.held) as u64;
            n += 1;
            lift
        })
    });
    eprintln!("steps per full grasp: {:.1}; held {held} of {n}", steps as f64 / n as f64);
}

/// The exhaustive ceiling of `compare --ceiling` on one test object of the novel scene: 2 × 12
/// grasps without the lift test, and the best one again with it.
fn bench_ceiling(c: &mut Criterion) {
    use preshape::experiment::ceiling::best_grasp;
    use preshape::experiment::episode::{Phase, Pipeline};
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/novel.toml");
    let scene = preshape::experiment::inputs::load_scene(Some(std::path::Path::new(path)), &[]).expect("novel scene");
    let p = Pipeline::new(&scene, 1).expect("pipeline");
    let trials: Vec<_> = (0..6).map(|i| p.trial(Phase::Test.key(i), None)).collect();
    let mut k = 0;
    let mut group = c.benchmark_group("ceiling");
    group.sample_size(10);
    group.bench_function("exhaustive_one_object", |b| {
        b.iter(|| {
            k += 1;
            best_grasp(&p, &trials[k % trials.len()]).expect("grasps")
        })
    });
    group.finish();
}

/// One point projection onto a 7-gon prism (the fingertip-centre query every ball contact
/// starts from), 64 points around it per iteration: the objects' exact hull against parry's
/// own GJK-based polyhedron.
fn bench_point_projection(c: &mut Criterion) {
    use preshape::object::exact_hull::ExactHull;
    use rapier3d::math::Vector;
    use rapier3d::parry::query::PointQuery;
    use rapier3d::parry::shape::ConvexPolyhedron;
    let section = preshape::object::polygon::regular(7, 0.03);
    let pts: Vec<Vector> = section
        .iter()
        .flat_map(|v| [Vector::new(v[0] as f32, v[1] as f32, -0.025), Vector::new(v[0] as f32, v[1] as f32, 0.025)])
        .collect();
    let exact = ExactHull::from_points(&pts).expect("a prism");
    let parry = ConvexPolyhedron::from_convex_hull(&pts).expect("a prism");
    let probes: Vec<Vector> = (0..64)
        .map(|i| {
            let a = i as f32 * 0.7;
            Vector::new(0.04 * a.cos(), 0.04 * a.sin(), 0.03 * (a * 1.3).sin())
        })
        .collect();
    let mut group = c.benchmark_group("point_projection_64");
    group.bench_function("exact_hull", |b| {
        b.iter(|| probes.iter().map(|&q| exact.project_local_point(q, false).point.x).sum::<f32>())
    });
    group.bench_function("parry_gjk", |b| {
        b.iter(|| probes.iter().map(|&q| parry.project_local_point(q, false).point.x).sum::<f32>())
    });
    group.finish();
}

criterion_group!(benches, bench, bench_ceiling, bench_point_projection);
criterion_main!(benches);
