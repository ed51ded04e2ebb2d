//! What a pre-shape source decides before touching, and what it learns from.

use image::GrayImage;
use serde::{Deserialize, Serialize};

use crate::learn::FingerClass;
use crate::object::GroundTruth;

/// A pre-shape: the finger class and the hand's initial azimuth.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Preshape {
    /// Two or three fingers.
    pub class: FingerClass,
    /// Initial hand azimuth θ_h (rad, world frame).
    pub azimuth: f64,
    /// Whether a visual cue chose the azimuth (false: blind or oracle).
    pub cued: bool,
    /// The learned feature behind the choice, if any.
    pub feature_id: Option<u64>,
}

/// What a cue may look at: the overhead image, and ground truth that only the
/// oracle reads (the visual learner and blind grasps never touch it).
#[derive(Debug, Clone, Copy)]
pub struct View<'a> {
    /// The rendered overhead image.
    pub image: &'a GrayImage,
    /// Ground truth of the object (oracle only); `None` where a decision must come from
    /// images alone (`cued_vision_reach`).
    pub truth: Option<&'a GroundTruth>,
}

impl<'a> View<'a> {
    /// A view of the image alone: no source can read ground truth through it.
    pub fn image_only(image: &'a GrayImage) -> Self {
        Self { image, truth: None }
    }
}

/// The executed grasp's result, as the learner needs it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GraspObservation {
    /// Hand orientation θ_H at convergence (rad), `None` when no grasp configuration was reached.
    pub final_azimuth: Option<f64>,
    /// μ0 of the final configuration, `None` when infinite.
    pub mu0: Option<f64>,
    /// Probes used.
    pub probes: u32,
}

/// A cue's decision: the pre-shape, the cue's own context for learning, and its cost.
#[derive(Debug, Clone)]
pub struct Decision<C> {
    /// The pre-shape to execute.
    pub preshape: Preshape,
    /// What the cue needs again in `observe`.
    pub context: C,
    /// Time spent measuring the image (ms).
    pub vision_ms: f64,
    /// Time spent choosing (ms).
    pub learn_ms: f64,
}

impl Decision<()> {
    /// A decision of a source that neither looks nor learns.
    pub fn fixed(preshape: Preshape) -> Self {
        Self { preshape, context: (), vision_ms: 0.0, learn_ms: 0.0 }
    }
}
