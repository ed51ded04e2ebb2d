//! Where the arm holds the palm (`PalmPose`), and the object's contact constants that the
//! world's builder and the world share.

use rapier3d::geometry::Group;
use rapier3d::math::{Pose, Rotation, Vector};

/// Friction coefficient of the objects, above every allowed μ_sim (see `grasp_world`'s module doc).
pub const OBJECT_FRICTION: f64 = 2.0;

/// The collision group of the object (phalanges may filter it out).
pub(super) const OBJECT_GROUP: Group = Group::GROUP_2;

/// The collision group of the hand's links, which never collide with each other.
pub(super) const HAND_GROUP: Group = Group::GROUP_3;

/// Where the arm holds the palm: the palm frame's origin (world, m) and its rotation about z (rad).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PalmPose {
    /// World x of the palm axis (m).
    pub x: f64,
    /// World y of the palm axis (m).
    pub y: f64,
    /// Height of the palm frame (the finger bases) above the table (m).
    pub z: f64,
    /// Rotation of the palm's +x (toward the thumb) from the world +x (rad).
    pub azimuth: f64,
}

impl PalmPose {
    /// A palm-frame point in world coordinates.
    pub fn to_world(&self, p: [f64; 3]) -> [f64; 3] {
        let (s, c) = self.azimuth.sin_cos();
        [self.x + c * p[0] - s * p[1], self.y + s * p[0] + c * p[1], self.z + p[2]]
    }

    /// A world point in palm coordinates.
    pub fn to_palm(&self, w: [f64; 3]) -> [f64; 3] {
        let (s, c) = self.azimuth.sin_cos();
        let (dx, dy) = (w[0] - self.x, w[1] - self.y);
        [c * dx + s * dy, -s * dx + c * dy, w[2] - self.z]
    }

    /// A world direction in palm coordinates.
    pub fn dir_to_palm(&self, v: [f64; 3]) -> [f64; 3] {
        let (s, c) = self.azimuth.sin_cos();
        [c * v[0] + s * v[1], -s * v[0] + c * v[1], v[2]]
    }

    /// A palm-frame direction in world coordinates.
    pub fn dir_to_world(&self, v: [f64; 3]) -> [f64; 3] {
        let (s, c) = self.azimuth.sin_cos();
        [c * v[0] - s * v[1], s * v[0] + c * v[1], v[2]]
    }

    /// The rapier pose.
    pub fn pose(&self) -> Pose {
        Pose::from_parts(
            Vector::new(self.x as f32, self.y as f32, self.z as f32),
            Rotation::from_rotation_z(self.azimuth as f32),
        )
    }
}
