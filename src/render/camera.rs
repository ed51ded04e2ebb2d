//! The overhead pinhole camera: world ↔ pixel mappings and image ↔ world angles.
//!
//! The pinhole sits at (0, 0, `camera_height_m`) and looks straight down at
//! the workspace centre. The view is proper (not mirrored): the image column
//! grows with world +x, the image row grows with world −y (up in the image is
//! +y). Pixel coordinates are continuous with the centre of pixel (col, row)
//! at (col, row) — the convention of `crate::draw` — so the principal point is
//! ((W − 1)/2, (H − 1)/2).

use super::params::RenderParams;
use crate::angles::{wrap_0_2pi, wrap_pm_pi};

/// A pinhole camera looking straight down at the table (intrinsics in pixels, extrinsics fixed).
#[derive(Debug, Clone, PartialEq)]
pub struct Camera {
    width: u32,
    height: u32,
    /// Height of the pinhole above the table top (m).
    elevation: f64,
    /// Focal length (px).
    focal: f64,
    /// Principal point (px).
    cx: f64,
    cy: f64,
}

impl Camera {
    /// A camera of `width`×`height` px, `extent_m` of table across the width, `height_m` above the table.
    pub fn new(width: u32, height: u32, extent_m: f64, height_m: f64) -> Self {
        Self {
            width,
            height,
            elevation: height_m,
            focal: width as f64 * height_m / extent_m,
            cx: (width as f64 - 1.0) / 2.0,
            cy: (height as f64 - 1.0) / 2.0,
        }
    }

    /// The camera described by validated render parameters.
    pub fn from_params(p: &RenderParams) -> Self {
        Self::new(p.width, p.height, p.table_extent_m, p.camera_height_m)
    }

    /// Image width (px).
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Image height (px).
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Focal length (px).
    pub fn focal_px(&self) -> f64 {
        self.focal
    }

    /// Height of the pinhole above the table top (m).
    pub fn elevation(&self) -> f64 {
        self.elevation
    }

    /// The world position of the pinhole.
    pub fn position(&self) -> [f64; 3] {
        [0.0, 0.0, self.elevation]
    }

    /// The principal point (px): where the optical axis (world x = y = 0) meets the image.
    pub fn principal_point(&self) -> [f64; 2] {
        [self.cx, self.cy]
    }

    /// Image scale of a horizontal plane at height `z` (px per metre): f / (h_cam − z).
    pub fn pixels_per_metre(&self, z: f64) -> f64 {
        self.focal / (self.elevation - z)
    }

    /// Projects a world point to continuous pixel coordinates (col, row);
    /// `None` if the point is not below the camera.
    pub fn world_to_pixel(&self, p: [f64; 3]) -> Option<[f64; 2]> {
        let depth = self.elevation - p[2];
        if depth.is_nan() || depth <= 0.0 {
            return None;
        }
        let s = self.focal / depth;
        Some([self.cx + s * p[0], self.cy - s * p[1]])
    }

    /// The world x/y seen at pixel coordinates `px` on the horizontal plane at height `z`.
    pub fn pixel_to_world(&self, px: [f64; 2], z: f64) -> [f64; 2] {
        let s = (self.elevation - z) / self.focal;
        [(px[0] - self.cx) * s, -(px[1] - self.cy) * s]
    }

    /// The point of the table top (z = 0) seen at pixel coordinates `px`.
    pub fn pixel_to_table(&self, px: [f64; 2]) -> [f64; 2] {
        self.pixel_to_world(px, 0.0)
    }

    /// Direction of the viewing ray through pixel coordinates `px`, scaled so its z component is −1.
    pub fn ray_direction(&self, px: [f64; 2]) -> [f64; 3] {
        [(px[0] - self.cx) / self.focal, -(px[1] - self.cy) / self.focal, -1.0]
    }

    /// World azimuth (rad in [0, 2π), from +x toward +y) of an image direction given as
    /// atan2(d_row, d_col) in pixel coordinates (row down). The map is θ ↦ −θ: image rows
    /// run along −y, so image angles turn clockwise where azimuths turn counter-clockwise.
    pub fn image_angle_to_azimuth(&self, theta_img: f64) -> f64 {
        wrap_0_2pi(-theta_img)
    }

    /// The image angle atan2(d_row, d_col) in (−π, π] of the world azimuth `azimuth`
    /// (inverse of [`Camera::image_angle_to_azimuth`]).
    pub fn azimuth_to_image_angle(&self, azimuth: f64) -> f64 {
        wrap_pm_pi(-azimuth)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_camera_sees_the_configured_table_extent() {
        let cam = Camera::from_params(&RenderParams::default());
        // Pixel centres 0 and W−1 are one pixel less than the full extent apart; the pixel edges span 0.2 m.
        let left = cam.pixel_to_table([-0.5, 63.5]);
        let right = cam.pixel_to_table([127.5, 63.5]);
        assert!((right[0] - left[0] - 0.2).abs() < 1e-12);
        assert!((cam.pixels_per_metre(0.0) - 640.0).abs() < 1e-9);
    }
}
