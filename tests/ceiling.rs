//! The exhaustive ceiling searches without the lift test and grasps the winner again with it:
//! the same μ0 and the same record as grasping every pre-shape with the lift.

use preshape::experiment::ceiling::{best_grasp, ceiling_preshapes};
use preshape::experiment::episode::{Phase, Pipeline};
use preshape::experiment::inputs::load_scene;

#[test]
fn the_ceiling_is_the_best_of_every_full_grasp() {
    let path = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/novel.toml"));
    let scene = load_scene(Some(path), &["metrics.exhaustive_azimuths=3".to_string()]).unwrap();
    let p = Pipeline::new(&scene, 8).unwrap();
    for i in 0..4 {
        let trial = p.trial(Phase::Test.key(i), None);
        let full: Vec<_> = ceiling_preshapes(3).iter().map(|ps| (*ps, p.grasp(&trial, ps).unwrap())).collect();
        let mu = |g: &preshape::experiment::episode::GraspResult| g.outcome.mu0.unwrap_or(f64::INFINITY);
        let best = full.iter().map(|(_, g)| mu(g)).fold(f64::INFINITY, f64::min);
        let (d, g) = best_grasp(&p, &trial).unwrap();
        assert_eq!(mu(&g), best, "object {i} ({})", trial.object.category);
        let (_, same) = full.iter().find(|(ps, _)| *ps == d.preshape).unwrap();
        assert_eq!(g.outcome, same.outcome);
        assert_eq!(g.lift.as_ref().map(|l| l.held), same.lift.as_ref().map(|l| l.held));
        assert_eq!(g.mu_lift, same.mu_lift);
    }
}
