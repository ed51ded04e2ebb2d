//! The physical world: the rapier world with the table, one object (`crate::object`) and the
//! hand, and the simulated motions, sensing and lift test.
mod build;
mod face_contact;
pub mod grasp_world;
pub mod grip_modes;
mod initial_pose;
pub mod lift_exit;
pub mod lift_profile;
pub mod lift_test;
pub mod motion_steps;
mod mounts;
mod palm_pose;
pub mod parked;
pub mod physical_hand;
mod queries;
mod sensing;
pub mod sliding;
pub mod spin_friction;
pub mod table;

pub use grasp_world::{GraspWorld, PalmPose};
pub use lift_test::LiftOutcome;
pub use motion_steps::{Motion, MotionSteps};
