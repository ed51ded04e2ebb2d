//! Geometric queries in the world: where the finger links and tips are, and of a fingertip
//! sphere against the object: clearance, penetration, time of impact along a line, and a
//! point's distance from the surface (parry).

use rapier3d::math::Pose;
use rapier3d::parry::query;
use rapier3d::parry::shape::Ball;

use super::grasp_world::{body_translation, GraspWorld};
use super::physical_hand::{add, v3};
use crate::hand::FingerId;

impl GraspWorld {
    /// World positions of the simulated bodies of finger `i`: proximal-link origin (joints 1–2),
    /// distal-link origin (joint 3) and fingertip centre.
    pub fn link_origins(&self, i: FingerId) -> [[f64; 3]; 3] {
        let [proximal, distal, _] = self.link_bodies[i];
        [body_translation(&self.physics, proximal), body_translation(&self.physics, distal), self.tip_position(i)]
    }

    /// World position of the fingertip centre of finger `i` (simulated). The fingertip is
    /// welded to the distal link: its centre is its collider's place on that body, from the
    /// body's pose (current even before a step has synced the colliders).
    pub fn tip_position(&self, i: FingerId) -> [f64; 3] {
        match (self.physics.bodies.get(self.link_bodies[i][2]), self.physics.colliders.get(self.tips[i])) {
            (Some(b), Some(c)) => {
                let t = (*b.position() * c.position_wrt_parent().copied().unwrap_or(Pose::IDENTITY)).translation;
                [t.x as f64, t.y as f64, t.z as f64]
            }
            _ => [f64::NAN; 3],
        }
    }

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
