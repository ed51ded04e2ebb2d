//! Blind grasps: a fixed finger class and a uniformly random azimuth (the papers' native controllers).

use std::f64::consts::TAU;

use rand::RngExt;

use super::preshape::{GraspObservation, Preshape, View};
use super::Cue;
use crate::learn::FingerClass;
use crate::rng::PreshapeRng;

/// Haptic-only grasping with `class` fingers from a random azimuth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Blind {
    /// The finger class always used.
    pub class: FingerClass,
}

impl Cue for Blind {
    fn recommend(&mut self, _view: &View<'_>, rng: &mut PreshapeRng) -> Preshape {
        Preshape { class: self.class, azimuth: rng.random::<f64>() * TAU, cued: false, feature_id: None }
    }

    fn observe(&mut self, _view: &View<'_>, _preshape: &Preshape, _outcome: &GraspObservation, _rng: &mut PreshapeRng) {}
}
