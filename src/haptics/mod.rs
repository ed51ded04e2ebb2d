//! Haptic grasping (Coelho & Grupen): wrench residual, probing controller, μ0, lift test.
pub mod mu0;
pub mod params;
pub mod wrench;

pub use mu0::{mu0, Mu0};
pub use params::ControllerParams;
pub use wrench::{GraspWrench, WrenchError};
