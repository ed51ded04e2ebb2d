//! The object as the tracer sees it: the physics' own parry shape at its world
//! pose, with a bounding cylinder that lets most rays skip the exact test.
//!
//! Rays are intersected in closed form with the shape's data (see
//! [`super::intersect`]); [`TracedObject::with_parry_casts`] uses parry's
//! `RayCast::cast_ray_and_get_normal` instead (the reference the closed forms
//! are tested against, and the path for any other shape type).

use rapier3d::math::{Pose, Vector};
use rapier3d::parry::query::Ray;
use rapier3d::parry::shape::SharedShape;

use super::intersect::{ray_cylinder, ray_polytope, Plane};
use crate::object::exact_hull::face_planes;
use crate::object::ObjectSpec;

/// How far parry casts start behind the requested origin (m).
const PARRY_BACKOFF: f32 = 0.25;

/// How rays meet the shape.
#[derive(Clone)]
enum Geometry {
    /// World-frame face planes of a `ConvexPolyhedron`.
    Polytope(Vec<Plane>),
    /// A parry `Cylinder` (axis: its local y) at the shape pose.
    Cylinder { half_height: f32, radius: f32 },
    /// parry's own ray cast (GJK for these shapes).
    Parry,
}

/// An object prepared once per image: composed pose, bounds, intersection data and albedo.
#[derive(Clone)]
pub struct TracedObject {
    shape: SharedShape,
    /// World pose of the parry shape (`body_pose() * local pose`).
    pose: Pose,
    geometry: Geometry,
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
    /// Prepares `object` (its `local_shape()` placed at `body_pose()`) for closed-form casts.
    pub fn new(object: &ObjectSpec) -> Self {
        let mut t = Self::with_parry_casts(object);
        if let Some(faces) = face_planes(t.shape.as_ref()) {
            let planes = faces
                .into_iter()
                .map(|(normal, vertex)| {
                    let n = t.pose.rotation * normal;
                    let p = t.pose * vertex;
                    [n.x, n.y, n.z, n.dot(p)]
                })
                .collect();
            t.geometry = Geometry::Polytope(planes);
        } else if let Some(c) = t.shape.as_cylinder() {
            t.geometry = Geometry::Cylinder { half_height: c.half_height, radius: c.radius };
        }
        t
    }

    /// Prepares `object` so that every ray is cast by parry's `cast_ray_and_get_normal`.
    pub fn with_parry_casts(object: &ObjectSpec) -> Self {
        let (shape, local) = object.local_shape();
        let pose = object.body_pose() * local;
        let r = (object.circumradius() * (1.0 + 1e-4) + 1e-5) as f32;
        Self {
            shape,
            pose,
            geometry: Geometry::Parry,
            center: [object.center[0] as f32, object.center[1] as f32],
            radius2: r * r,
            top: (object.height + 1e-5) as f32,
            albedo: object.albedo as f32,
        }
    }

    /// Conservative test: can the ray `origin + t·dir` (t ≥ 0, dir.z ≠ 0) meet the bounding
    /// cylinder? Returns the ray parameter where it enters the cylinder's height slab.
    #[inline]
    fn may_hit(&self, origin: [f32; 3], dir: [f32; 3]) -> Option<f32> {
        let (ta, tb) = ((self.top - origin[2]) / dir[2], -origin[2] / dir[2]);
        let (t0, t1) = (ta.min(tb).max(0.0), ta.max(tb));
        if t1 < t0 {
            return None;
        }
        // Closest point to the axis on the x/y segment between the slab entry and exit.
        let a = [origin[0] + t0 * dir[0] - self.center[0], origin[1] + t0 * dir[1] - self.center[1]];
        let s = [(t1 - t0) * dir[0], (t1 - t0) * dir[1]];
        let ss = s[0] * s[0] + s[1] * s[1];
        let u = if ss > 0.0 { (-(a[0] * s[0] + a[1] * s[1]) / ss).clamp(0.0, 1.0) } else { 0.0 };
        let (qx, qy) = (a[0] + u * s[0], a[1] + u * s[1]);
        (qx * qx + qy * qy <= self.radius2).then_some(t0)
    }

    /// The first hit of the ray (unit `dir`) within `max_distance`.
    #[inline]
    pub fn cast(&self, origin: [f32; 3], dir: [f32; 3], max_distance: f32) -> Option<Hit> {
        // Start the exact test where the ray enters the bounding slab (better conditioned
        // than from a pinhole half a metre away; the hit is the same).
        let t0 = self.may_hit(origin, dir)?;
        let o = [origin[0] + t0 * dir[0], origin[1] + t0 * dir[1], origin[2] + t0 * dir[2]];
        self.intersect(o, dir, max_distance - t0).map(|h| Hit { distance: t0 + h.distance, ..h })
    }

    /// The exact first hit of the ray (unit `dir`) within `max_distance`, without the bounding test.
    #[inline]
    pub fn intersect(&self, o: [f32; 3], dir: [f32; 3], max_t: f32) -> Option<Hit> {
        let (t, normal) = match &self.geometry {
            Geometry::Polytope(planes) => {
                let (t, face) = ray_polytope(planes, o, dir, max_t)?;
                let n = face.map_or([-dir[0], -dir[1], -dir[2]], |f| [planes[f][0], planes[f][1], planes[f][2]]);
                (t, n)
            }
            Geometry::Cylinder { half_height, radius } => {
                let lo = self.pose.inverse_transform_point(Vector::from_array(o));
                let ld = self.pose.rotation.inverse() * Vector::from_array(dir);
                let (t, n) = ray_cylinder(*half_height, *radius, lo.to_array(), ld.to_array(), max_t)?;
                (t, (self.pose.rotation * Vector::from_array(n)).to_array())
            }
            Geometry::Parry => {
                // GJK converges poorly when the ray starts within ~10 µm of the surface
                // (as shadow-free camera rays do, entering at the bounding top): back off first.
                let (o, d) = (Vector::from_array(o), Vector::from_array(dir));
                let ray = Ray::new(o - d * PARRY_BACKOFF, d);
                let h = self.shape.cast_ray_and_get_normal(&self.pose, &ray, max_t + PARRY_BACKOFF, true)?;
                ((h.time_of_impact - PARRY_BACKOFF).max(0.0), h.normal.to_array())
            }
        };
        Some(Hit { distance: t, normal })
    }

    /// The bounding cylinder: centre x/y, radius and top height (m); its bottom is the table.
    pub fn bounding_cylinder(&self) -> ([f32; 2], f32, f32) {
        (self.center, self.radius2.sqrt(), self.top)
    }

    /// Does the object block the ray `origin + t·dir` (t ≥ 0)? Used for shadow rays.
    #[inline]
    pub fn occludes(&self, origin: [f32; 3], dir: [f32; 3]) -> bool {
        self.cast(origin, dir, 1.0e3).is_some()
    }
}
