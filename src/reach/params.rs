//! Reach-cue parameters (`[reach]` in a scene): the oblique cameras and their pose error,
//! Saxena's patch features, the classifier's training set and the triangulation grid.

use serde::{Deserialize, Serialize};

use crate::params::{check_int_range, check_range, ParamError, Validate};

/// The cameras, features, classifier and grid of the reach cue (docs/reach.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ReachParams {
    /// Views triangulated: the overhead camera plus `views − 1` oblique cameras.
    pub views: u32,
    /// Elevation of the oblique cameras above the table, seen from the workspace centre (deg).
    pub camera_elevation_deg: f64,
    /// Distance of the oblique cameras from the point they look at (m).
    pub camera_distance_m: f64,
    /// Azimuth of the first oblique camera (deg, from +x toward +y); the others follow at
    /// equal steps around the table.
    pub camera_azimuth_deg: f64,
    /// Height of the point the oblique cameras look at, above the workspace centre (m).
    pub camera_target_height_m: f64,
    /// Focal length of the oblique cameras (px); their image size is the overhead camera's.
    pub focal_px: f64,
    /// Std of each oblique camera's position error, per axis (mm): the true pose differs from
    /// the calibrated one the triangulation uses.
    pub pose_sigma_mm: f64,
    /// Std of each oblique camera's orientation error, per axis (deg).
    pub pose_sigma_deg: f64,
    /// Side of a feature patch (px).
    pub patch_px: u32,
    /// Spacing of the locations the classifier is evaluated at (px).
    pub stride_px: u32,
    /// Objects rendered (every view) to train the classifier.
    pub train_objects: u32,
    /// Fraction of the training objects rendered under a light and noise of their own
    /// (azimuth uniform on the circle, elevation and noise σ uniform in the ranges below; the
    /// others under the scene's), so that the classifier learns the object's shape rather
    /// than only where this scene's light casts its shadow.
    pub train_varied_fraction: f64,
    /// Light elevation range of the training views (deg) when appearance varies.
    pub train_light_elevation_deg: [f64; 2],
    /// Pixel-noise σ range of the training views when appearance varies.
    pub train_noise_sigma: [f64; 2],
    /// Held-out objects the trained classifier is measured on (accuracy, reach error).
    pub check_objects: u32,
    /// Negative training locations drawn per view, besides every positive one.
    pub negatives_per_view: u32,
    /// Ridge penalty of the logistic regression, per training example (on standardised features).
    pub ridge: f64,
    /// Newton iterations of the fit, at most.
    pub max_iterations: u32,
    /// Half-width of the triangulation grid around the workspace centre, in x and y (m).
    pub grid_half_width_m: f64,
    /// Top of the triangulation grid above the table (m); its bottom is the table.
    pub grid_top_m: f64,
    /// Cell size of the coarse triangulation grid (mm); the MAP cell is refined 4× finer.
    pub grid_step_mm: f64,
    /// Allowance for an underestimated height (mm): reaching from vision, the arm takes the
    /// object's top to be at 2ẑ plus this (and closes the fingertips half of it above ẑ), so
    /// that the fingers' phalanges clear the top edge when ẑ is a few millimetres low.
    pub top_margin_mm: f64,
}

impl Default for ReachParams {
    fn default() -> Self {
        Self {
            views: 4,
            camera_elevation_deg: 35.0,
            camera_distance_m: 0.55,
            camera_azimuth_deg: -60.0,
            camera_target_height_m: 0.025,
            focal_px: 384.0,
            pose_sigma_mm: 1.0,
            pose_sigma_deg: 0.1,
            patch_px: 8,
            stride_px: 2,
            train_objects: 200,
            check_objects: 100,
            train_varied_fraction: 0.0,
            train_light_elevation_deg: [30.0, 80.0],
            train_noise_sigma: [0.01, 0.06],
            negatives_per_view: 24,
            ridge: 1e-3,
            max_iterations: 12,
            grid_half_width_m: 0.05,
            grid_top_m: 0.08,
            grid_step_mm: 3.0,
            top_margin_mm: 6.0,
        }
    }
}

impl ReachParams {
    /// The pose error's typical image displacement (px) for a camera `distance` m away:
    /// √((f σ_θ)² + (f σ_p / d)²), the σ of Saxena's Eq. 2.
    pub fn pose_sigma_px(&self, distance: f64) -> f64 {
        let angle = self.focal_px * self.pose_sigma_deg.to_radians();
        let shift = self.focal_px * self.pose_sigma_mm * 1e-3 / distance;
        angle.hypot(shift)
    }
}

impl Validate for ReachParams {
    fn validate(&self) -> Result<(), ParamError> {
        check_int_range("views", self.views as u64, 2, 8)?;
        check_range("camera_elevation_deg", self.camera_elevation_deg, 10.0, 80.0)?;
        check_range("camera_distance_m", self.camera_distance_m, 0.15, 5.0)?;
        check_range("camera_azimuth_deg", self.camera_azimuth_deg, -360.0, 360.0)?;
        check_range("camera_target_height_m", self.camera_target_height_m, 0.0, 0.2)?;
        check_range("focal_px", self.focal_px, 20.0, 20_000.0)?;
        check_range("pose_sigma_mm", self.pose_sigma_mm, 0.0, 50.0)?;
        check_range("pose_sigma_deg", self.pose_sigma_deg, 0.0, 10.0)?;
        check_int_range("patch_px", self.patch_px as u64, 2, 32)?;
        check_int_range("stride_px", self.stride_px as u64, 1, 8)?;
        if !self.patch_px.is_multiple_of(self.stride_px) {
            return Err(ParamError::new(
                "stride_px",
                format!("must divide patch_px ({}), got {}", self.patch_px, self.stride_px),
            ));
        }
        // The fit holds every example in memory (about 1.3 MB per object at the defaults).
        check_int_range("train_objects", self.train_objects as u64, 1, 2_000)?;
        check_range("train_varied_fraction", self.train_varied_fraction, 0.0, 1.0)?;
        let [e0, e1] = self.train_light_elevation_deg;
        check_range("train_light_elevation_deg", e0, 10.0, 90.0)?;
        check_range("train_light_elevation_deg", e1, e0, 90.0)?;
        let [n0, n1] = self.train_noise_sigma;
        check_range("train_noise_sigma", n0, 0.0, 0.5)?;
        check_range("train_noise_sigma", n1, n0, 0.5)?;
        check_int_range("check_objects", self.check_objects as u64, 1, 10_000)?;
        check_int_range("negatives_per_view", self.negatives_per_view as u64, 1, 1_000)?;
        // Positive: the 459 features are strongly correlated (neighbouring patches share
        // pixels), and a ridge keeps the Newton system well conditioned.
        check_range("ridge", self.ridge, 1e-9, 1e3)?;
        check_int_range("max_iterations", self.max_iterations as u64, 1, 100)?;
        check_range("grid_half_width_m", self.grid_half_width_m, 0.005, 1.0)?;
        check_range("grid_top_m", self.grid_top_m, 0.005, 1.0)?;
        check_range("grid_step_mm", self.grid_step_mm, 0.25, 50.0)?;
        check_range("top_margin_mm", self.top_margin_mm, 0.0, 30.0)?;
        let cells = (2.0 * self.grid_half_width_m * 1e3 / self.grid_step_mm).powi(2) * self.grid_top_m * 1e3
            / self.grid_step_mm;
        if cells > 4e6 {
            return Err(ParamError::new(
                "grid_step_mm",
                format!("the grid would have {cells:.0} cells, more than 4e6: use a coarser step"),
            ));
        }
        Ok(())
    }
}
