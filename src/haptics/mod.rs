//! Haptic grasping (Coelho & Grupen): wrench residual, probing controller, μ0, lift test.
pub mod controller;
pub mod finger_set;
pub mod geometric_hand;
pub mod mu0;
pub mod orientation;
pub mod params;
pub mod step;
pub mod wrench;

pub use controller::{run_grasp, GraspPlan, HapticOutcome, HapticStatus, ProbeRecord};
pub use finger_set::FingerSet;
pub use geometric_hand::{GeometricHand, GeometricHandParams};
pub use mu0::{mu0, Mu0};
pub use orientation::hand_orientation;
pub use params::ControllerParams;
pub use wrench::{GraspWrench, WrenchError};
