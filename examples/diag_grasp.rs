//! Temporary diagnostic: link contacts and shifts per phase over pipeline episodes.
use preshape::cue::{Blind, Cue};
use preshape::experiment::episode::{Phase, Pipeline};
use preshape::haptics::run_grasp;
use preshape::learn::FingerClass;
use preshape::rng::Stage;
use preshape::world::GraspWorld;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let n: u64 = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(20);
    let sets: Vec<String> = args[2..].to_vec();
    let path = std::path::Path::new("scenes/piater2001.toml");
    let scene = preshape::scene::load(Some(path), &sets).unwrap();
    let p = Pipeline::new(&scene, 1).unwrap();
    for k in 0..n {
        for class in [FingerClass::Two, FingerClass::Three] {
            let trial = p.trial(Phase::Train.key(k), None);
            let d = Blind { class }.recommend(&trial.view(), &mut p.rng(trial.key, Stage::Cue));
            let mut w = GraspWorld::new(&trial.object, &p.hand, &scene.hand, p.rng(trial.key, Stage::Sensor)).unwrap();
            let out = run_grasp(&mut w, &p.plan(&trial, &d.preshape), &scene.controller);
            let (gl, shift, steps) = (w.link_contacts().len(), w.object_shift(), w.steps());
            let links: Vec<String> = w.link_contacts().iter().map(|l| format!("{:?}@{:.2}N", l.link, l.force)).collect();
            let lift = (out.contacts.len() == out.fingers.count()).then(|| w.lift_test(2.0));
            println!(
                "{k:3} {:?} {:?} probes {:2} mu0 {:?} status {:?} steps {steps} shift {:.2}mm links grasp {gl} {:?} lift {} held {:?} pen {:?} rot {:?}",
                trial.object.category, class, out.probes, out.mu0.map(|m| (m*100.0).round()/100.0), out.status, shift*1e3, links,
                w.link_contacts().len() - gl, lift.as_ref().map(|l| l.held), lift.as_ref().map(|l| (l.penetration*1e4).round()/10.0), lift.as_ref().map(|l| l.rotation.to_degrees().round())
            );
        }
    }
}
