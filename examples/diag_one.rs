//! Temporary diagnostic: one pipeline episode, step by step.
use preshape::cue::{Blind, Cue};
use preshape::experiment::episode::{Phase, Pipeline};
use preshape::hand::Fingertips;
use preshape::learn::FingerClass;
use preshape::rng::Stage;
use preshape::world::GraspWorld;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let k: u64 = args[1].parse().unwrap();
    let class = if args[2] == "2" { FingerClass::Two } else { FingerClass::Three };
    let path = std::path::Path::new("scenes/piater2001.toml");
    let scene = preshape::scene::load(Some(path), &args[3..]).unwrap();
    let p = Pipeline::new(&scene, 1).unwrap();
    let trial = p.trial(Phase::Train.key(k), None);
    let d = Blind { class }.recommend(&trial.view(), &mut p.rng(trial.key, Stage::Cue));
    let plan = p.plan(&trial, &d.preshape);
    println!("object {:?}\nplan {:?}", trial.object, plan);
    let mut w = GraspWorld::new(&trial.object, &p.hand, &scene.hand, p.rng(trial.key, Stage::Sensor)).unwrap();
    let pl = plan.fingers.placements(plan.azimuth);
    println!("placements {:?}", pl);
    w.preshape(plan.center, plan.contact_height, plan.open_radius, &pl).unwrap();
    println!("preshape steps {} links {:?}", w.steps(), w.link_contacts());
    for i in 0..3 { println!(" finger {i} q {:?} tip {:?}", w.joint_angles(i), w.tip_position(i)); }
    for f in plan.fingers.fingers() {
        let a = w.approach(*f);
        println!("approach {f}: {:?} steps {} links {:?}", a, w.steps(), w.link_contacts());
        for i in 0..3 { println!(" finger {i} q {:?} target {:?} tip {:?}", w.joint_angles(i), w.target(i), w.tip_position(i)); }
    }
}
