//! Renderer parameters (`[render]` in a scene).
//!
//! Intensities are linear and relative: a white (albedo 1) surface facing a
//! light of `light_intensity` 1 with no ambient term renders at 1.0 (saturation).

use serde::{Deserialize, Serialize};

use crate::params::{check_int_range, check_positive, check_range, ParamError, Validate};

/// Camera, lighting, table and sensor-model settings of the overhead renderer (docs/algorithms.md §5).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RenderParams {
    /// Image width (px).
    pub width: u32,
    /// Image height (px).
    pub height: u32,
    /// Standard deviation of additive pixel noise (intensity in [0, 1]).
    pub noise_sigma: f64,
    /// Azimuth of the directional light (deg, from +x toward +y).
    pub light_azimuth_deg: f64,
    /// Elevation of the directional light above the table (deg).
    pub light_elevation_deg: f64,
    /// Width of table (z = 0) seen across the image's `width` (m); fixes the field of view.
    pub table_extent_m: f64,
    /// Height of the pinhole above the table top (m); the camera looks straight down at (0, 0).
    pub camera_height_m: f64,
    /// Supersampling: rays per pixel along each axis (2 → 2×2 rays per pixel).
    pub supersample: u32,
    /// Standard deviation of the Gaussian camera PSF (px); 0 disables the blur.
    pub blur_sigma: f64,
    /// Ambient irradiance (reaches every surface, also in shadow).
    pub ambient: f64,
    /// Irradiance of the directional light at normal incidence.
    pub light_intensity: f64,
    /// Mean diffuse reflectance of the table top.
    pub table_albedo: f64,
    /// Relative amplitude of the procedural table texture (0 = flat table).
    pub texture_amplitude: f64,
    /// Cell size of the coarse texture octave (m); a fine octave at a quarter of it is added.
    pub texture_scale_m: f64,
    /// Cast shadow rays (false: every table point is lit).
    pub shadows: bool,
    /// Angular radius of the disc (area) light (deg); 0 = a point-like directional light, hard shadows.
    pub area_light_radius_deg: f64,
    /// Shadow rays per camera ray when the area light is on (stratified over the disc).
    pub area_light_samples: u32,
}

impl Default for RenderParams {
    fn default() -> Self {
        Self {
            width: 128,
            height: 128,
            noise_sigma: 0.02,
            light_azimuth_deg: 30.0,
            light_elevation_deg: 55.0,
            table_extent_m: 0.2,
            camera_height_m: 0.6,
            supersample: 2,
            blur_sigma: 0.5,
            ambient: 0.3,
            light_intensity: 0.8,
            table_albedo: 0.35,
            texture_amplitude: 0.05,
            texture_scale_m: 0.012,
            shadows: true,
            area_light_radius_deg: 0.0,
            area_light_samples: 4,
        }
    }
}

/// Most camera rays per image (width × height × supersample²): 4096² rays.
pub const MAX_CAMERA_RAYS: u64 = 4096 * 4096;

impl RenderParams {
    /// Unit vector from the table toward the (centre of the) light, world frame.
    pub fn light_direction(&self) -> [f64; 3] {
        let (az, el) = (self.light_azimuth_deg.to_radians(), self.light_elevation_deg.to_radians());
        [el.cos() * az.cos(), el.cos() * az.sin(), el.sin()]
    }

    /// Intensity difference between lit and fully shadowed table of mean albedo:
    /// `table_albedo · light_intensity · sin(elevation)` (ambient-only vs ambient + direct).
    pub fn table_shadow_contrast(&self) -> f64 {
        self.table_albedo * self.light_intensity * self.light_elevation_deg.to_radians().sin()
    }
}

impl Validate for RenderParams {
    /// Checks every range; keys are relative to `render`.
    fn validate(&self) -> Result<(), ParamError> {
        check_int_range("width", self.width as u64, 16, 4096)?;
        check_int_range("height", self.height as u64, 16, 4096)?;
        check_range("noise_sigma", self.noise_sigma, 0.0, 0.5)?;
        check_range("light_azimuth_deg", self.light_azimuth_deg, -360.0, 360.0)?;
        let el = self.light_elevation_deg;
        if !el.is_finite() || el <= 0.0 {
            return Err(ParamError::new(
                "light_elevation_deg",
                format!("the light must be above the horizon (elevation in [5, 90] deg), got {el}"),
            ));
        }
        check_range("light_elevation_deg", el, 5.0, 90.0)?;
        check_range("table_extent_m", self.table_extent_m, 0.02, 2.0)?;
        check_range("camera_height_m", self.camera_height_m, 0.15, 10.0)?;
        check_int_range("supersample", self.supersample as u64, 1, 8)?;
        let rays = self.width as u64 * self.height as u64 * (self.supersample as u64).pow(2);
        if rays > MAX_CAMERA_RAYS {
            return Err(ParamError::new(
                "supersample",
                format!("width x height x supersample^2 = {rays} camera rays per image, more than {MAX_CAMERA_RAYS}"),
            ));
        }
        check_range("blur_sigma", self.blur_sigma, 0.0, 5.0)?;
        check_range("ambient", self.ambient, 0.0, 1.0)?;
        check_range("light_intensity", self.light_intensity, 0.0, 2.0)?;
        if self.ambient + self.light_intensity <= 0.0 {
            return Err(ParamError::new(
                "light_intensity",
                "ambient and light_intensity are both 0: the image is black",
            ));
        }
        check_range("table_albedo", self.table_albedo, 0.0, 1.0)?;
        check_range("texture_amplitude", self.texture_amplitude, 0.0, 0.5)?;
        check_positive("texture_scale_m", self.texture_scale_m)?;
        check_range("texture_scale_m", self.texture_scale_m, 0.002, 0.5)?;
        check_range("area_light_radius_deg", self.area_light_radius_deg, 0.0, 20.0)?;
        if self.light_elevation_deg - self.area_light_radius_deg <= 0.0 {
            return Err(ParamError::new(
                "area_light_radius_deg",
                format!(
                    "the area light reaches below the horizon (elevation {el} deg minus radius {} deg must be > 0)",
                    self.area_light_radius_deg
                ),
            ));
        }
        check_int_range("area_light_samples", self.area_light_samples as u64, 1, 64)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_contrast_is_positive() {
        let p = RenderParams::default();
        p.validate().unwrap();
        assert!(p.table_shadow_contrast() > 0.2);
        let l = p.light_direction();
        assert!(((l[0] * l[0] + l[1] * l[1] + l[2] * l[2]) - 1.0).abs() < 1e-12);
    }
}
