//! The fingers' mounts, pinned while the palm is still when `hand.pin_mounts` is on (off by
//! default; docs/physics.md, "Pinned mounts").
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
use crate::hand::NUM_FINGERS;

/// Where the mounts stand: pinned or free, whether the palm moves in the coming step, whether
/// the lift test has released them for good, and each mount's free-root damping while pinned.
#[derive(Debug, Clone, Default)]
pub(super) struct MountState {
    pinned: bool,
    pub palm_moved: bool,
    released: bool,
    damping: [[f32; 6]; NUM_FINGERS],
}

impl GraspWorld {
    /// Pins the mounts to the palm when the palm did not move for this step, and frees them
    /// (before the step that moves it) when it does. Called by [`GraspWorld::step`].
    pub(super) fn update_mounts(&mut self) {
        let still = !self.mount_state.palm_moved;
        self.mount_state.palm_moved = false;
        if !self.params.pin_mounts || self.mount_state.released || still == self.mount_state.pinned {
            return;
        }
        if still {
            self.pin_mounts();
        } else {
            self.free_mounts();
        }
    }

    /// Frees the mounts for the rest of this world's life: the lift test's squeeze loads each
    /// finger's mount through its fixed joint, and that joint's give must build up with the
    /// grip force (as it does while the mounts are free), not all at once when the palm starts
    /// to rise, which would shift every fingertip on the object within a step.
    pub(super) fn release_mounts(&mut self) {
        self.mount_state.released = true;
        if self.mount_state.pinned {
            self.free_mounts();
        }
    }

    /// Each mount a fixed body at the palm's commanded pose; its free root dofs' damping is
    /// kept to be restored by [`GraspWorld::free_mounts`].
    fn pin_mounts(&mut self) {
        let pose = self.palm_pose().pose();
        for i in 0..NUM_FINGERS {
            // A free mount's root is the multibody's first 6 dofs.
            if let Some((mb, _)) = self.physics.multibody_joints.get(self.joints[i][0]).filter(|(mb, _)| mb.ndofs() > 6)
            {
                self.mount_state.damping[i].copy_from_slice(&mb.damping().as_slice()[..6]);
            }
            if let Some(rb) = self.physics.bodies.get_mut(self.mounts[i]) {
                rb.set_body_type(RigidBodyType::Fixed, true);
                rb.set_position(pose, true);
            }
        }
        self.sync_multibodies();
        self.mount_state.pinned = true;
    }

    /// Each mount a dynamic body again, at rest (the palm was still), with its root damping
    /// as it was before it was pinned.
    fn free_mounts(&mut self) {
        for i in 0..NUM_FINGERS {
            if let Some(rb) = self.physics.bodies.get_mut(self.mounts[i]) {
                rb.set_body_type(RigidBodyType::Dynamic, true);
            }
        }
        self.sync_multibodies();
        for i in 0..NUM_FINGERS {
            if let Some((mb, _)) = self.physics.multibody_joints.get_mut(self.joints[i][0]) {
                if mb.ndofs() > 6 {
                    mb.damping_mut().as_mut_slice()[..6].copy_from_slice(&self.mount_state.damping[i]);
                    mb.generalized_velocity_mut().as_mut_slice()[..6].fill(0.0);
                }
            }
        }
        self.mount_state.pinned = false;
    }

    /// Each finger's links placed from its root's pose and joint angles at once, as rapier
    /// does at the start of a step (after a teleport, or a mount's change of body type).
    pub(super) fn sync_multibodies(&mut self) {
        let GraspWorld { physics, joints, .. } = self;
        for finger in joints.iter() {
            if let Some((mb, _)) = physics.multibody_joints.get_mut(finger[0]) {
                mb.forward_kinematics(&physics.bodies, true);
                mb.update_rigid_bodies(&mut physics.bodies, false);
            }
        }
    }
}
