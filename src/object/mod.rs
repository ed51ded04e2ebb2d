//! Procedural objects as pure data: their parameters and distributions (`params`), a sampled
//! prism (`spec`: cross-section, pose, its parry shape for physics and ray casts) and its
//! ground truth. Used by `world`, `render`, `haptics`, `cue` and `experiment`; no physics here.
pub mod mesh;
pub mod params;
pub mod polygon;
pub mod spec;

pub use params::ObjectParams;
pub use spec::{Category, CrossSection, GroundTruth, ObjectSpec};
