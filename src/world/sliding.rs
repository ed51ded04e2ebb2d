//! Sliding at the gripping contacts during the lift test (docs/physics.md, "The lift test").
//!
//! A contact slides when the object's material point under the fingertip and the fingertip's
//! own material point there move apart along the contact's tangent plane. Rolling moves both
//! together (the contact point travels over both surfaces), and so does turning about the
//! normal, so neither counts. Each step the meter anchors both material points at the
//! current contact, and at the next step it measures how far apart the two anchors have
//! moved (tangentially), from the bodies' poses: a displacement, not a velocity, because
//! rapier's multibody link velocities lag the object's by a step (at the lift's 11 m/s²
//! that lag alone reads as 22 mm/s of sliding at a contact that sticks).

use rapier3d::math::{Pose, Vector};

use crate::hand::FingerId;

/// Steps over which the sliding speed is averaged (10 ms at the default 2 ms step): long
/// enough to smooth the solver's step-to-step jitter, short against a slip.
pub const SLIDING_WINDOW: usize = 5;

/// One contact's material points at the last step: in the object's frame and the tip's.
#[derive(Debug, Clone, Copy)]
struct Anchor {
    finger: FingerId,
    on_object: Vector,
    on_tip: Vector,
    normal: Vector,
}

/// Measures the fastest sliding over a run of steps (see the module documentation).
#[derive(Debug, Clone, Default)]
pub struct SlidingMeter {
    anchors: Vec<Anchor>,
    recent: Vec<f64>,
    fastest: f64,
}

/// A contact as the meter reads it after a step: finger, world point and unit normal, and
/// the poses of the object and that finger's tip link.
#[derive(Debug, Clone, Copy)]
pub struct ContactPoses {
    /// The finger.
    pub finger: FingerId,
    /// Contact point (world, m).
    pub point: Vector,
    /// Unit contact normal (world).
    pub normal: Vector,
    /// The object's pose.
    pub object: Pose,
    /// The fingertip link's pose.
    pub tip: Pose,
}

impl SlidingMeter {
    /// Records one step: the tangential separation of last step's anchors of every finger
    /// still in contact, divided by `dt`, joins the moving average; the anchors move to the
    /// current contacts. The first step only sets anchors.
    pub fn record(&mut self, contacts: &[ContactPoses], dt: f64) {
        let mut fastest: f64 = 0.0;
        for c in contacts {
            if let Some(a) = self.anchors.iter().find(|a| a.finger == c.finger) {
                let gap = c.object * a.on_object - c.tip * a.on_tip;
                let n = c.object.rotation * a.normal;
                let tangential = gap - n * gap.dot(n);
                fastest = fastest.max(tangential.length() as f64 / dt);
            }
        }
        if !self.anchors.is_empty() {
            self.recent.push(fastest);
            if self.recent.len() > SLIDING_WINDOW {
                self.recent.remove(0);
            }
            if self.recent.len() == SLIDING_WINDOW {
                let mean = self.recent.iter().sum::<f64>() / SLIDING_WINDOW as f64;
                self.fastest = self.fastest.max(mean);
            }
        }
        self.anchors = contacts
            .iter()
            .map(|c| Anchor {
                finger: c.finger,
                on_object: c.object.inverse_transform_point(c.point),
                on_tip: c.tip.inverse_transform_point(c.point),
                normal: c.object.rotation.inverse() * c.normal,
            })
            .collect();
    }

    /// Whether the windowed sliding speed has reached `limit` (m/s): final, since the
    /// largest windowed speed can only grow.
    pub fn has_reached(&self, limit: f64) -> bool {
        self.fastest >= limit
    }

    /// The fastest sliding so far (m/s), averaged over [`SLIDING_WINDOW`] steps; with fewer
    /// steps, the mean over those recorded.
    pub fn fastest(&self) -> f64 {
        if self.recent.len() < SLIDING_WINDOW && !self.recent.is_empty() {
            return self.recent.iter().sum::<f64>() / self.recent.len() as f64;
        }
        self.fastest
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rapier3d::math::Rotation;

    fn contact(object: Pose, tip: Pose, point: Vector) -> ContactPoses {
        ContactPoses { finger: 0, point, normal: Vector::new(1.0, 0.0, 0.0), object, tip }
    }

    #[test]
    fn moving_together_is_not_sliding_and_a_tangential_slip_is() {
        let dt = 0.002;
        let mut m = SlidingMeter::default();
        let p = Vector::new(0.02, 0.0, 0.0);
        // Both bodies rise 1 mm per step together, the object also turning about the normal.
        for k in 0..10 {
            let lift = Vector::new(0.0, 0.0, 0.001 * k as f32);
            let spin = Rotation::from_axis_angle(Vector::new(1.0, 0.0, 0.0), 0.05 * k as f32);
            let object = Pose::from_parts(lift, spin);
            let tip = Pose::from_parts(lift + p, Rotation::IDENTITY);
            m.record(&[contact(object, tip, p + lift)], dt);
        }
        assert!(m.fastest() < 1e-3, "{}", m.fastest());
        // Now the object drops 0.1 mm per step relative to the tip: 50 mm/s of sliding.
        let mut m = SlidingMeter::default();
        for k in 0..10 {
            let object = Pose::from_parts(Vector::new(0.0, 0.0, -0.0001 * k as f32), Rotation::IDENTITY);
            let tip = Pose::from_parts(p, Rotation::IDENTITY);
            m.record(&[contact(object, tip, p)], dt);
        }
        assert!((m.fastest() - 0.05).abs() < 1e-3, "{}", m.fastest());
    }
}
