//! Feature space (Piater ch. 3): steerable filters, scale space, salient points, features.
//!
//! `Measurements::new(image, params)` filters an image once; every `Feature` (a primitive
//! or a geometric compound) is then evaluated against those shared measurements.
pub mod compound;
pub mod draw;
pub mod features;
pub mod filters;
pub mod generate;
pub mod measurements;
pub mod params;
pub mod salient;
pub mod scale_space;

pub use compound::{Feature, FeatureMatch, Link, Placement, Primitive};
pub use features::PrimitiveKind;
pub use generate::{expand_feature, sample_feature};
pub use measurements::{Measurements, VisionError};
pub use params::VisionParams;
pub use salient::{SalientKind, SalientPoint};
