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
//! - kernels reach to 5σ and are renormalised; scales σ ≥ 4 px are filtered on a Gaussian
//!   pyramid with exact clamp-to-edge borders, exact residual σ and cubic B-spline
//!   upsampling (`filters`, `pyramid`; accuracy against full Gaussian derivatives in
//!   docs/algorithms.md §6);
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
mod passes;
pub mod pyramid;
pub mod saliency;
pub mod salient;
pub mod scale_space;

pub use compound::{Feature, FeatureMatch, Link, Placement, Primitive};
pub use features::PrimitiveKind;
pub use generate::{expand_feature, sample_feature};
pub use measurements::{Measurements, VisionError, VisionWorkspace};
pub use params::VisionParams;
pub use salient::{SalientKind, SalientPoint};
