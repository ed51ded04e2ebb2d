//! A calibrated pinhole camera at any pose: the oblique views of the reach cue.
//!
//! The camera frame is x right (image column), y down (image row), z forward (optical
//! axis); `rotation` holds those three axes in world coordinates as its rows, so a world
//! point p is at R (p − c) in the camera frame. Pixel coordinates follow the overhead
//! camera's convention: the centre of pixel (col, row) is at (col, row).

use super::camera::Camera;

/// A pinhole camera with intrinsics (px) and a world pose.
#[derive(Debug, Clone, PartialEq)]
pub struct PosedCamera {
    /// Image width (px).
    pub width: u32,
    /// Image height (px).
    pub height: u32,
    /// Focal length (px).
    pub focal: f64,
    /// Principal point (px).
    pub principal: [f64; 2],
    /// Centre of projection (world, m).
    pub position: [f64; 3],
    /// Rows: the camera's right, down and forward axes in world coordinates.
    pub rotation: [[f64; 3]; 3],
}

/// a × b.
pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

/// a · b.
pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// a / |a|.
pub fn normalize(a: [f64; 3]) -> [f64; 3] {
    let n = dot(a, a).sqrt();
    [a[0] / n, a[1] / n, a[2] / n]
}

/// The rotation matrix of the rotation vector `w` (axis × angle, rad; Rodrigues' formula).
pub fn rotation_from_vector(w: [f64; 3]) -> [[f64; 3]; 3] {
    let angle = dot(w, w).sqrt();
    if angle < 1e-15 {
        return [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    }
    let k = [w[0] / angle, w[1] / angle, w[2] / angle];
    let (s, c) = angle.sin_cos();
    let mut r = [[0.0; 3]; 3];
    let skew = [[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]];
    for (i, row) in r.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            let id = if i == j { 1.0 } else { 0.0 };
            *v = id * c + s * skew[i][j] + (1.0 - c) * k[i] * k[j];
        }
    }
    r
}

fn mat_mul(a: &[[f64; 3]; 3], b: &[[f64; 3]; 3]) -> [[f64; 3]; 3] {
    let mut r = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            r[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    r
}

impl PosedCamera {
    /// A camera at `position` looking at `target`, image rows pointing as far down the world
    /// z axis as the view allows (no roll). `position` must not be straight above `target`.
    pub fn look_at(width: u32, height: u32, focal: f64, position: [f64; 3], target: [f64; 3]) -> Self {
        let forward = normalize([target[0] - position[0], target[1] - position[1], target[2] - position[2]]);
        let right = normalize(cross(forward, [0.0, 0.0, 1.0]));
        let down = cross(forward, right);
        Self::with_axes(width, height, focal, position, [right, down, forward])
    }

    fn with_axes(width: u32, height: u32, focal: f64, position: [f64; 3], rotation: [[f64; 3]; 3]) -> Self {
        let principal = [(width as f64 - 1.0) / 2.0, (height as f64 - 1.0) / 2.0];
        Self { width, height, focal, principal, position, rotation }
    }

    /// The overhead camera as a posed camera (the same projection as [`Camera::world_to_pixel`]).
    pub fn overhead(camera: &Camera) -> Self {
        let rotation = [[1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -1.0]];
        Self::with_axes(camera.width(), camera.height(), camera.focal_px(), camera.position(), rotation)
    }

    /// This camera displaced by `shift` (world, m) and turned by the rotation vector `turn`
    /// (camera frame, rad) about its centre: a pose error.
    pub fn perturbed(&self, shift: [f64; 3], turn: [f64; 3]) -> Self {
        let p = self.position;
        let position = [p[0] + shift[0], p[1] + shift[1], p[2] + shift[2]];
        // Rows are camera axes: R' = Rot(turn) R (a turn given in the camera frame).
        let delta = rotation_from_vector(turn);
        Self { position, rotation: mat_mul(&delta, &self.rotation), ..self.clone() }
    }

    /// The point in the camera frame.
    pub fn to_camera(&self, p: [f64; 3]) -> [f64; 3] {
        let d = [p[0] - self.position[0], p[1] - self.position[1], p[2] - self.position[2]];
        self.rotation.map(|axis| dot(axis, d))
    }

    /// Continuous pixel coordinates (col, row) of world point `p`; `None` behind the camera.
    pub fn project(&self, p: [f64; 3]) -> Option<[f64; 2]> {
        let c = self.to_camera(p);
        if c[2].is_nan() || c[2] <= 1e-9 {
            return None;
        }
        Some([self.principal[0] + self.focal * c[0] / c[2], self.principal[1] + self.focal * c[1] / c[2]])
    }

    /// Unit world direction of the viewing ray through pixel coordinates `px`.
    pub fn ray_direction(&self, px: [f64; 2]) -> [f64; 3] {
        let c = [(px[0] - self.principal[0]) / self.focal, (px[1] - self.principal[1]) / self.focal, 1.0];
        let r = &self.rotation;
        normalize([0, 1, 2].map(|k| r[0][k] * c[0] + r[1][k] * c[1] + r[2][k] * c[2]))
    }

    /// Is pixel coordinate `px` inside the image (pixel edges included)?
    pub fn contains(&self, px: [f64; 2]) -> bool {
        px[0] >= -0.5 && px[1] >= -0.5 && px[0] <= self.width as f64 - 0.5 && px[1] <= self.height as f64 - 0.5
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::RenderParams;

    #[test]
    fn overhead_pose_projects_like_the_overhead_camera() {
        let cam = Camera::from_params(&RenderParams::default());
        let posed = PosedCamera::overhead(&cam);
        for p in [[0.0, 0.0, 0.0], [0.031, -0.017, 0.025], [-0.05, 0.04, 0.06]] {
            let (a, b) = (cam.world_to_pixel(p).unwrap(), posed.project(p).unwrap());
            assert!((a[0] - b[0]).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9, "{a:?} {b:?}");
        }
    }

    #[test]
    fn rays_pass_back_through_their_pixels_and_look_at_hits_the_target() {
        let cam = PosedCamera::look_at(128, 96, 384.0, [0.4, -0.2, 0.45], [0.0, 0.0, 0.02]);
        let c = cam.project([0.0, 0.0, 0.02]).unwrap();
        assert!((c[0] - cam.principal[0]).abs() < 1e-9 && (c[1] - cam.principal[1]).abs() < 1e-9);
        let px = [17.25, 80.5];
        let d = cam.ray_direction(px);
        let p = [0, 1, 2].map(|k| cam.position[k] + 0.3 * d[k]);
        let back = cam.project(p).unwrap();
        assert!((back[0] - px[0]).abs() < 1e-9 && (back[1] - px[1]).abs() < 1e-9);
        // A point above the target appears higher in the image (smaller row).
        assert!(cam.project([0.0, 0.0, 0.05]).unwrap()[1] < c[1]);
    }

    #[test]
    fn a_small_turn_moves_the_image_by_focal_times_angle() {
        let cam = PosedCamera::look_at(128, 128, 400.0, [0.5, 0.0, 0.4], [0.0, 0.0, 0.0]);
        let turned = cam.perturbed([0.0; 3], [0.0, 1e-3, 0.0]);
        let (a, b) = (cam.project([0.0; 3]).unwrap(), turned.project([0.0; 3]).unwrap());
        assert!(((a[0] - b[0]).abs() - 0.4).abs() < 1e-3, "{a:?} {b:?}");
    }
}
