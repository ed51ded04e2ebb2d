//! Stiff, honest contacts (issue "physics a grasp researcher trusts"): with sensor noise off,
//! fingertips sink at most a fraction of a millimetre into cubes, triangles and cylinders at
//! the lift's grip force, and every contact the controller reports lies on the object's
//! surface when the grasp ends.

use preshape::cue::{Blind, Cue};
use preshape::experiment::episode::{Phase, Pipeline};
use preshape::haptics::run_grasp;
use preshape::learn::FingerClass;
use preshape::object::Category;
use preshape::rng::Stage;
use preshape::world::GraspWorld;

#[test]
fn fingertips_barely_penetrate_and_reported_contacts_lie_on_the_surface() {
    let scene = preshape::experiment::inputs::load_scene(None, &["hand.sensor_noise=false".to_string()]).unwrap();
    let p = Pipeline::new(&scene, 23).unwrap();
    let (mut penetration, mut surface_gap) = (Vec::new(), Vec::new());
    let mut grasps = 0;
    for (k, cat) in (0..18u64).flat_map(|k| Category::ALL.map(move |c| (k, c))) {
        let class = if k % 2 == 0 { FingerClass::Two } else { FingerClass::Three };
        let trial = p.trial(Phase::Train.key(k), Some(cat));
        let d = Blind { class }.recommend(&trial.view(), &mut p.rng(trial.key, Stage::Cue));
        let mut w = GraspWorld::new(&trial.object, &p.hand, &scene.hand, p.rng(trial.key, Stage::Sensor)).unwrap();
        let out = run_grasp(&mut w, &p.plan(&trial, &d.preshape), &scene.controller);
        if out.contacts.len() != out.fingers.count() {
            continue;
        }
        grasps += 1;
        surface_gap.extend(out.contacts.iter().map(|c| w.surface_distance(c.position)));
        let lift = w.lift_test(scene.arm.grip_force);
        penetration.push(lift.penetration);
    }
    assert!(grasps >= 50, "only {grasps} complete grasps");
    penetration.sort_by(f64::total_cmp);
    let median = penetration[penetration.len() / 2];
    let max = *penetration.last().unwrap();
    assert!(median <= 0.3e-3 && max <= 1e-3, "penetration median {median} m, max {max} m");
    let worst = surface_gap.iter().copied().fold(0.0, f64::max);
    assert!(worst <= 0.5e-3, "a reported contact lies {worst} m from the surface");
}
