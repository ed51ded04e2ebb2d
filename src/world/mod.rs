//! The physical world: table, procedural objects, and (with the hand) stepping.
pub mod object;
pub mod object_params;

pub use object::{Category, CrossSection, GroundTruth, ObjectSpec};
pub use object_params::ObjectParams;
