//! The hand's initial state: the palm placed and every finger's joints set at once, at rest.
//! Only the world's construction does this; every later motion is simulated.

use super::{GraspWorld, PalmPose};
use crate::hand::kinematics::FingerJoints;
use crate::hand::{FingerId, NUM_FINGERS};

impl GraspWorld {
    /// Places the palm and sets every finger's joints at once (zero velocities), with the
    /// motor targets equal to the new joints: the hand's initial state when the world is built
    /// (parked, above the object). Every later motion is simulated (`physical_hand`).
    pub(super) fn teleport(&mut self, palm: PalmPose, q: [FingerJoints; NUM_FINGERS]) {
        self.palm_pose = palm;
        if let Some(rb) = self.physics.bodies.get_mut(self.palm) {
            rb.set_position(palm.pose(), true);
            rb.set_next_kinematic_position(palm.pose());
        }
        for body in self.mounts {
            if let Some(rb) = self.physics.bodies.get_mut(body) {
                rb.set_position(palm.pose(), true);
            }
        }
        for (i, qi) in q.iter().enumerate() {
            self.set_joints(i, *qi);
        }
        // The whole hand comes to rest at its new pose.
        for i in 0..NUM_FINGERS {
            if let Some((mb, _)) = self.physics.multibody_joints.get_mut(self.joints[i][0]) {
                mb.generalized_velocity_mut().fill(0.0);
            }
        }
        self.sync_multibodies();
        for (i, qi) in q.iter().enumerate() {
            self.command(i, *qi);
        }
    }

    fn set_joints(&mut self, i: FingerId, q: FingerJoints) {
        for (k, qk) in q.iter().enumerate() {
            if let Some((mb, id)) = self.physics.multibody_joints.get_mut(self.joints[i][k]) {
                let Some(link) = mb.link_mut(id) else { continue };
                let cur = link.joint.coords()[3];
                link.joint.apply_displacement(&[*qk as f32 - cur]);
                let dof = link.assembly_id();
                let mut v = mb.generalized_velocity_mut();
                if dof < v.len() {
                    v[dof] = 0.0;
                }
            }
        }
    }
}
