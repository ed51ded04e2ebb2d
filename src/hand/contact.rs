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

/// A hand link other than a fingertip: what can touch the object besides the sensing tips.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum HandLink {
    /// The palm plate.
    Palm,
    /// The proximal phalanx of a finger.
    Proximal(FingerId),
    /// The distal phalanx of a finger (between joint 3 and the fingertip sphere).
    Distal(FingerId),
}

impl HandLink {
    /// The finger the link belongs to (`None` for the palm).
    pub fn finger(self) -> Option<FingerId> {
        match self {
            HandLink::Palm => None,
            HandLink::Proximal(i) | HandLink::Distal(i) => Some(i),
        }
    }
}

/// A contact of a non-fingertip link with the object (world frame; the largest force seen
/// while the contact lasted, with the point and normal of that instant).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct LinkContact {
    /// The link touching the object.
    pub link: HandLink,
    /// Contact point on the object's surface (m).
    pub position: [f64; 3],
    /// Unit surface normal pointing into the object.
    pub normal: [f64; 3],
    /// Normal force magnitude (N).
    pub force: f64,
}
