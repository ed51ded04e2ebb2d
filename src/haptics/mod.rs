//! Haptic grasping (Coelho & Grupen): wrench residual, probing controller, μ0, lift test.
pub mod params;

pub use params::ControllerParams;
