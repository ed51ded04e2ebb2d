//! The ceiling: a pre-shape from ground truth (category and pose).
//!
//! Two fingers across a face pair of a cube (the thumb on a face, the finger on
//! the opposite one), three at the face midpoints of a triangle, two for a
//! cylinder at a random azimuth. Not a baseline to beat: what a perfect visual
//! system could ask of the haptic controller.

use std::f64::consts::TAU;

use rand::RngExt;

use super::preshape::{Decision, GraspObservation, Preshape, View};
use super::Cue;
use crate::learn::FingerClass;
use crate::object::Category;
use crate::rng::PreshapeRng;

/// The ground-truth pre-shape source.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Oracle;

impl Cue for Oracle {
    type Context = ();

    fn recommend(&self, view: &View<'_>, rng: &mut PreshapeRng) -> Decision<()> {
        // The thumb's azimuth: towards the midpoint direction of face 0, i.e. along its outward normal.
        // Without ground truth (an image-only view) the oracle knows nothing: two fingers, random azimuth.
        let category = view.truth.map(|t| t.category);
        let face0 = view.truth.and_then(|t| t.face_normals.first()).map(|n| n[1].atan2(n[0]));
        let (class, azimuth) = match (category, face0) {
            (Some(Category::Triangle), Some(a)) => (FingerClass::Three, a),
            (Some(Category::Cube), Some(a)) => (FingerClass::Two, a),
            _ => (FingerClass::Two, rng.random::<f64>() * TAU),
        };
        Decision::fixed(Preshape { class, azimuth: crate::angles::wrap_0_2pi(azimuth), cued: false, feature_id: None })
    }

    fn observe(&mut self, _: &View<'_>, _: &Decision<()>, _: &GraspObservation, _: &mut PreshapeRng) -> f64 {
        0.0
    }
}
