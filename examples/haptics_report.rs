//! Figures of the haptic controller on the geometric hand, printed for the
//! report (`cargo run --release --example haptics_report`; `EPS_TOL=0.05` sets
//! the controller's ε tolerance). A report, not a test: the structure is
//! asserted in `tests/haptics_geometric.rs`.

use preshape::haptics::{run_grasp, ControllerParams, FingerSet, GeometricHand, GeometricHandParams};
use preshape::object::{Category, ObjectParams, ObjectSpec};
use preshape::rng::{stream, Stage};

#[path = "../tests/haptics_support/mod.rs"]
mod haptics_support;
use haptics_support::blind_plan;

fn row(label: &str, mus: &[f64], probes: &mut [u32]) {
    probes.sort_unstable();
    let n = mus.len() as f64;
    let good = mus.iter().filter(|m| **m < 0.35).count() as f64 / n;
    let inf = mus.iter().filter(|m| m.is_infinite()).count() as f64 / n;
    let mut sorted = mus.to_vec();
    sorted.sort_by(f64::total_cmp);
    let mean = probes.iter().sum::<u32>() as f64 / n;
    let long = probes.iter().filter(|p| **p >= 20).count() as f64 / n;
    let single = probes.iter().filter(|p| **p == 1).count() as f64 / n;
    println!(
        "{label:<28} n {:>4} good {good:.2} mu0_median {:.3} inf {inf:.2} probes mean {mean:.2} median {} long {long:.2} single {single:.2}",
        mus.len(),
        sorted[sorted.len() / 2],
        probes[probes.len() / 2]
    );
}

fn main() {
    let op = ObjectParams::default();
    let mut cp = ControllerParams::default();
    if let Some(t) = std::env::var("EPS_TOL").ok().and_then(|s| s.parse().ok()) {
        cp.epsilon_tol = t;
    }
    println!("epsilon_tol {}", cp.epsilon_tol);
    for (name, hp) in [
        ("exact", GeometricHandParams::default()),
        ("noisy 1mm/3deg", GeometricHandParams { position_noise: 0.001, normal_noise_deg: 3.0, ..Default::default() }),
        ("sphere tips 8mm", GeometricHandParams { tip_radius: 0.008, ..Default::default() }),
    ] {
        println!("== geometric hand: {name}; 600 objects per category, seed 1, centre error ±4 mm");
        for set in [FingerSet::Pair01, FingerSet::Triple] {
            let mut all_mu = Vec::new();
            let mut all_p = Vec::new();
            for cat in Category::ALL {
                let (mut mus, mut probes) = (Vec::new(), Vec::new());
                for ep in 0..600u64 {
                    let spec = ObjectSpec::sample_category(&op, cat, &mut stream(1, ep, Stage::Object));
                    let plan = blind_plan(&spec, set, 1, ep);
                    let hp = GeometricHandParams { noise_seed: ep, ..hp.clone() };
                    let mut hand = GeometricHand::new(&spec, hp).unwrap();
                    let o = run_grasp(&mut hand, &plan, &cp);
                    mus.push(o.mu0.unwrap_or(f64::INFINITY));
                    probes.push(o.probes);
                }
                all_mu.extend(&mus);
                all_p.extend(&probes);
                row(&format!("{}-finger {cat}", set.count()), &mus, &mut probes);
            }
            row(&format!("{}-finger all", set.count()), &all_mu, &mut all_p);
        }
    }
}
