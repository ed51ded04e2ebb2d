//! When the lift test's outcome is already decided (docs/physics.md, "Ending the hold early").
//!
//! A lift fails as soon as a contact has slid faster than `hand.max_sliding_speed`: the
//! sliding meter keeps the largest windowed speed, which can only grow, so the verdict can no
//! longer change. A lift holds once, well into the hold, the object has been at rest in the
//! grip for a whole window: after the raise the palm stands still and the grip commands are
//! constant, so a grasp in static equilibrium stays in it, and the only change left is the
//! solver's creep, bounded here by the largest drift and turn that still count as rest,
//! extrapolated to the end of the hold. Both rules are checked against the full hold (`tests/lift_early_exit.rs`).

use std::collections::VecDeque;

use rapier3d::math::{Pose, Vector};

/// Steps the object must have been at rest before the hold may end early (50 ms at 2 ms).
pub const REST_WINDOW: usize = 25;

/// Largest drift of the object in the grip over [`REST_WINDOW`] that still counts as rest (m):
/// a tenth of a millimetre in 50 ms, 2 mm/s, against the 20 mm/s of a slide.
pub const REST_SHIFT: f64 = 1e-4;

/// Largest turn of the object in the grip over [`REST_WINDOW`] that still counts as rest (rad):
/// 0.2°, a two-finger grasp still swinging about its contact axis turns far more.
pub const REST_TURN: f64 = 0.2 * std::f64::consts::PI / 180.0;

/// The object's recent poses relative to the palm (which only translates during the lift).
#[derive(Debug, Clone, Default)]
pub struct RestDetector {
    history: VecDeque<(Vector, Pose)>,
}

impl RestDetector {
    /// Records the object's pose and the palm's position after a step.
    pub fn record(&mut self, object: Pose, palm: Vector) {
        self.history.push_back((palm, object));
        if self.history.len() > REST_WINDOW + 1 {
            self.history.pop_front();
        }
    }

    /// The object's drift (m) and turn (rad) in the grip over the last [`REST_WINDOW`] steps,
    /// when it was at rest there (drift ≤ [`REST_SHIFT`], turn ≤ [`REST_TURN`]); `None` before
    /// a whole window or while it still moves.
    pub fn drift_at_rest(&self) -> Option<(f64, f64)> {
        if self.history.len() <= REST_WINDOW {
            return None;
        }
        let (&(palm0, pose0), &(palm1, pose1)) = (self.history.front()?, self.history.back()?);
        // Every point of the object moves with the palm at rest: compare its centre and turn.
        let shift = ((pose1.translation - palm1) - (pose0.translation - palm0)).length() as f64;
        let turn = pose1.rotation.angle_between(pose0.rotation) as f64;
        (shift <= REST_SHIFT && turn <= REST_TURN).then_some((shift, turn))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rapier3d::math::Rotation;

    #[test]
    fn rest_is_a_whole_window_of_moving_with_the_palm() {
        let mut rest = RestDetector::default();
        for k in 0..=REST_WINDOW {
            let palm = Vector::new(0.0, 0.0, 0.001 * k as f32);
            assert!(rest.drift_at_rest().is_none());
            rest.record(Pose::from_parts(palm + Vector::new(0.01, 0.0, 0.0), Rotation::IDENTITY), palm);
        }
        assert!(rest.drift_at_rest().is_some_and(|(d, t)| d < 1e-6 && t < 1e-6));
        // Sliding 10 mm/s relative to the palm (0.02 mm per 2 ms step) is not rest.
        let mut sliding = RestDetector::default();
        for k in 0..=REST_WINDOW {
            sliding.record(Pose::from_parts(Vector::new(0.0, 0.0, -2e-5 * k as f32), Rotation::IDENTITY), Vector::ZERO);
        }
        assert!(sliding.drift_at_rest().is_none());
        // Nor is turning 1° over the window.
        let mut turning = RestDetector::default();
        for k in 0..=REST_WINDOW {
            let angle = (1.0f32).to_radians() * k as f32 / REST_WINDOW as f32;
            turning.record(Pose::from_parts(Vector::ZERO, Rotation::from_rotation_z(angle)), Vector::ZERO);
        }
        assert!(turning.drift_at_rest().is_none());
    }
}
