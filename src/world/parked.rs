//! Parked fingers at rest are left to rapier's sleeping (`hand.sleep_parked_fingers`, on by
//! default).
//!
//! A two-finger grasp parks the third finger for its whole search: its target never
//! changes, and the palm it hangs from is still from the end of the pre-shape's turn to the
//! start of the lift. Yet each step would assemble and factor its multibody's mass matrix and
//! solve its motors as for a moving finger: a third of the hand's multibody work. So once the
//! pre-shape has ended, a parked finger's mount is pinned to the palm (a fixed body at the
//! palm's pose, as `hand.pin_mounts` does for every finger: `world::mounts`) and its links may
//! fall asleep when still. Pinning is what lets them: rapier 0.36 puts kinematic bodies in
//! its islands, so through the palm a free mount would share the island of the object, which
//! never sleeps; a fixed root is in no island, and the finger's links become one of their own.
//! While it sleeps rapier skips it. What wakes it:
//! - the palm about to move (the lift, or another pre-shape): [`GraspWorld::wake_parked_fingers`],
//!   called before the step that moves it and at the start of every pre-shape, wakes the
//!   finger and keeps it awake; `GraspWorld::update_mounts` then frees its mount;
//! - a command to the finger ([`GraspWorld::command_with_gains`] wakes it);
//! - a contact with an awake body (the object pushed into it), by rapier's island rules.
//!
//! "Still" is every point of every link moving slower than [`PARKED_SLEEP_SPEED`] for
//! [`PARKED_SLEEP_TIME`], far below any motion of the grasp; asleep, the finger keeps its pose
//! exactly. The active fingers and the object never sleep (`can_sleep(false)`). The grasps
//! are the same bit for bit with and without the sleep (`tests/parked_fingers.rs`): the
//! parked finger touches nothing, and it shares no island with what does.

use rapier3d::dynamics::RigidBodyHandle;

use super::GraspWorld;
use crate::hand::{FingerId, NUM_FINGERS};

/// Largest speed (m/s) of any point of a parked finger's links that counts as still: 1 mm/s,
/// a fiftieth of the guarded approach's speed.
pub const PARKED_SLEEP_SPEED: f32 = 1e-3;

/// Largest angular speed (rad/s) that counts as still for a link without a collider: rapier
/// then checks the angular speed itself, where for a link with colliders its point-drift test
/// (the speed above, at the link's farthest point) covers rotation too. 1 mm/s at 50 mm.
pub const PARKED_SLEEP_TURN: f32 = 0.02;

/// How long (s) a parked finger must stay still before it sleeps.
pub const PARKED_SLEEP_TIME: f32 = 0.02;

impl GraspWorld {
    /// Lets each finger that `active` leaves out fall asleep once it is still (the end of a
    /// pre-shape: the palm is still and the parked finger's target will not change).
    pub(super) fn let_parked_fingers_sleep(&mut self, active: &[bool; NUM_FINGERS]) {
        if !self.params.sleep_parked_fingers {
            return;
        }
        // rapier scales the threshold by the world's length unit and lets a body sleep while
        // its farthest point moves less than twice the scaled threshold per unit of time.
        let threshold = PARKED_SLEEP_SPEED / (2.0 * self.physics.integration_parameters.length_unit);
        for i in (0..NUM_FINGERS).filter(|&i| !active[i]) {
            for h in self.finger_bodies(i) {
                if let Some(rb) = self.physics.bodies.get_mut(h) {
                    let a = rb.activation_mut();
                    a.normalized_linear_threshold = threshold;
                    a.angular_threshold = PARKED_SLEEP_TURN;
                    a.time_until_sleep = PARKED_SLEEP_TIME;
                    a.time_since_can_sleep = 0.0;
                }
            }
            self.parked_may_sleep[i] = true;
        }
    }

    /// Wakes every finger that was allowed to sleep and keeps it awake from now on: called
    /// before a step that moves the palm, whose motion the parked fingers must follow (their
    /// mounts are then freed by `GraspWorld::update_mounts`), and when a pre-shape begins.
    pub(super) fn wake_parked_fingers(&mut self) {
        let may_sleep = self.parked_may_sleep;
        for i in (0..NUM_FINGERS).filter(|&i| may_sleep[i]) {
            for h in self.finger_bodies(i) {
                if let Some(rb) = self.physics.bodies.get_mut(h) {
                    let a = rb.activation_mut();
                    a.normalized_linear_threshold = -1.0;
                    a.angular_threshold = -1.0;
                }
            }
            // The mount is still fixed here (a fixed body cannot be woken): wake a link.
            self.physics.wake_up(self.link_bodies[i][0], true);
            self.parked_may_sleep[i] = false;
        }
    }

    /// Whether finger `i` is asleep: every link of its multibody sleeping (its mount is then
    /// a fixed body, which rapier does not count as sleeping).
    pub fn finger_is_asleep(&self, i: FingerId) -> bool {
        let bodies = self.finger_bodies(i);
        let asleep =
            |h: &RigidBodyHandle| self.physics.bodies.get(*h).is_some_and(|rb| rb.is_fixed() || rb.is_sleeping());
        !bodies.is_empty() && bodies.iter().all(asleep)
    }

    /// The rigid bodies of finger `i`'s multibody: its mount (the root) and its links.
    fn finger_bodies(&self, i: FingerId) -> Vec<RigidBodyHandle> {
        let finger = self.physics.multibody_joints.get(self.joints[i][0]);
        finger.map_or_else(Vec::new, |(mb, _)| mb.links().map(|l| l.rigid_body_handle()).collect())
    }
}
