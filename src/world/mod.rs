//! The physical world: table, procedural objects, and (with the hand) stepping.
pub mod grasp_world;
pub mod lift_profile;
pub mod object;
pub mod object_params;
pub mod physical_hand;
pub mod sliding;
pub mod spin_friction;
pub mod table;

pub use grasp_world::{GraspWorld, PalmPose};
pub use object::{Category, CrossSection, GroundTruth, ObjectSpec};
pub use object_params::ObjectParams;
pub use physical_hand::LiftOutcome;
