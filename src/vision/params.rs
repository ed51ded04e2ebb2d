//! Feature-space parameters (`[vision]` in a scene).

use serde::{Deserialize, Serialize};

use crate::params::{check_int_range, check_range, ParamError, Validate};

/// Feature-space settings (dissertation ch. 3).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct VisionParams {
    /// Smallest scale σ_0 in pixels; the scales are σ_i = σ_0 2^{i/2}.
    pub sigma_0: f64,
    /// The largest scale as a fraction of the smaller image side (Piater: 1/4).
    pub max_sigma_fraction: f64,
    /// Edgels are kept where the projected s_edge is at least this fraction of its image maximum.
    pub edgel_threshold: f64,
    /// Edgels must also exceed this multiple of the image's median projected s_edge (noise floor).
    pub edgel_noise_factor: f64,
    /// Blob maxima are kept above this fraction of the image's largest s_blob maximum.
    pub blob_threshold: f64,
    /// Corner maxima are kept above this fraction of the image's largest s_corner maximum.
    pub corner_threshold: f64,
    /// Absolute floor: structures of lower intensity contrast (image intensities in [0, 1]) are
    /// never salient, so a flat or empty image has no salient points. Applied as
    /// 0.4 c for s_edge, 0.5 c for s_blob and 0.03 c³ for s_corner (their values for a unit
    /// step edge, disc and right-angled corner scaled to contrast c).
    pub min_contrast: f64,
    /// At most this many edgels (the strongest) are kept per image.
    pub max_edgels: usize,
    /// At most this many texels (the strongest) are kept per image.
    pub max_texels: usize,
    /// Salient points closer than max(this, their scale σ) pixels to the image border are
    /// dropped, so every kept point's support lies inside the image.
    pub border_margin: f64,
    /// Feature generation links a new primitive only to salient points within this radius (px).
    pub compound_radius: f64,
    /// …and at least this far away (px).
    pub compound_min_distance: f64,
    /// Probability that `sample_feature` proposes a texel rather than an edgel pair.
    pub texel_probability: f64,
    /// Largest number of primitives in a compound: `expand_feature` does not grow a feature
    /// that has this many. Evaluating a compound costs one filter steering per linked
    /// primitive at every reference point, so this (with the learner's `feature_cap`) bounds
    /// the cost of measuring a feature set in an image.
    pub max_primitives: usize,
}

impl Default for VisionParams {
    fn default() -> Self {
        Self {
            sigma_0: 1.0,
            max_sigma_fraction: 0.25,
            edgel_threshold: 0.1,
            edgel_noise_factor: 4.0,
            blob_threshold: 0.05,
            corner_threshold: 0.02,
            min_contrast: 0.02,
            max_edgels: 300,
            max_texels: 100,
            border_margin: 2.0,
            compound_radius: 20.0,
            compound_min_distance: 3.0,
            texel_probability: 0.5,
            max_primitives: 4,
        }
    }
}

impl Validate for VisionParams {
    /// Checks every range; keys are relative to `vision`.
    fn validate(&self) -> Result<(), ParamError> {
        check_range("sigma_0", self.sigma_0, 0.5, 8.0)?;
        check_range("max_sigma_fraction", self.max_sigma_fraction, 0.01, 0.5)?;
        check_range("edgel_threshold", self.edgel_threshold, 0.0, 1.0)?;
        check_range("edgel_noise_factor", self.edgel_noise_factor, 0.0, 100.0)?;
        check_range("blob_threshold", self.blob_threshold, 0.0, 1.0)?;
        check_range("corner_threshold", self.corner_threshold, 0.0, 1.0)?;
        check_range("min_contrast", self.min_contrast, 0.0, 1.0)?;
        check_int_range("max_edgels", self.max_edgels as u64, 1, 1_000_000)?;
        check_int_range("max_texels", self.max_texels as u64, 1, 1_000_000)?;
        // Pixel distances: the largest image is 4096 px wide (render.width).
        check_range("border_margin", self.border_margin, 0.0, 1e3)?;
        check_range("compound_radius", self.compound_radius, 0.5, 4096.0)?;
        check_range("compound_min_distance", self.compound_min_distance, 0.0, self.compound_radius)?;
        check_range("texel_probability", self.texel_probability, 0.0, 1.0)?;
        check_int_range("max_primitives", self.max_primitives as u64, 1, 64)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_absurd_values_are_named() {
        VisionParams::default().validate().unwrap();
        let p = VisionParams { compound_radius: 1e308, ..Default::default() };
        assert_eq!(p.validate().unwrap_err().key, "compound_radius");
        let p = VisionParams { max_edgels: 0, ..Default::default() };
        assert_eq!(p.validate().unwrap_err().key, "max_edgels");
        let p = VisionParams { max_primitives: 0, ..Default::default() };
        assert_eq!(p.validate().unwrap_err().key, "max_primitives");
    }
}
