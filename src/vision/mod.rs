//! Feature space (Piater ch. 3): steerable filters, scale space, salient points, features.
pub mod params;

pub use params::VisionParams;
