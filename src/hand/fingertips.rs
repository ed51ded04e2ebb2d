//! The motion primitives a grasp controller commands, behind one trait
//! (docs/algorithms.md §2): pre-shape, guarded approach, probe, re-sense.
//!
//! The physical hand in rapier implements it; so does an exact geometric
//! hand used in tests to check the controller against closed forms.

use super::contact::{FingerId, SensedContact};

/// How a guarded approach ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Approach {
    /// The fingertip touched the object: the sensed contact.
    Touch(SensedContact),
    /// The travel limit was reached without touching (m travelled).
    Miss {
        /// Distance travelled before giving up (m).
        travel: f64,
    },
}

/// Where one finger is placed by a pre-shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// The finger.
    pub finger: FingerId,
    /// Azimuth of the fingertip around the grasp centre (rad, world frame).
    pub azimuth: f64,
}

/// Errors of the motion primitives (not of user input).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MotionError {
    /// A fingertip target lies outside the finger's workspace.
    #[error("finger {finger}: target out of reach ({why})")]
    Unreachable {
        /// The finger.
        finger: FingerId,
        /// Why the target cannot be reached.
        why: String,
    },
    /// The primitive was asked of a finger that is not part of the current pre-shape.
    #[error("finger {0} is not in the current pre-shape")]
    NotPreshaped(FingerId),
}

/// The hand as the grasp controller sees it.
pub trait Fingertips {
    /// Opens the hand above `center` (world x, y): each placed fingertip goes
    /// to radius `radius` at its azimuth and height `z`; other fingers are parked.
    fn preshape(&mut self, center: [f64; 2], z: f64, radius: f64, placements: &[Placement]) -> Result<(), MotionError>;
    /// Moves `finger` horizontally toward the vertical axis through the grasp
    /// centre until the sensed normal force exceeds the touch threshold or the travel limit is hit.
    fn approach(&mut self, finger: FingerId) -> Result<Approach, MotionError>;
    /// One probe: lift `finger` off the surface, move it by the tangential
    /// displacement `delta` (world, m), and approach again.
    fn probe(&mut self, finger: FingerId, delta: [f64; 3]) -> Result<Approach, MotionError>;
    /// Re-reads the fingertip sensor of `finger` (None when not touching).
    fn sense(&mut self, finger: FingerId) -> Option<SensedContact>;
}
