//! The reach cameras: the fixed overhead camera and the oblique cameras on the arm, as
//! calibrated (nominal) and as they really stood for one episode (with pose error).

use rand::RngExt;

use super::params::ReachParams;
use crate::render::{Camera, PosedCamera};
use crate::rng::standard_normal;

/// The calibrated cameras of the reach cue; view 0 is the overhead camera.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraRig {
    /// Calibrated poses, overhead first.
    pub nominal: Vec<PosedCamera>,
    /// Std of the oblique cameras' position error (m) and orientation error (rad).
    sigma_position: f64,
    sigma_angle: f64,
}

impl CameraRig {
    /// The rig of `params`: the overhead camera `overhead` and `views − 1` oblique cameras
    /// at equal azimuth steps, all looking at the point `camera_target_height_m` above the
    /// workspace centre, with the overhead camera's image size.
    pub fn new(params: &ReachParams, overhead: &Camera) -> Self {
        let mut nominal = vec![PosedCamera::overhead(overhead)];
        let oblique = params.views.saturating_sub(1).max(1);
        let target = [0.0, 0.0, params.camera_target_height_m];
        let (el, d) = (params.camera_elevation_deg.to_radians(), params.camera_distance_m);
        for k in 0..params.views.saturating_sub(1) {
            let az = params.camera_azimuth_deg.to_radians() + std::f64::consts::TAU * k as f64 / oblique as f64;
            let position =
                [target[0] + d * el.cos() * az.cos(), target[1] + d * el.cos() * az.sin(), target[2] + d * el.sin()];
            nominal.push(PosedCamera::look_at(overhead.width(), overhead.height(), params.focal_px, position, target));
        }
        Self { nominal, sigma_position: params.pose_sigma_mm * 1e-3, sigma_angle: params.pose_sigma_deg.to_radians() }
    }

    /// Number of views (overhead included).
    pub fn len(&self) -> usize {
        self.nominal.len()
    }

    /// Whether the rig has no views (never, for a validated scene).
    pub fn is_empty(&self) -> bool {
        self.nominal.is_empty()
    }

    /// Where the cameras really stood: the overhead camera is fixed and exact; each oblique
    /// camera is off its calibration by a Gaussian shift and turn (Saxena's pose-error model).
    /// Draws six normals per oblique camera, whatever the σ, so streams stay aligned.
    pub fn actual(&self, rng: &mut impl RngExt) -> Vec<PosedCamera> {
        let mut out = vec![self.nominal[0].clone()];
        for cam in &self.nominal[1..] {
            let shift = [0; 3].map(|_| self.sigma_position * standard_normal(rng));
            let turn = [0; 3].map(|_| self.sigma_angle * standard_normal(rng));
            out.push(cam.perturbed(shift, turn));
        }
        out
    }
}
