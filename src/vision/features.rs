//! Primitive features (dissertation §3.4): edgel 2-vectors and texel 15-vectors of
//! rotation-normalised, scale-normalised Gaussian-derivative responses, and the normalised
//! inner product that compares them (Eqs. 3.13–3.14).

use serde::{Deserialize, Serialize};

use super::filters::{steered_bases_with, SteerAngles};
use super::salient::SalientKind;
use super::scale_space::ScaleSpace;

/// The kind of a primitive (sub)feature.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum PrimitiveKind {
    /// Two first-derivative responses at one scale.
    Edgel,
    /// 2 first- and 3 second-derivative responses at σ/√2, σ, σ√2.
    Texel,
}

impl PrimitiveKind {
    /// The length of its response vector (2 or 15).
    pub fn len(self) -> usize {
        match self {
            Self::Edgel => 2,
            Self::Texel => 15,
        }
    }

    /// Never empty (for clippy's `len` convention).
    pub fn is_empty(self) -> bool {
        false
    }

    /// The primitive kind that salient points of `kind` serve as reference for.
    pub fn of(kind: SalientKind) -> Self {
        match kind {
            SalientKind::Edgel => Self::Edgel,
            SalientKind::Blob | SalientKind::Corner => Self::Texel,
        }
    }
}

/// The edgel vector [I_1^θ, I_1^{θ+π/2}] at (x, y, σ), steered to θ (normalised by σ).
pub fn edgel_vector(ss: &ScaleSpace, x: f64, y: f64, sigma: f64, theta: f64) -> [f64; 2] {
    let n = ss.sample(x, y, sigma);
    let (c, s) = (theta.cos(), theta.sin());
    [c * n[0] + s * n[1], -s * n[0] + c * n[1]]
}

/// The texel vector at (x, y) with intrinsic scale σ, steered to θ: for each of σ/√2, σ, σ√2
/// the five steered bases (first derivative at θ, θ+π/2; second at θ, θ+π/3, θ+2π/3).
pub fn texel_vector(ss: &ScaleSpace, x: f64, y: f64, sigma: f64, theta: f64) -> [f64; 15] {
    let t = 2.0 * (sigma.max(1e-9) / ss.sigmas()[0]).log2();
    let mut out = [0.0; 15];
    let angles = SteerAngles::new(theta);
    for (k, dt) in [-1.0, 0.0, 1.0].into_iter().enumerate() {
        let b = steered_bases_with(ss.sample_level(x, y, t + dt), &angles);
        out[5 * k..5 * k + 5].copy_from_slice(&b);
    }
    out
}

/// Appends the vector of a primitive of `kind` at (x, y, σ) steered to θ.
pub fn push_vector(ss: &ScaleSpace, kind: PrimitiveKind, x: f64, y: f64, sigma: f64, theta: f64, out: &mut Vec<f64>) {
    match kind {
        PrimitiveKind::Edgel => out.extend_from_slice(&edgel_vector(ss, x, y, sigma, theta)),
        PrimitiveKind::Texel => out.extend_from_slice(&texel_vector(ss, x, y, sigma, theta)),
    }
}

/// max(0, aᵀb / (‖a‖ ‖b‖)), 0 when either vector vanishes (Eq. 3.13).
pub fn similarity(a: &[f64], b: &[f64]) -> f64 {
    let (mut ab, mut aa, mut bb) = (0.0, 0.0, 0.0);
    for (x, y) in a.iter().zip(b) {
        ab += x * y;
        aa += x * x;
        bb += y * y;
    }
    if aa <= 0.0 || bb <= 0.0 {
        0.0
    } else {
        (ab / (aa * bb).sqrt()).max(0.0)
    }
}
