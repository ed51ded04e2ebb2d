//! What a fingertip sensor reports: the only view of the object the controller gets.

use serde::{Deserialize, Serialize};

/// Index of a finger: 0 is the thumb, 1 and 2 the two side-by-side fingers.
pub type FingerId = usize;

/// The thumb's index.
pub const THUMB: FingerId = 0;

/// One sensed fingertip contact (world frame, metres and newtons).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SensedContact {
    /// Which finger sensed it.
    pub finger: FingerId,
    /// Contact point on the object's surface (m).
    pub position: [f64; 3],
    /// Unit surface normal pointing into the object.
    pub normal: [f64; 3],
    /// Normal force magnitude (N).
    pub force: f64,
}
