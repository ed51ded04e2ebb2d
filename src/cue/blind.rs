//! Blind grasps: a fixed finger class and a uniformly random azimuth (the papers' native controllers).

use std::f64::consts::TAU;

use rand::RngExt;

use super::preshape::{Decision, GraspObservation, Preshape, View};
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
    type Context = ();

    fn recommend(&self, _view: &View<'_>, rng: &mut PreshapeRng) -> Decision<()> {
        Decision::fixed(Preshape {
            class: self.class,
            azimuth: rng.random::<f64>() * TAU,
            cued: false,
            feature_id: None,
        })
    }

    fn observe(&mut self, _: &View<'_>, _: &Decision<()>, _: &GraspObservation, _: &mut PreshapeRng) -> f64 {
        0.0
    }
}
