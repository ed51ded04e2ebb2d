//! Building the grasp world (`GraspWorld::new`) in steps: the integration parameters, the
//! table and the object, the hand from its URDF as one multibody, and the arm that holds it.
//! The steps run in this order, which fixes every body's and collider's handle (and so the
//! simulation, bit for bit).

use std::path::Path;

use rapier3d::dynamics::CoefficientCombineRule;
use rapier3d::dynamics::{
    FixedJointBuilder, FrictionModel, MultibodyJointHandle, RigidBodyBuilder, RigidBodyHandle, SpringCoefficients,
};
use rapier3d::geometry::{ColliderBuilder, ColliderHandle, Group, InteractionGroups, InteractionTestMode};
use rapier3d::math::Vector;
use rapier3d::pipeline::PhysicsWorld;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot};

use super::palm_pose::{PalmPose, OBJECT_FRICTION, OBJECT_GROUP};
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
    ip.length_unit = 0.01; // centimetre-sized scene: slops and prediction distances scale with it
    ip.num_solver_iterations = params.solver_iterations;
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

/// The hand's handles in the world: the palm body, the fingertip colliders, each finger's
/// (proximal, distal, tip) bodies, its three joints, and every non-fingertip link collider.
pub(super) struct HandHandles {
    pub palm: RigidBodyHandle,
    pub tips: [ColliderHandle; NUM_FINGERS],
    pub link_bodies: [[RigidBodyHandle; 3]; NUM_FINGERS],
    pub joints: [[MultibodyJointHandle; 3]; NUM_FINGERS],
    pub link_colliders: Vec<(HandLink, ColliderHandle)>,
}

/// Loads `model` as one multibody with its palm at `palm_pose` and returns its handles; with
/// `params.phalanx_object_contacts` off, the links other than the fingertips stop colliding
/// with the object.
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
            .friction_combine_rule(CoefficientCombineRule::Min),
        rigid_body_blueprint: RigidBodyBuilder::dynamic().can_sleep(false).gravity_scale(0.0),
        shift: palm_pose.pose(),
        ..UrdfLoaderOptions::default()
    };
    // Capsules written in standard URDF reach rapier as capsules (see `HandModel::physics_robot`).
    let urdf = UrdfRobot::from_robot(&model.physics_robot(), options, Path::new("."));
    let link_pos = |name: &str, urdf: &UrdfRobot| -> Result<usize, HandError> {
        let idx = model.link_index(name);
        urdf.links.iter().position(|l| Some(l.urdf_link_index) == idx).ok_or_else(|| HandError::Model {
            file: model.source.clone(),
            element: format!("<link name=\"{name}\">"),
            reason: "has no rigid body after loading".into(),
        })
    };
    let palm_idx = link_pos(PALM_LINK, &urdf)?;
    let mut finger_link_idx = [[0usize; 4]; NUM_FINGERS];
    for (i, row) in finger_link_idx.iter_mut().enumerate() {
        for (k, name) in finger_links(i).iter().enumerate() {
            row[k] = link_pos(name, &urdf)?;
        }
    }
    let joint_names: Vec<String> =
        urdf.joints.iter().map(|j| model.robot.joints[j.urdf_joint_index].name.clone()).collect();
    let handles = urdf.insert_using_multibody_joints(
        &mut physics.bodies,
        &mut physics.colliders,
        &mut physics.multibody_joints,
        UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
    );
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
            row[k] = pos.and_then(|p| handles.joints[p].joint);
            if row[k].is_none() {
                return Err(missing(format!("<joint name=\"{}\">", names[k])));
            }
        }
    }
    let joints = joints.map(|row| row.map(|h| h.unwrap_or_else(|| unreachable!())));
    let mut tips = Vec::with_capacity(NUM_FINGERS);
    let mut link_bodies = [[handles.links[palm_idx].body; 3]; NUM_FINGERS];
    for i in 0..NUM_FINGERS {
        let tip = &handles.links[finger_link_idx[i][3]];
        tips.push(
            tip.colliders
                .first()
                .map(|c| c.handle)
                .ok_or_else(|| missing(format!("collider of {}", finger_links(i)[3])))?,
        );
        for k in 0..3 {
            link_bodies[i][k] = handles.links[finger_link_idx[i][k + 1]].body;
        }
    }
    let palm = handles.links[palm_idx].body;
    let link_colliders = link_colliders(physics, palm, &link_bodies, params.phalanx_object_contacts);
    Ok(HandHandles { palm, tips: [tips[0], tips[1], tips[2]], link_bodies, joints, link_colliders })
}

/// The arm: a kinematic body at `palm_pose` holding the (dynamic) palm through a fixed joint, so
/// the palm's motion reaches the fingers and contacts as real velocities.
pub(super) fn insert_arm(physics: &mut PhysicsWorld, palm: RigidBodyHandle, palm_pose: PalmPose) -> RigidBodyHandle {
    let arm = physics.insert_body(RigidBodyBuilder::kinematic_position_based().pose(palm_pose.pose()));
    physics.insert_impulse_joint(arm, palm, FixedJointBuilder::new().contacts_enabled(false));
    arm
}

/// Every non-fingertip collider of the hand (palm, proximal and distal links) with its link;
/// without `object_contacts` they stop colliding with the object (a simplification on request:
/// only the fingertips touch it).
fn link_colliders(
    physics: &mut PhysicsWorld,
    palm: RigidBodyHandle,
    link_bodies: &[[RigidBodyHandle; 3]; NUM_FINGERS],
    object_contacts: bool,
) -> Vec<(HandLink, ColliderHandle)> {
    let mut link_colliders = Vec::new();
    let colliders_of = |b: RigidBodyHandle| physics.bodies.get(b).map_or(Vec::new(), |rb| rb.colliders().to_vec());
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
        let phalanx = InteractionGroups::new(Group::GROUP_1, Group::ALL ^ OBJECT_GROUP, InteractionTestMode::And);
        for &(_, c) in &link_colliders {
            if let Some(co) = physics.colliders.get_mut(c) {
                co.set_collision_groups(phalanx);
            }
        }
    }
    link_colliders
}
