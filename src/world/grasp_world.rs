//! The grasp world: a rapier world with the table, one free object and the hand.
//!
//! The hand is loaded from its URDF with rapier3d-urdf as **one multibody per finger**
//! (reduced coordinates; `build::insert_hand`). The palm is the arm's end, a position-based
//! kinematic body the arm places at (x, y, z, azimuth); each finger's root is a dynamic mount
//! at the palm's pose, held by a stiff fixed joint to the palm. (A kinematic multibody root is
//! re-posed by rapier each step without velocity, so friction would never carry a lifted
//! object; through the joint the mount moves with real velocity. With `hand.pin_mounts` the
//! mounts are pinned, fixed bodies, while the palm is still: `world::mounts`.) One multibody per finger
//! rather than one for the hand, by measurement: rapier assembles a dense mass matrix per
//! multibody and substep, and three of 9 dof (a free mount and 3 joints) cost far less than
//! one of 15 (`haptic --scene scenes/piater2001.toml --episodes 100 --threads 1`: 94.2 ms of
//! physics per episode with one multibody and a dynamic palm, 78.0 ms with one per finger,
//! 74.4 ms with the palm kinematic, 65.8 ms with the tips welded to their distal links).
//! Multibody rather than impulse joints, by measurement (one core, release, dt = 2 ms,
//! 4 solver iterations, this world, before the defaults below): impulse joints step in ~42 µs, this multibody in
//! ~170–180 µs, but with impulse joints the same tests fail — settled link poses 3.4 mm
//! off FK, a sensed contact point 2.2 mm off the face (the chain sags), and the lift test
//! drops an antipodally gripped cube. Reduced coordinates hold the joint angles exactly and
//! solve the motors with the articulated inertia, so the honest choice is the multibody
//! (speed: README, "Physics speed"). rapier's default multibody damping (0.1 N·m·s/rad per
//! angular dof, which with bounded motors caps the joints at 5 rad/s) is removed; the motors
//! damp instead.
//! The hand's links have `gravity_scale` 0: the hand's controller compensates gravity, as
//! the real hand's does, so the 0.12 N touch force is not swamped by the fingers' weight.
//!
//! Every link collides with the object by default (`HandParams::phalanx_object_contacts`;
//! docs/physics.md, "Whole-hand contact"): link contacts are read after every step and
//! logged ([`GraspWorld::link_contacts`]). Each step also applies the fingertips' soft-finger
//! spin friction (`spin_friction`), which rapier's multibody contacts lack.
//!
//! Friction (docs/algorithms.md §4 lift test): the fingertips (and phalanges) have friction
//! μ_sim = `HandParams::fingertip_friction` with `CoefficientCombineRule::Min`, the table
//! 0.5 with `Min`, and the object `OBJECT_FRICTION` (higher than any allowed μ_sim) with the
//! default rule, so the effective fingertip–object friction is exactly μ_sim and the
//! table–object friction exactly 0.5; Coulomb friction (multibodies always use it).

use rapier3d::dynamics::{JointAxis, MotorModel, MultibodyJointHandle, RigidBodyHandle};
use rapier3d::geometry::ColliderHandle;
use rapier3d::math::Pose;
use rapier3d::pipeline::PhysicsWorld;

use super::build::{insert_hand, insert_table_and_object, mount_fingers, physics_world};
use super::motion_steps::{Motion, MotionSteps};
use super::mounts::MountState;
pub use super::palm_pose::{PalmPose, OBJECT_FRICTION};
use crate::hand::kinematics::FingerJoints;
use crate::hand::{FingerId, HandError, HandLink, HandModel, HandParams, LinkContact, SensedContact, NUM_FINGERS};
use crate::object::ObjectSpec;
use crate::params::Guard;
use crate::rng::PreshapeRng;

/// The current pre-shape: grasp centre, contact height and the fingers taking part.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct GraspFrame {
    pub center: [f64; 2],
    pub active: [bool; NUM_FINGERS],
}

/// The physical world of one grasp: table, object and hand, stepped by rapier.
pub struct GraspWorld {
    /// The rapier world (public for inspection, rendering and benchmarks).
    pub physics: PhysicsWorld,
    pub(crate) model: HandModel,
    pub(crate) params: HandParams,
    pub(crate) rng: PreshapeRng,
    pub(super) palm: RigidBodyHandle,
    pub(super) mounts: [RigidBodyHandle; NUM_FINGERS],
    /// Whether the mounts are pinned to the palm now, and why (`world::mounts`).
    pub(super) mount_state: MountState,
    pub(super) object: RigidBodyHandle,
    pub(crate) object_collider: ColliderHandle,
    pub(super) tips: [ColliderHandle; NUM_FINGERS],
    /// Each fingertip patch's twist about its normal since it last stuck (rad; `spin_friction`).
    pub(super) spin_twist: [f64; NUM_FINGERS],
    /// Every other hand collider (palm, phalanges) with the link it belongs to.
    pub(super) link_colliders: Vec<(HandLink, ColliderHandle)>,
    /// The force (N) each of `link_colliders` exerts on the object after the last step, if touching.
    pub(super) link_now: Vec<Option<f64>>,
    /// Every non-fingertip contact with the object so far, one per onset (largest force seen).
    pub(super) link_events: Vec<LinkContact>,
    /// Index into `link_events` of the contact each link collider is in now.
    pub(super) link_event_of: Vec<Option<usize>>,
    /// The last reading each fingertip sensor reported (with its noise), for the controller's motions.
    pub(crate) last_sensed: [Option<SensedContact>; NUM_FINGERS],
    pub(super) link_bodies: [[RigidBodyHandle; 3]; NUM_FINGERS],
    pub(super) joints: [[MultibodyJointHandle; 3]; NUM_FINGERS],
    targets: [FingerJoints; NUM_FINGERS],
    pub(super) palm_pose: PalmPose,
    object_start: [f64; 3],
    object_top: f64,
    pub(crate) grasp: Option<GraspFrame>,
    /// Which parked fingers may sleep (`world::parked`).
    pub(super) parked_may_sleep: [bool; NUM_FINGERS],
    /// The motion the coming steps belong to, and the steps counted by motion so far.
    pub(super) motion: Motion,
    steps: MotionSteps,
}

impl GraspWorld {
    /// Builds the world: the table (top at z = 0), `object` as a free dynamic body, and the
    /// hand of `model` with its palm above the object and all fingers parked. `sensor_rng`
    /// is the stream the fingertip-sensor noise draws from.
    pub fn new(
        object: &ObjectSpec,
        model: &HandModel,
        params: &impl Guard<HandParams>,
        sensor_rng: PreshapeRng,
    ) -> Result<Self, HandError> {
        Self::new_over(object, model, params, sensor_rng, [object.center[0], object.center[1], object.height])
    }

    /// [`GraspWorld::new`] with the parked hand above `over` = (x, y, top): where the arm
    /// believes the grasp centre and the object's top are (the reach cue's estimate, or the
    /// truth), the palm `hand.palm_clearance` above that top.
    pub fn new_over(
        object: &ObjectSpec,
        model: &HandModel,
        params: &impl Guard<HandParams>,
        sensor_rng: PreshapeRng,
        over: [f64; 3],
    ) -> Result<Self, HandError> {
        let params = params.checked().map_err(HandError::Params)?;
        let mass = object.mass();
        if !(object.height > 0.0 && mass.is_finite() && mass > 0.0) {
            return Err(HandError::Object(format!("height {} m and mass {mass} kg must be positive", object.height)));
        }
        let mut physics = physics_world(params);
        let (body, object_collider) = insert_table_and_object(&mut physics, object, mass);
        let object_top = object.height;
        if !over.iter().all(|v| v.is_finite()) {
            return Err(HandError::Object(format!("the hand's start above {over:?} is not finite")));
        }
        let palm_pose = PalmPose { x: over[0], y: over[1], z: over[2] + params.palm_clearance, azimuth: 0.0 };
        let hand = insert_hand(&mut physics, model, params, palm_pose)?;
        mount_fingers(&mut physics, hand.palm, &hand.mounts);
        let object_start = body_translation(&physics, body);
        let mut world = Self {
            physics,
            model: model.clone(),
            params: params.clone(),
            rng: sensor_rng,
            palm: hand.palm,
            mounts: hand.mounts,
            mount_state: MountState::default(),
            object: body,
            object_collider,
            tips: hand.tips,
            spin_twist: [0.0; NUM_FINGERS],
            link_now: vec![None; hand.link_colliders.len()],
            link_event_of: vec![None; hand.link_colliders.len()],
            link_colliders: hand.link_colliders,
            link_events: Vec::new(),
            last_sensed: [None; NUM_FINGERS],
            link_bodies: hand.link_bodies,
            joints: hand.joints,
            targets: [[0.0; 3]; NUM_FINGERS],
            palm_pose,
            object_start,
            object_top,
            grasp: None,
            parked_may_sleep: [false; NUM_FINGERS],
            motion: Motion::Preshape,
            steps: MotionSteps::default(),
        };
        for i in 0..NUM_FINGERS {
            for k in 0..3 {
                world.configure_motor(i, k);
            }
        }
        // Remove rapier's default multibody damping on the finger dofs (see the module doc).
        for i in 0..NUM_FINGERS {
            for k in 0..3 {
                if let Some((mb, id)) = world.physics.multibody_joints.get_mut(world.joints[i][k]) {
                    let dof = mb.link(id).map(|l| l.assembly_id());
                    if let Some(dof) = dof {
                        if dof < mb.damping().len() {
                            mb.damping_mut()[dof] = 0.0;
                        }
                    }
                }
            }
        }
        let parked = world.model.fingers.map(|f| f.parked());
        world.teleport(palm_pose, parked);
        Ok(world)
    }

    fn configure_motor(&mut self, i: FingerId, k: usize) {
        let p = &self.params;
        let (stiff, damp, max) = (p.motor_stiffness as f32, p.motor_damping as f32, p.motor_max_torque as f32);
        if let Some((mb, id)) = self.physics.multibody_joints.get_mut(self.joints[i][k]) {
            if let Some(link) = mb.link_mut(id) {
                link.joint
                    .data
                    .set_motor_model(JointAxis::AngX, MotorModel::ForceBased)
                    .set_motor_position(JointAxis::AngX, 0.0, stiff, damp)
                    .set_motor_max_force(JointAxis::AngX, max);
            }
        }
    }

    /// The hand model.
    pub fn model(&self) -> &HandModel {
        &self.model
    }

    /// The hand parameters.
    pub fn params(&self) -> &HandParams {
        &self.params
    }

    /// Height of the object's top face above the table (m).
    pub fn object_top(&self) -> f64 {
        self.object_top
    }

    /// Where the arm holds the palm now (the commanded pose).
    pub fn palm_pose(&self) -> PalmPose {
        self.palm_pose
    }

    /// The simulated pose of the palm body (the arm's kinematic end: the commanded pose once a step has run).
    pub fn palm_body_pose(&self) -> PalmPose {
        self.physics.bodies.get(self.palm).map_or(self.palm_pose, |b| {
            let p = b.position();
            let (ax, ang) = p.rotation.to_axis_angle();
            let az = if ax.z < 0.0 { -ang } else { ang } as f64;
            PalmPose { x: p.translation.x as f64, y: p.translation.y as f64, z: p.translation.z as f64, azimuth: az }
        })
    }

    /// Number of physics steps taken since the world was built.
    pub fn steps(&self) -> u64 {
        self.steps.total()
    }

    /// The physics steps taken since the world was built, by motion (`world::motion_steps`).
    pub fn motion_steps(&self) -> MotionSteps {
        self.steps
    }

    /// Advances the simulation by one step of `HandParams::dt` and updates the link-contact log.
    pub fn step(&mut self) {
        self.update_mounts();
        let spun = self.apply_spin_friction();
        self.physics.step();
        for (i, _) in spun.iter().enumerate().filter(|(_, &s)| s) {
            if let Some(rb) = self.physics.bodies.get_mut(self.tip_body(i)) {
                rb.reset_torques(false);
            }
        }
        self.steps.count(self.motion);
        self.sense_links();
    }

    /// Commands joint position targets for finger `i` (the motors drive it there, bounded).
    pub fn command(&mut self, i: FingerId, q: FingerJoints) {
        self.command_with_stiffness(i, q, self.params.motor_stiffness);
    }

    /// Commands joint targets with a motor stiffness of its own (N·m/rad): the compliant
    /// pressing of a touching fingertip uses `HandParams::press_stiffness`.
    pub fn command_with_stiffness(&mut self, i: FingerId, q: FingerJoints, stiffness: f64) {
        self.command_with_gains(i, q, stiffness, self.params.motor_damping);
    }

    /// Commands joint targets with motor stiffness (N·m/rad) and damping (N·m·s/rad) of their own.
    pub fn command_with_gains(&mut self, i: FingerId, q: FingerJoints, stiffness: f64, damping: f64) {
        self.targets[i] = q;
        let (stiff, damp) = (stiffness as f32, damping as f32);
        for (h, qk) in self.joints[i].iter().zip(q) {
            if let Some((mb, id)) = self.physics.multibody_joints.get_mut(*h) {
                if let Some(link) = mb.link_mut(id) {
                    link.joint.data.set_motor_position(JointAxis::AngX, qk as f32, stiff, damp);
                }
            }
        }
        // A parked finger may be asleep (`world::parked`); the others never sleep.
        self.physics.wake_up(self.link_bodies[i][2], true);
    }

    /// The commanded joint targets of finger `i`.
    pub fn target(&self, i: FingerId) -> FingerJoints {
        self.targets[i]
    }

    /// The simulated joint angles of finger `i`.
    pub fn joint_angles(&self, i: FingerId) -> FingerJoints {
        let mut q = [0.0; 3];
        for (k, qk) in q.iter_mut().enumerate() {
            if let Some((mb, id)) = self.physics.multibody_joints.get(self.joints[i][k]) {
                if let Some(link) = mb.link(id) {
                    *qk = link.joint().coords()[3] as f64;
                }
            }
        }
        q
    }

    /// The simulated joint velocities of finger `i` (rad/s).
    pub fn joint_velocities(&self, i: FingerId) -> FingerJoints {
        let mut v = [0.0; 3];
        for (k, vk) in v.iter_mut().enumerate() {
            if let Some((mb, id)) = self.physics.multibody_joints.get(self.joints[i][k]) {
                if let Some(link) = mb.link(id) {
                    let dof = link.assembly_id();
                    let g = mb.generalized_velocity();
                    if dof < g.len() {
                        *vk = g[dof] as f64;
                    }
                }
            }
        }
        v
    }

    /// The object's body-frame origin (world, m).
    pub fn object_position(&self) -> [f64; 3] {
        body_translation(&self.physics, self.object)
    }

    /// The object body's pose (world).
    pub fn object_pose(&self) -> Pose {
        self.physics.bodies.get(self.object).map_or(Pose::IDENTITY, |b| *b.position())
    }

    /// Horizontal distance the object has moved since it was placed (m).
    pub fn object_shift(&self) -> f64 {
        let p = self.object_position();
        (p[0] - self.object_start[0]).hypot(p[1] - self.object_start[1])
    }

    /// Moves the palm to `palm` at the end of the next step (position-based kinematic motion).
    pub fn move_palm(&mut self, palm: PalmPose) {
        self.mount_state.palm_moved |= palm != self.palm_pose;
        self.palm_pose = palm;
        if let Some(rb) = self.physics.bodies.get_mut(self.palm) {
            rb.set_next_kinematic_position(palm.pose());
        }
    }

    /// The object's rigid body.
    pub fn object_body(&self) -> RigidBodyHandle {
        self.object
    }

    /// The rigid body of the fingertip of finger `i`.
    pub fn tip_body(&self, i: FingerId) -> RigidBodyHandle {
        self.link_bodies[i][2]
    }

    /// The fingertip collider of finger `i`.
    pub fn tip_collider(&self, i: FingerId) -> ColliderHandle {
        self.tips[i]
    }
}

/// The world translation of a body as f64.
pub(super) fn body_translation(physics: &PhysicsWorld, h: RigidBodyHandle) -> [f64; 3] {
    physics.bodies.get(h).map_or([f64::NAN; 3], |b| {
        let t = b.translation();
        [t.x as f64, t.y as f64, t.z as f64]
    })
}
