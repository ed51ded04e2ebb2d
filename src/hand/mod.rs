//! The Stanford/JPL hand: URDF loading, finger kinematics, motors, fingertip sensors.
pub mod arm;
pub mod contact;
pub mod error;
pub mod fingertips;
pub mod kinematics;
pub mod model;
pub mod params;
pub mod sensor;
pub mod urdf_check;
pub mod urdf_xml;

pub use arm::ArmParams;
pub use contact::{FingerId, HandLink, LinkContact, SensedContact, THUMB};
pub use fingertips::{Approach, Fingertips, MotionError, Placement};
pub use kinematics::{FingerGeometry, FingerJoints};
pub use model::{HandError, HandModel, NUM_FINGERS};
pub use params::{HandParams, LiftHold};
