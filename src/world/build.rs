//! Building the grasp world (`GraspWorld::new`) in steps: the integration parameters, the
//! table and the object, the hand from its URDF as one multibody per finger, and the arm
//! that holds the palm and the fingers' mounts.
//! The steps run in this order, which fixes every body's and collider's handle (and so the
//! simulation, bit for bit).

use std::path::Path;

use rapier3d::dynamics::CoefficientCombineRule;
use rapier3d::dynamics::{
    FixedJointBuilder, FrictionModel, MultibodyJointHandle, RigidBodyBuilder, RigidBodyHandle, RigidBodyType,
    SpringCoefficients,
};
use rapier3d::dynamics::{MassProperties, RigidBody};
use rapier3d::geometry::{ColliderBuilder, ColliderHandle, ColliderSet, Group, InteractionGroups, InteractionTestMode};
use rapier3d::math::Vector;
use rapier3d::pipeline::PhysicsWorld;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfRobot};

use super::palm_pose::{PalmPose, HAND_GROUP, OBJECT_FRICTION, OBJECT_GROUP};
use super::table::table_collider;
use crate::hand::model::{finger_joints, finger_links, PALM_LINK};
use crate::hand::{HandError, HandLink, HandModel, HandParams, NUM_FINGERS};
use crate::object::ObjectSpec;

/// An empty world with gravity and the solver settings of `params` (docs/physics.md, "The world").
pub(super) fn physics_world(params: &HandParams) -> PhysicsWorld {
    let mut physics = PhysicsWorld::new();
    physics.gravity = Vector::new(0.0, 0.0, -9.81);
    let ip = &mut physics.integration_parameters;
    ip.dt = params.dt as f32;
    // The search's substeps; the lift test switches to `solver_iterations` while it grips.
    ip.num_solver_iterations = params.search_solver_iterations;
    ip.length_unit = 0.01; // centimetre-sized scene: slops and prediction distances scale with it
    ip.num_internal_pgs_iterations = params.internal_pgs_iterations;
    ip.contact_recycling = false; // sensors read fresh manifolds every step
                                  // Stiff contacts (see `HandParams::contact_frequency` and the module doc).
    let zeta = params.contact_damping_ratio as f32;
    ip.contact_softness = SpringCoefficients::new(params.contact_frequency as f32, zeta);
    ip.static_contact_softness = SpringCoefficients::new(params.static_contact_frequency as f32, zeta);
    ip.friction_model = FrictionModel::Coulomb;
    physics
}

/// Inserts the table and `object` (a dynamic body of mass `mass`): the object's body and collider.
pub(super) fn insert_table_and_object(
    physics: &mut PhysicsWorld,
    object: &ObjectSpec,
    mass: f64,
) -> (RigidBodyHandle, ColliderHandle) {
    physics.insert_collider(table_collider(), None);
    let body = physics.insert_body(RigidBodyBuilder::dynamic().pose(object.body_pose()).can_sleep(false));
    let (shape, local) = object.local_shape();
    let object_collider = physics.insert_collider(
        ColliderBuilder::new(shape)
            .position(local)
            .mass(mass as f32)
            .friction(OBJECT_FRICTION as f32)
            .collision_groups(InteractionGroups::new(OBJECT_GROUP, Group::ALL, InteractionTestMode::And)),
        Some(body),
    );
    (body, object_collider)
}

/// The hand's handles in the world: the palm body, each finger's mount (the root of its
/// multibody), the fingertip colliders, each finger's (proximal, distal, tip) bodies, its
/// three joints, and every non-fingertip link collider.
pub(super) struct HandHandles {
    pub palm: RigidBodyHandle,
    pub mounts: [RigidBodyHandle; NUM_FINGERS],
    pub tips: [ColliderHandle; NUM_FINGERS],
    pub link_bodies: [[RigidBodyHandle; 3]; NUM_FINGERS],
    pub joints: [[MultibodyJointHandle; 3]; NUM_FINGERS],
    pub link_colliders: Vec<(HandLink, ColliderHandle)>,
}

/// Loads `model` with its palm at `palm_pose` and returns its handles. Each finger is a
/// multibody of its own, rooted at a mount body at the palm's pose (docs/physics.md, "The
/// world"): rapier assembles a dense mass matrix per multibody, so three 9-dof fingers cost
/// far less per substep than one 15-dof hand. The palm is the arm's end (kinematic) and holds
/// the mounts through fixed joints. Each fingertip is welded to its distal link (one body:
/// the fixed tip joint would be one more multibody link to assemble, with no motion). The
/// hand's links never collide with each other (as within one multibody); with
/// `params.phalanx_object_contacts` off, the links other than the fingertips also stop
/// colliding with the object.
pub(super) fn insert_hand(
    physics: &mut PhysicsWorld,
    model: &HandModel,
    params: &HandParams,
    palm_pose: PalmPose,
) -> Result<HandHandles, HandError> {
    let mu = params.fingertip_friction as f32;
    let options = UrdfLoaderOptions {
        collider_blueprint: ColliderBuilder::default()
            .density(0.0)
            .friction(mu)
            .friction_combine_rule(CoefficientCombineRule::Min)
            .collision_groups(hand_groups(true)),
        rigid_body_blueprint: RigidBodyBuilder::dynamic().can_sleep(false).gravity_scale(0.0),
        shift: palm_pose.pose(),
        ..UrdfLoaderOptions::default()
    };
    // Capsules written in standard URDF reach rapier as capsules (see `HandModel::physics_robot`).
    let urdf = UrdfRobot::from_robot(&model.physics_robot(), options, Path::new("."));
    let index = HandIndex::find(model, &urdf)?;
    let joint_names: Vec<String> =
        urdf.joints.iter().map(|j| model.robot.joints[j.urdf_joint_index].name.clone()).collect();
    let inserted = insert_links(physics, urdf, &index, palm_pose);
    let missing = |what: String| HandError::Model {
        file: model.source.clone(),
        element: what,
        reason: "was not created by the URDF loader".into(),
    };
    let mut joints = [[None; 3]; NUM_FINGERS];
    for (i, row) in joints.iter_mut().enumerate() {
        let names = finger_joints(i);
        for k in 0..3 {
            let pos = joint_names.iter().position(|n| *n == names[k]);
            row[k] = pos.and_then(|p| inserted.joints[p]);
            if row[k].is_none() {
                return Err(missing(format!("<joint name=\"{}\">", names[k])));
            }
        }
    }
    let joints = joints.map(|row| row.map(|h| h.unwrap_or_else(|| unreachable!())));
    let body = |l: usize| inserted.bodies[l].ok_or_else(|| missing(format!("body of link {l}")));
    let palm = body(index.palm)?;
    let mut link_bodies = [[palm; 3]; NUM_FINGERS];
    let mut tips = [None; NUM_FINGERS];
    for i in 0..NUM_FINGERS {
        let [_, proximal, distal, _] = index.fingers[i];
        // The tip's body is its distal link's (welded).
        link_bodies[i] = [body(proximal)?, body(distal)?, body(distal)?];
        tips[i] = inserted.tip_colliders[i].first().copied();
    }
    let tips = tips.map(|t| t.ok_or_else(|| missing("a fingertip collider".into())));
    let tips = [tips[0].clone()?, tips[1].clone()?, tips[2].clone()?];
    let link_colliders = link_colliders(physics, palm, &link_bodies, &tips, params.phalanx_object_contacts);
    Ok(HandHandles { palm, mounts: inserted.mounts, tips, link_bodies, joints, link_colliders })
}

/// Where the palm and each finger's (knuckle, proximal, distal, tip) links are in the loaded URDF.
struct HandIndex {
    palm: usize,
    fingers: [[usize; 4]; NUM_FINGERS],
}

impl HandIndex {
    fn find(model: &HandModel, urdf: &UrdfRobot) -> Result<Self, HandError> {
        let link_pos = |name: &str| -> Result<usize, HandError> {
            let idx = model.link_index(name);
            urdf.links.iter().position(|l| Some(l.urdf_link_index) == idx).ok_or_else(|| HandError::Model {
                file: model.source.clone(),
                element: format!("<link name=\"{name}\">"),
                reason: "has no rigid body after loading".into(),
            })
        };
        let mut fingers = [[0usize; 4]; NUM_FINGERS];
        for (i, row) in fingers.iter_mut().enumerate() {
            for (k, name) in finger_links(i).iter().enumerate() {
                row[k] = link_pos(name)?;
            }
        }
        Ok(Self { palm: link_pos(PALM_LINK)?, fingers })
    }

    /// The finger whose link `l` is, if any.
    fn finger_of(&self, l: usize) -> Option<usize> {
        self.fingers.iter().position(|row| row.contains(&l))
    }

    /// Whether link `l` is a fingertip.
    fn is_tip(&self, l: usize) -> bool {
        self.fingers.iter().any(|row| row[3] == l)
    }
}

/// What `insert_links` made: each URDF link's body (`None` for a welded tip), each URDF
/// joint's multibody joint (`None` for a weld), the fingers' mounts and the tips' colliders.
struct InsertedHand {
    bodies: Vec<Option<RigidBodyHandle>>,
    joints: Vec<Option<MultibodyJointHandle>>,
    mounts: [RigidBodyHandle; NUM_FINGERS],
    tip_colliders: [Vec<ColliderHandle>; NUM_FINGERS],
}

/// Inserts the links (the palm kinematic, each tip welded to its distal link), one mount per
/// finger at `palm_pose` and the finger joints, each finger hanging from its mount.
fn insert_links(physics: &mut PhysicsWorld, urdf: UrdfRobot, index: &HandIndex, palm_pose: PalmPose) -> InsertedHand {
    let UrdfRobot { links, joints, .. } = urdf;
    // A body's mass properties as the URDF gives them (an uninserted body has no colliders).
    let no_colliders = ColliderSet::new();
    let urdf_mass = |body: &RigidBody| {
        let mut b = body.clone();
        b.recompute_mass_properties_from_colliders(&no_colliders);
        b.mass_properties().local_mprops
    };
    // Each tip in its distal link's frame, from the fixed tip joint.
    let mut weld = vec![None; links.len()];
    for j in joints.iter().filter(|j| index.is_tip(j.link2)) {
        weld[j.link2] = Some((j.link1, j.joint.local_frame1 * j.joint.local_frame2.inverse()));
    }
    let mut extra: Vec<Option<MassProperties>> = vec![None; links.len()];
    for (l, w) in weld.iter().enumerate() {
        if let Some((distal, frame)) = w {
            extra[*distal] = Some(urdf_mass(&links[l].body).transform_by(frame));
        }
    }
    let palm_mass = urdf_mass(&links[index.palm].body);
    let mut bodies = vec![None; links.len()];
    let mut welded = Vec::new();
    for (l, link) in links.into_iter().enumerate() {
        if weld[l].is_some() {
            welded.push((l, link));
            continue;
        }
        let mut rb = link.body;
        if l == index.palm {
            // The palm is the arm's end: kinematic, moved by the arm, its contacts rigid.
            rb.set_body_type(RigidBodyType::KinematicPositionBased, false);
        }
        if let Some(tip) = extra[l] {
            rb.set_additional_mass_properties(urdf_mass(&rb) + tip, false);
        }
        let body = physics.bodies.insert(rb);
        for co in link.colliders {
            physics.colliders.insert_with_parent(co.collider, body, &mut physics.bodies);
        }
        bodies[l] = Some(body);
    }
    let mut tip_colliders: [Vec<ColliderHandle>; NUM_FINGERS] = Default::default();
    for (l, link) in welded {
        let Some((distal, frame)) = weld[l] else { continue };
        let (Some(body), Some(i)) = (bodies[distal], index.finger_of(l)) else { continue };
        for mut co in link.colliders {
            co.collider.set_position(frame * *co.collider.position());
            tip_colliders[i].push(physics.colliders.insert_with_parent(co.collider, body, &mut physics.bodies));
        }
    }
    // The mounts carry the palm's inertia, as the palm did when it was the hand's root.
    let mounts = [0; NUM_FINGERS].map(|_| {
        physics.insert_body(
            RigidBodyBuilder::dynamic()
                .pose(palm_pose.pose())
                .can_sleep(false)
                .gravity_scale(0.0)
                .additional_mass_properties(palm_mass),
        )
    });
    let joints = joints
        .into_iter()
        .map(|joint| {
            // A joint on the palm starts a finger: it hangs from that finger's mount instead.
            let parent = match index.finger_of(joint.link2) {
                Some(i) if joint.link1 == index.palm => Some(mounts[i]),
                _ => bodies[joint.link1],
            };
            let handle = physics.multibody_joints.insert(parent?, bodies[joint.link2]?, joint.joint, false)?;
            if let Some((mb, _)) = physics.multibody_joints.get_mut(handle) {
                mb.set_self_contacts_enabled(false);
            }
            Some(handle)
        })
        .collect();
    InsertedHand { bodies, joints, mounts, tip_colliders }
}

/// The hand's collision groups: its links never touch each other; with `object` off a link
/// does not touch the object either.
fn hand_groups(object: bool) -> InteractionGroups {
    let filter = if object { Group::ALL ^ HAND_GROUP } else { Group::ALL ^ HAND_GROUP ^ OBJECT_GROUP };
    InteractionGroups::new(HAND_GROUP, filter, InteractionTestMode::And)
}

/// The arm's hold on the fingers: the (kinematic) palm holds each finger's (dynamic) mount
/// through a fixed joint, so the palm's motion reaches the fingers and their contacts as real
/// velocities (a kinematic multibody root would not pass its velocity on: rapier gives it
/// the velocity of its fixed root joint, zero).
pub(super) fn mount_fingers(physics: &mut PhysicsWorld, palm: RigidBodyHandle, mounts: &[RigidBodyHandle]) {
    for &mount in mounts {
        physics.insert_impulse_joint(palm, mount, FixedJointBuilder::new().contacts_enabled(false));
    }
}

/// Every non-fingertip collider of the hand (palm, proximal and distal links) with its link;
/// without `object_contacts` they stop colliding with the object (a simplification on request:
/// only the fingertips touch it).
fn link_colliders(
    physics: &mut PhysicsWorld,
    palm: RigidBodyHandle,
    link_bodies: &[[RigidBodyHandle; 3]; NUM_FINGERS],
    tips: &[ColliderHandle; NUM_FINGERS],
    object_contacts: bool,
) -> Vec<(HandLink, ColliderHandle)> {
    let mut link_colliders = Vec::new();
    let colliders_of = |b: RigidBodyHandle| {
        physics
            .bodies
            .get(b)
            .map_or(Vec::new(), |rb| rb.colliders().iter().copied().filter(|c| !tips.contains(c)).collect())
    };
    for c in colliders_of(palm) {
        link_colliders.push((HandLink::Palm, c));
    }
    for (i, bodies) in link_bodies.iter().enumerate() {
        for c in colliders_of(bodies[0]) {
            link_colliders.push((HandLink::Proximal(i), c));
        }
        for c in colliders_of(bodies[1]) {
            link_colliders.push((HandLink::Distal(i), c));
        }
    }
    if !object_contacts {
        for &(_, c) in &link_colliders {
            if let Some(co) = physics.colliders.get_mut(c) {
                co.set_collision_groups(hand_groups(false));
            }
        }
    }
    link_colliders
}
