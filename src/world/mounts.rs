//! The fingers' mounts, pinned while the palm is still: every mount when `hand.pin_mounts` is
//! on (off by default; docs/physics.md, "Pinned mounts"), and a parked finger's so that it can
//! sleep (`world::parked`).
//!
//! Each finger is a multibody rooted at a mount body. While the arm moves the palm (the
//! pre-shape's turn and the lift) the mounts are dynamic, held by a stiff fixed joint to the
//! kinematic palm, so the palm's motion reaches the fingers and their contacts as velocity
//! (a 9-dof multibody: the free mount and three joints). While the palm is still, which is
//! the whole search (approaches, probes, squeezes), each mount can be a *fixed* body at the
//! palm's pose instead: the finger becomes a 3-dof multibody, and rapier's dense mass matrix,
//! its factorisation and every constraint's M⁻¹Jᵀ solve shrink from 9 to 3. Every physical
//! check agrees with the dynamic mount (`tests/finger_dynamics.rs`, `tests/pinned_mounts.rs`);
//! it is off by default for a learner result the docs give.
//!
//! The root must be a fixed body, not a kinematic one: rapier 0.36 collects a multibody
//! whose root is non-dynamic once for link 0 when that body is in the island (a kinematic
//! body is) and once more for link 1 (`StagedIslandSolver`'s `link.id == 0 || link.id == 1
//! && !root_is_dynamic`), so a kinematic root integrates its finger twice per step: a one-link
//! arm turns 1.41× as far as its equation of motion says (`tests/rapier_multibody_root.rs`).

use rapier3d::dynamics::RigidBodyType;

use super::GraspWorld;
use crate::hand::{FingerId, NUM_FINGERS};

/// Where the mounts stand: which are pinned, whether the palm moves in the coming step,
/// whether the lift test has released them for good, and each mount's free-root damping
/// while pinned.
#[derive(Debug, Clone, Default)]
pub(super) struct MountState {
    pinned: [bool; NUM_FINGERS],
    pub palm_moved: bool,
    released: bool,
    damping: [[f32; 6]; NUM_FINGERS],
}

impl GraspWorld {
    /// Pins a mount to the palm when the palm did not move for this step and the mount is to
    /// be pinned (every mount with `hand.pin_mounts`, otherwise a parked finger's that may
    /// sleep: `world::parked`), and frees it (before the step that moves the palm) when the
    /// palm moves. Called by [`GraspWorld::step`].
    pub(super) fn update_mounts(&mut self) {
        let still = !self.mount_state.palm_moved;
        self.mount_state.palm_moved = false;
        if !still {
            self.wake_parked_fingers();
        }
        for i in 0..NUM_FINGERS {
            let pin = (self.params.pin_mounts || self.parked_may_sleep[i]) && still && !self.mount_state.released;
            if pin != self.mount_state.pinned[i] {
                if pin {
                    self.pin_mount(i);
                } else {
                    self.free_mount(i);
                }
            }
        }
    }

    /// Frees the mounts for the rest of this world's life: the lift test's squeeze loads each
    /// finger's mount through its fixed joint, and that joint's give must build up with the
    /// grip force (as it does while the mounts are free), not all at once when the palm starts
    /// to rise, which would shift every fingertip on the object within a step.
    pub(super) fn release_mounts(&mut self) {
        self.mount_state.released = true;
        let pinned = self.mount_state.pinned;
        for i in (0..NUM_FINGERS).filter(|&i| pinned[i]) {
            self.free_mount(i);
        }
    }

    /// Finger `i`'s mount a fixed body at the palm's commanded pose; its free root dofs'
    /// damping is kept to be restored by [`GraspWorld::free_mount`].
    fn pin_mount(&mut self, i: FingerId) {
        let pose = self.palm_pose().pose();
        // A free mount's root is the multibody's first 6 dofs.
        if let Some((mb, _)) = self.physics.multibody_joints.get(self.joints[i][0]).filter(|(mb, _)| mb.ndofs() > 6) {
            self.mount_state.damping[i].copy_from_slice(&mb.damping().as_slice()[..6]);
        }
        if let Some(rb) = self.physics.bodies.get_mut(self.mounts[i]) {
            rb.set_body_type(RigidBodyType::Fixed, true);
            rb.set_position(pose, true);
        }
        self.sync_multibody(i);
        self.mount_state.pinned[i] = true;
    }

    /// Finger `i`'s mount a dynamic body again, at rest (the palm was still), with its root
    /// damping as it was before it was pinned.
    fn free_mount(&mut self, i: FingerId) {
        if let Some(rb) = self.physics.bodies.get_mut(self.mounts[i]) {
            rb.set_body_type(RigidBodyType::Dynamic, true);
        }
        self.sync_multibody(i);
        if let Some((mb, _)) = self.physics.multibody_joints.get_mut(self.joints[i][0]) {
            if mb.ndofs() > 6 {
                mb.damping_mut().as_mut_slice()[..6].copy_from_slice(&self.mount_state.damping[i]);
                mb.generalized_velocity_mut().as_mut_slice()[..6].fill(0.0);
            }
        }
        self.mount_state.pinned[i] = false;
    }

    /// Each finger's links placed from its root's pose and joint angles at once, as rapier
    /// does at the start of a step (after a teleport, or a mount's change of body type).
    pub(super) fn sync_multibodies(&mut self) {
        for i in 0..NUM_FINGERS {
            self.sync_multibody(i);
        }
    }

    /// [`GraspWorld::sync_multibodies`] for finger `i` alone.
    fn sync_multibody(&mut self, i: FingerId) {
        let GraspWorld { physics, joints, .. } = self;
        if let Some((mb, _)) = physics.multibody_joints.get_mut(joints[i][0]) {
            mb.forward_kinematics(&physics.bodies, true);
            mb.update_rigid_bodies(&mut physics.bodies, false);
        }
    }
}
