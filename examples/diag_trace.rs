//! Temporary diagnostic: trace every motion primitive of one episode.
use preshape::cue::{Blind, Cue};
use preshape::experiment::episode::{Phase, Pipeline};
use preshape::hand::{Approach, FingerId, Fingertips, MotionError, Placement, SensedContact};
use preshape::haptics::run_grasp;
use preshape::learn::FingerClass;
use preshape::rng::Stage;
use preshape::world::GraspWorld;

struct Tr<'a>(&'a mut GraspWorld);
impl Tr<'_> {
    fn show(&self, what: &str) {
        let o = self.0.object_position();
        let f: Vec<String> = (0..3).map(|i| self.0.exact_contact(i).map_or("-".into(), |c| format!("{:.3}", c.force))).collect();
        println!("{what:40} steps {:5} obj [{:.1} {:.1} {:.1}]mm forces {:?} links {}", self.0.steps(), o[0]*1e3, o[1]*1e3, o[2]*1e3, f, self.0.link_contacts().len());
    }
}
impl Fingertips for Tr<'_> {
    fn preshape(&mut self, c: [f64; 2], z: f64, r: f64, p: &[Placement]) -> Result<(), MotionError> {
        let x = self.0.preshape(c, z, r, p); self.show("preshape"); x
    }
    fn approach(&mut self, f: FingerId) -> Result<Approach, MotionError> {
        let x = self.0.approach(f); self.show(&format!("approach {f} {}", matches!(x, Ok(Approach::Touch(_))))); x
    }
    fn probe(&mut self, f: FingerId, d: [f64; 3]) -> Result<Approach, MotionError> {
        let x = self.0.probe(f, d); self.show(&format!("probe {f} by {:.1} {:.1} {}", d[0]*1e3, d[1]*1e3, matches!(x, Ok(Approach::Touch(_))))); x
    }
    fn sense(&mut self, f: FingerId) -> Option<SensedContact> { self.0.sense(f) }
}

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
    let mut w = GraspWorld::new(&trial.object, &p.hand, &scene.hand, p.rng(trial.key, Stage::Sensor)).unwrap();
    let out = run_grasp(&mut Tr(&mut w), &plan, &scene.controller);
    println!("{:?} mu0 {:?} probes {}", out.status, out.mu0, out.probes);
    for l in w.link_contacts() { println!("  {:?}", l); }
}
