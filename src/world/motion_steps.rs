//! World steps counted by the motion that took them: where a grasp's simulation time goes.
//!
//! Every motion is simulated (docs/physics.md, "Motion through the simulation"), so a grasp's
//! cost is its number of world steps times the cost of a step. The counts are deterministic
//! (the same seed gives the same counts, whatever the threads), unlike wall-clock timings, so
//! they are written to every episode record and summed by the run summary.

use serde::{Deserialize, Serialize};

/// The motion a world step belongs to.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Motion {
    /// The pre-shape: the palm's turn, the fingers' unfolding and the motors' settling.
    #[default]
    Preshape,
    /// A guarded approach: each finger's first, the one that ends a probe whose tangential
    /// move did not touch, and the controller's re-approaches after a lost contact.
    Approach,
    /// A probe's retract and tangential move (its approach counts as [`Motion::Approach`]).
    Probe,
    /// The lift test: squeeze, raise and hold.
    Lift,
}

/// World steps of one grasp by motion.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct MotionSteps {
    /// Steps of the pre-shape.
    pub preshape: u64,
    /// Steps of the guarded approaches.
    pub approach: u64,
    /// Steps of the probes' retracts and tangential moves.
    pub probe: u64,
    /// Steps of the lift test.
    pub lift: u64,
}

impl MotionSteps {
    /// Counts one step of `motion`.
    pub fn count(&mut self, motion: Motion) {
        match motion {
            Motion::Preshape => self.preshape += 1,
            Motion::Approach => self.approach += 1,
            Motion::Probe => self.probe += 1,
            Motion::Lift => self.lift += 1,
        }
    }

    /// All steps.
    pub fn total(&self) -> u64 {
        self.preshape + self.approach + self.probe + self.lift
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_motion_counts_in_its_own_field() {
        let mut s = MotionSteps::default();
        for (m, n) in [(Motion::Preshape, 3), (Motion::Approach, 5), (Motion::Probe, 7), (Motion::Lift, 11)] {
            for _ in 0..n {
                s.count(m);
            }
        }
        assert_eq!((s.preshape, s.approach, s.probe, s.lift), (3, 5, 7, 11));
        assert_eq!(s.total(), 26);
    }
}
