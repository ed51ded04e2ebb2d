//! The object as the tracer sees it: the physics' own parry shape at its world
//! pose, with a bounding cylinder that lets most rays skip the exact cast.

use rapier3d::math::{Pose, Vector};
use rapier3d::parry::query::Ray;
use rapier3d::parry::shape::SharedShape;

use crate::world::ObjectSpec;

/// An object prepared once per image: composed pose, bounds and albedo.
#[derive(Clone)]
pub struct TracedObject {
    shape: SharedShape,
    /// World pose of the parry shape (`body_pose() * local pose`).
    pose: Pose,
    /// Bounding cylinder: centre x/y, squared radius, top height (the bottom is the table).
    center: [f32; 2],
    radius2: f32,
    top: f32,
    /// Diffuse reflectance.
    pub albedo: f32,
}

/// An exact ray hit on the object.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hit {
    /// Distance along the unit ray direction (m).
    pub distance: f32,
    /// Outward unit surface normal (world).
    pub normal: [f32; 3],
}

impl TracedObject {
    /// Prepares `object` for tracing (its `local_shape()` placed at `body_pose()`).
    pub fn new(object: &ObjectSpec) -> Self {
        let (shape, local) = object.local_shape();
        let pose = object.body_pose() * local;
        let r = (object.circumradius() * (1.0 + 1e-4) + 1e-5) as f32;
        Self {
            shape,
            pose,
            center: [object.center[0] as f32, object.center[1] as f32],
            radius2: r * r,
            top: (object.height + 1e-5) as f32,
            albedo: object.albedo as f32,
        }
    }

    /// Conservative test: can the ray `origin + t·dir` (t ≥ 0, dir.z ≠ 0) meet the bounding cylinder?
    #[inline]
    pub fn may_hit(&self, origin: [f32; 3], dir: [f32; 3]) -> bool {
        let (ta, tb) = ((self.top - origin[2]) / dir[2], -origin[2] / dir[2]);
        let (t0, t1) = (ta.min(tb).max(0.0), ta.max(tb));
        if t1 < t0 {
            return false;
        }
        // Closest point to the axis on the x/y segment between the slab entry and exit.
        let a = [origin[0] + t0 * dir[0] - self.center[0], origin[1] + t0 * dir[1] - self.center[1]];
        let s = [(t1 - t0) * dir[0], (t1 - t0) * dir[1]];
        let ss = s[0] * s[0] + s[1] * s[1];
        let u = if ss > 0.0 { (-(a[0] * s[0] + a[1] * s[1]) / ss).clamp(0.0, 1.0) } else { 0.0 };
        let (qx, qy) = (a[0] + u * s[0], a[1] + u * s[1]);
        qx * qx + qy * qy <= self.radius2
    }

    /// The first hit of the ray (unit `dir`) within `max_distance`, by parry's exact ray cast.
    #[inline]
    pub fn cast(&self, origin: [f32; 3], dir: [f32; 3], max_distance: f32) -> Option<Hit> {
        if !self.may_hit(origin, dir) {
            return None;
        }
        let ray = Ray::new(Vector::from_array(origin), Vector::from_array(dir));
        self.shape
            .cast_ray_and_get_normal(&self.pose, &ray, max_distance, true)
            .map(|h| Hit { distance: h.time_of_impact, normal: h.normal.to_array() })
    }

    /// Does the object block the ray `origin + t·dir` (t ≥ 0)? Used for shadow rays.
    #[inline]
    pub fn occludes(&self, origin: [f32; 3], dir: [f32; 3]) -> bool {
        if !self.may_hit(origin, dir) {
            return false;
        }
        let ray = Ray::new(Vector::from_array(origin), Vector::from_array(dir));
        self.shape.intersects_ray(&self.pose, &ray, 1.0e3)
    }
}
