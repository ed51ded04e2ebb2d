//! One episode's record, as written to `episodes.jsonl` (docs/design.md, Outputs).

use serde::{Deserialize, Serialize};

use crate::object::Category;
use crate::reach::Detection;
use crate::world::MotionSteps;

/// The condition name of on-line learning episodes.
pub const ONLINE: &str = "online";

/// Milliseconds spent in each stage of one episode.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct StageTiming {
    /// Rendering the overhead image.
    pub render: f64,
    /// Measuring the image (scale space, salient points, features).
    pub vision: f64,
    /// The learner's recommendation and update.
    pub learn: f64,
    /// Simulating the grasp (physics and controller).
    pub physics: f64,
}

/// The outcome of one grasp under one condition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    /// `haptic2`, `haptic3`, `cued`, `oracle` or `online`.
    pub condition: String,
    /// Episode index within its phase.
    pub episode: u64,
    /// The run seed.
    pub seed: u64,
    /// Object category (ground truth).
    pub object: Category,
    /// Number of fingers used (2 or 3).
    pub fingers: u8,
    /// Hand azimuth of the pre-shape (deg).
    pub initial_azimuth_deg: f64,
    /// Hand orientation θ_H at the end of the grasp (deg), when contacts existed.
    pub final_azimuth_deg: Option<f64>,
    /// Number of probes (finger displacements with re-approach).
    pub probes: u32,
    /// μ0, the friction the grasp needs; `None` when infinite.
    pub mu0: Option<f64>,
    /// Whether μ0 is infinite (friction cannot balance the residual, or no grasp).
    pub mu0_infinite: bool,
    /// Whether the controller met its convergence criterion.
    pub converged: bool,
    /// Whether the lift test held the object (`None` when it was not run).
    pub held: Option<bool>,
    /// The lift's physical prediction: the least fingertip friction with which the grip at lift
    /// start resists gravity plus the lift's peak acceleration (`None`: none suffices, or no lift).
    pub mu_lift: Option<f64>,
    /// Whether the prediction says the lift holds (`mu_lift < hand.fingertip_friction`); `None` without a lift.
    pub lift_predicted: Option<bool>,
    /// Largest fingertip penetration into the object during the lift's hold (mm).
    pub penetration_mm: Option<f64>,
    /// Rotation of the object relative to the hand during the lift and hold (deg).
    pub lift_rotation_deg: Option<f64>,
    /// For a two-finger pinch across flat faces, the turn at which its pushes balance about
    /// the vertex (deg; docs/lift_friction.md, "Pinches that turn"); `mu_lift` is null when it
    /// reaches `hand.max_lift_rotation_deg`. `None` for other grasps and without a lift.
    pub pinch_turn_deg: Option<f64>,
    /// Displacement of the grasped point relative to the hand during the lift and hold (mm).
    pub lift_slip_mm: Option<f64>,
    /// Fastest sliding of the object at a gripping contact during the lift and hold (mm/s,
    /// averaged over 10 ms): a slip shows as a burst, creep and rolling stay slow.
    pub lift_sliding_mm_s: Option<f64>,
    /// Number of contacts of non-fingertip links (phalanges, palm) with the object, grasp and lift.
    pub link_contacts: usize,
    /// How many times a re-sensed finger had lost its contact during the grasp (it was re-approached).
    pub contact_losses: u32,
    /// Horizontal displacement of the object during the grasp (mm).
    pub object_shift_mm: f64,
    /// Whether the pre-shape came from a visual cue (not blind).
    pub cued: bool,
    /// The learned feature that cued the grasp, if any.
    pub feature_id: Option<u64>,
    /// Circular distance between the cued azimuth and the final θ_H (deg).
    pub prediction_error_deg: Option<f64>,
    /// How the controller ended: the `kind` of `haptics::HapticStatus` (`converged_tolerance`,
    /// `converged_stalled`, `converged_local_minimum`, `probe_limit`, `invalid_input`,
    /// `preshape_failed`, `approach_missed`, `contact_lost`, `motion_failed`, `bad_contacts`).
    pub status: String,
    /// The world steps of the grasp and its lift, by motion (deterministic, unlike
    /// `timing_ms`; zero for a grasp that was not simulated).
    #[serde(default)]
    pub world_steps: MotionSteps,
    /// Per-stage time (ms).
    pub timing_ms: StageTiming,
    /// Where the reach cue put the grasping point (`cued_vision_reach` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reach: Option<ReachRecord>,
}

/// The reach cue's result in one episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReachRecord {
    /// The triangulated grasping point the hand was sent to (mm, world).
    pub point_mm: [f64; 3],
    /// Its distance from the true grasping point (mm; evaluation only).
    pub error_mm: f64,
    /// Its horizontal (x/y) distance from the true grasping point (mm).
    pub horizontal_error_mm: f64,
    /// The least-squares intersection of the detections' rays, for comparison (mm, world).
    pub least_squares_mm: Option<[f64; 3]>,
    /// Each view's most probable pixel and its probability.
    pub detections: Vec<Detection>,
}
