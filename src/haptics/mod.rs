//! Haptic grasping (Coelho & Grupen; docs/algorithms.md §3–4): wrench residual, μ0, the lift
//! friction, hand orientation θ_H, the four probing controllers, and an idealised geometric hand for tests.
pub mod controller;
pub mod finger_set;
pub mod free_grip;
pub mod geometric_hand;
mod lift_balance;
pub mod lift_friction;
pub mod lift_swing;
pub mod max_norm;
pub mod mu0;
pub mod orientation;
pub mod outcome;
pub mod params;
pub mod pinch_turn;
pub mod plane;
pub mod step;
pub mod wrench;

pub use controller::run_grasp;
pub use finger_set::FingerSet;
pub use free_grip::{free_grip_balance, free_grip_lift_friction};
pub use geometric_hand::{GeometricHand, GeometricHandParams};
pub use lift_friction::{lift_friction, rigid_lift_friction, LiftContact, LiftFriction};
pub use mu0::{mu0, Mu0};
pub use orientation::hand_orientation;
pub use outcome::{GraspPlan, HapticOutcome, HapticStatus, ProbeRecord};
pub use params::ControllerParams;
pub use pinch_turn::pinch_turn;
pub use step::ForceModel;
pub use wrench::{GraspWrench, WrenchError};
