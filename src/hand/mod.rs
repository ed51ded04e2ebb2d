//! The Stanford/JPL hand: URDF loading, finger kinematics, motors, fingertip sensors.
pub mod contact;
pub mod fingertips;
pub mod params;

pub use contact::{FingerId, SensedContact, THUMB};
pub use fingertips::{Approach, Fingertips, MotionError, Placement};
pub use params::HandParams;
