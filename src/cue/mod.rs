//! Pre-shape sources behind one trait: blind, the visual learner, the oracle.
pub mod blind;
pub mod oracle;
pub mod preshape;
pub mod vision_space;
pub mod visual;

pub use blind::Blind;
pub use oracle::Oracle;
pub use preshape::{Decision, GraspObservation, Preshape, View};
pub use vision_space::VisionSpace;
pub use visual::VisualCue;

use crate::rng::PreshapeRng;

/// A source of pre-shapes (docs/design.md, "The pre-shape sources").
///
/// `recommend` takes `&self` so a frozen source can serve many episodes in
/// parallel; what it must remember for learning travels in the decision's context.
pub trait Cue {
    /// Per-episode state carried from `recommend` to `observe`.
    type Context;
    /// What to do before touching: finger class and initial hand azimuth.
    fn recommend(&self, view: &View<'_>, rng: &mut PreshapeRng) -> Decision<Self::Context>;
    /// Learns from the executed grasp; returns the time spent (ms). A no-op for fixed sources.
    fn observe(
        &mut self,
        view: &View<'_>,
        decision: &Decision<Self::Context>,
        outcome: &GraspObservation,
        rng: &mut PreshapeRng,
    ) -> f64;
}
