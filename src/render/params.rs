//! Renderer parameters (`[render]` in a scene).

use serde::{Deserialize, Serialize};

use crate::params::{check_range, ParamError};

/// Camera, lighting and sensor-model settings of the overhead renderer.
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
}

impl Default for RenderParams {
    fn default() -> Self {
        Self { width: 128, height: 128, noise_sigma: 0.02, light_azimuth_deg: 30.0, light_elevation_deg: 55.0 }
    }
}

impl RenderParams {
    /// Checks every range; keys are relative to `render`.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("width", self.width as f64, 16.0, 4096.0)?;
        check_range("height", self.height as f64, 16.0, 4096.0)?;
        check_range("noise_sigma", self.noise_sigma, 0.0, 0.5)?;
        check_range("light_azimuth_deg", self.light_azimuth_deg, -360.0, 360.0)?;
        check_range("light_elevation_deg", self.light_elevation_deg, 5.0, 90.0)
    }
}
