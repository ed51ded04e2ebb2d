//! Geometric queries of a fingertip sphere against the object in the world: clearance,
//! penetration, time of impact along a line, and a point's distance from the surface (parry).

use rapier3d::math::Pose;
use rapier3d::parry::query;
use rapier3d::parry::shape::Ball;

use super::grasp_world::GraspWorld;
use super::physical_hand::{add, v3};

impl GraspWorld {
    /// Distance (m) a fingertip sphere at `from` can travel along the unit `dir` before it
    /// touches the object, if it touches within `max` (0 when already touching).
    ///
    /// Conservative advancement with exact parry distances (each step moves by the current
    /// clearance, which can never overshoot the surface); converged within 1 µm.
    pub fn tip_time_of_impact(&self, from: [f64; 3], dir: [f64; 3], max: f64) -> Option<f64> {
        let mut s = 0.0;
        for _ in 0..200 {
            let d = self.tip_clearance(add(from, dir, s));
            if d < 1e-6 {
                return Some(s);
            }
            s += d;
            if s > max {
                return None;
            }
        }
        None
    }

    /// Distance (m) from a fingertip sphere centred at `p` to the object (0 when touching or
    /// penetrating; [`Self::tip_penetration`] measures the depth).
    pub fn tip_clearance(&self, p: [f64; 3]) -> f64 {
        let Some(co) = self.physics.colliders.get(self.object_collider) else { return f64::INFINITY };
        let ball = Ball::new(self.model.tip_radius as f32);
        query::distance(&Pose::from_translation(v3(p)), &ball, co.position(), co.shape())
            .map_or(f64::INFINITY, |d| d.distance as f64)
    }

    /// Distance (m) from the world point `p` to the object's surface (inside or out).
    pub fn surface_distance(&self, p: [f64; 3]) -> f64 {
        let Some(co) = self.physics.colliders.get(self.object_collider) else { return f64::INFINITY };
        let proj = co.shape().project_point(co.position(), v3(p), false);
        (proj.point - v3(p)).length() as f64
    }

    /// How deep (m) a fingertip sphere centred at `p` sinks into the object (0 when apart).
    pub fn tip_penetration(&self, p: [f64; 3]) -> f64 {
        let Some(co) = self.physics.colliders.get(self.object_collider) else { return 0.0 };
        let ball = Ball::new(self.model.tip_radius as f32);
        query::contact(&Pose::from_translation(v3(p)), &ball, co.position(), co.shape(), 0.0)
            .ok()
            .flatten()
            .map_or(0.0, |c| (-c.dist as f64).max(0.0))
    }
}
