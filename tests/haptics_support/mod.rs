//! Shared by the geometric-hand tests: the blind grasp plan of one episode.

use preshape::haptics::{FingerSet, GraspPlan};
use preshape::object::ObjectSpec;
use preshape::rng::{stream, Stage};
use rand::RngExt;

/// Episode `ep`'s blind plan for `spec`: a uniform initial azimuth and a
/// uniform ±4 mm error of the grasp centre, both from the episode's cue stream.
pub fn blind_plan(spec: &ObjectSpec, set: FingerSet, seed: u64, ep: u64) -> GraspPlan {
    let mut rng = stream(seed, ep, Stage::Cue);
    let azimuth = rng.random::<f64>() * std::f64::consts::TAU;
    let err = [rng.random::<f64>() * 0.008 - 0.004, rng.random::<f64>() * 0.008 - 0.004];
    GraspPlan {
        center: [spec.center[0] + err[0], spec.center[1] + err[1]],
        contact_height: spec.height / 2.0,
        open_radius: 0.07,
        fingers: set,
        azimuth,
    }
}
