//! Feature space (Piater 2001, ch. 3): steerable Gaussian-derivative filters, a half-octave
//! scale space, salient edgels and texels, primitive and geometric-compound features.
//!
//! `Measurements::new(image, params)` filters an image once (scale space, salient points,
//! each point's own primitive vector); every [`Feature`] (data: serde, `Clone`, `PartialEq`)
//! is then evaluated against those shared measurements with [`Feature::evaluate`].
//!
//! Choices beyond, or different from, the dissertation (each documented where it is made):
//! - responses are scale-normalised (σᵈ I_d, γ = 1) before they enter feature vectors, so
//!   texel vectors mixing orders and scales are comparable across zoom (`scale_space`);
//! - scales σ ≥ 4 px are filtered on a padded Gaussian pyramid with exact residual σ and
//!   cubic upsampling (≤ 2.5 % of the response range from direct convolution; `filters`);
//! - border rule: clamp-to-edge extension; salient points are kept only where their support
//!   disc (radius σ) lies inside the image (`salient`);
//! - salient positions and scales are refined to sub-pixel / sub-level precision by parabolas;
//!   saliency thresholds are relative to the image's own maxima, with a noise floor (edgels)
//!   and an absolute contrast floor, and the strongest `max_edgels` / `max_texels` are kept;
//! - responses at positions or scales outside the image / scale range are clamped to the
//!   border / end levels (`ScaleSpace::sample`).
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
