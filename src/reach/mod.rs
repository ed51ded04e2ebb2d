//! Reach from vision (Saxena et al. 2006): a logistic classifier of grasping-point patches on
//! several calibrated views, and the multi-view triangulation of its output into one 3-D
//! point (docs/reach.md). Training data comes from the renderer; this module only computes.
pub mod classifier;
pub mod error;
pub mod features;
pub mod labels;
pub mod locate;
pub mod logistic;
pub mod params;
pub mod rig;
pub mod triangulate;

pub use classifier::{GraspPointClassifier, ProbabilityMap};
pub use error::ReachError;
pub use locate::{Detection, ReachEstimate, VisionReach};
pub use params::ReachParams;
pub use rig::CameraRig;
