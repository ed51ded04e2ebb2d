//! The lift test (docs/physics.md, "The lift test"; docs/lift_friction.md): squeeze the touching
//! fingers with a hybrid force/position grip, raise the palm on the minimum-jerk profile, hold,
//! and measure rise, slip, sliding, rotation and penetration, with what the prediction needs.

use rapier3d::math::{Pose, Vector};

use super::grasp_world::GraspWorld;
use super::grip_modes::free_push_displacements;
use super::lift_exit::{RestDetector, REST_SHIFT, REST_TURN, REST_WINDOW};
use super::lift_profile::{lift_profile, LiftLoad};
use super::motion_steps::Motion;
use super::physical_hand::{dist, v3, GRAVITY};
use super::sliding::{ContactPoses, SlidingMeter};
use super::spin_friction::spin_radius;
use super::PalmPose;
use crate::hand::sensor::normalize;
use crate::hand::{FingerId, LiftHold, SensedContact, NUM_FINGERS};

/// A gripping finger: its id, palm-frame anchor, palm-frame inward normal and force at the start.
type Grip = (FingerId, [f64; 3], [f64; 3], f64);

/// The gripping fingers and the motions their pushes leave free (`grip_modes`; orthonormal
/// vectors of the fingers' displacements along their pushes, in `fingers` order).
struct Grips {
    fingers: Vec<Grip>,
    free: Vec<Vec<f64>>,
}

/// Result of the lift test (docs/algorithms.md §4) and what predicting it needs.
#[derive(Debug, Clone, PartialEq)]
pub struct LiftOutcome {
    /// The object rose with the hand (by more than half the lift), slipped less than `max_slip`,
    /// never slid faster than `max_sliding_speed` and, under `LiftHold::Rigid`, turned in the
    /// grip by less than `max_lift_rotation_deg`: held, what `mu_lift` predicts.
    pub held: bool,
    /// How far the object rose (m).
    pub rise: f64,
    /// Displacement of the object's grasped point relative to the palm during lift and hold (m).
    pub slip: f64,
    /// The fastest sliding at a gripping contact during the lift and hold (m/s): the tangential
    /// speed of the object's material point relative to the fingertip's, averaged over
    /// `sliding::SLIDING_WINDOW` steps, the largest over contacts and time.
    pub sliding_speed: f64,
    /// Rotation of the object relative to the hand during lift and hold (rad).
    pub rotation: f64,
    /// Largest fingertip penetration into the object during the hold (m).
    pub penetration: f64,
    /// Mean normal force (N) the gripping fingertips exerted during the hold (0 where a contact
    /// was lost): how well the grip realised its commanded force.
    pub grip_force_held: f64,
    /// The gripping fingertip contacts at lift start (exact readings, re-sensed after the
    /// squeeze), each with its commanded normal force as `force`.
    pub grip: Vec<SensedContact>,
    /// The object's centre of mass at lift start (world, m).
    pub center_of_mass: [f64; 3],
    /// The net force the grip must exert on the object at its peak acceleration (N, world):
    /// m (g + a) upward, a the peak of an object following the minimum-jerk lift through the
    /// grip's commanded tangential stiffness and damping, n K_t and n C_t for n gripping
    /// fingers (`lift_profile::follower_peak_acceleration`; above the palm's (10/√3) h / T²).
    pub load: [f64; 3],
    /// The fingertips' spin radius ρ (m) in this world: each resists a moment about its
    /// normal up to μ ρ f_n (`spin_friction`; 0 for point contacts).
    pub spin_radius: f64,
    /// What counted as holding (`hand.lift_hold`), so which balance predicts it.
    pub hold: LiftHold,
    /// Per `grip` contact: the unit direction its finger pushes along (world; the sensed
    /// normal at the squeeze, which the grip keeps).
    pub push: Vec<[f64; 3]>,
    /// Per `grip` contact: whether the fingertip touches a flat face (`on_object_face`).
    pub on_face: Vec<bool>,
    /// The fingertip spheres' radius (m).
    pub tip_radius: f64,
    /// The largest turn in the grip that still counts as held under `LiftHold::Rigid` (rad,
    /// `hand.max_lift_rotation_deg`).
    pub max_rotation: f64,
    /// The grip's stiffness along the motions its pushes leave free (N/m,
    /// `hand.grip_free_stiffness`; 0: they stay free).
    pub free_stiffness: f64,
    /// The lift's load over time as the prediction models it.
    pub lift_load: LiftLoad,
    /// The object's inertia about its centre of mass at lift start (kg·m², world).
    pub inertia: [[f64; 3]; 3],
}

impl GraspWorld {
    /// Hybrid force/position control of finger `i` for one step (the lift test's grip): joint
    /// torques τ = Jᵀ F for the fingertip force F = f n + K_t (I − n nᵀ)(x₀ − x), i.e. a constant
    /// force `force` along the (sensed) inward normal `n` and a stiff tangential hold of the
    /// fingertip at its palm-frame anchor `x₀`. This is the finger behaviour μ0 assumes (equal
    /// normal squeezes, whatever tangential force friction must supply); a joint-space spring
    /// instead lets the normal force fall as the object gives way and finds equilibria μ0 does not
    /// describe. τ is realised by the position motor as a target q + τ/K about the current joints
    /// (re-set every step), so the motor's implicit stiffness K and damping stabilise the loop.
    fn grip_step(&mut self, i: FingerId, anchor: [f64; 3], n: [f64; 3], force: f64) {
        let (q, qd) = (self.joint_angles(i), self.joint_velocities(i));
        let finger = self.model.fingers[i];
        let x = finger.fk(&q);
        let jac = finger.jacobian(&q);
        let v = [0, 1, 2].map(|r| (0..3).map(|k| jac[r][k] * qd[k]).sum::<f64>());
        let (kt, ct) = (self.params.grip_tangential_stiffness, self.params.grip_tangential_damping);
        let d = [0, 1, 2].map(|k| anchor[k] - x[k]);
        let dn = d[0] * n[0] + d[1] * n[1] + d[2] * n[2];
        let vn = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
        let f = [0, 1, 2].map(|k| force * n[k] + kt * (d[k] - dn * n[k]) - ct * (v[k] - vn * n[k]));
        let mut tau = finger.torques_for_force(&q, f);
        // Respect the motors' torque bound by scaling the whole force (keeps its direction).
        let max = tau.iter().fold(0.0f64, |m, t| m.max(t.abs()));
        let bound = self.params.motor_max_torque;
        if max > bound {
            tau = tau.map(|t| t * bound / max);
        }
        let (k, damping) = (self.params.grip_motor_stiffness, self.params.grip_motor_damping);
        self.command_with_gains(i, [0, 1, 2].map(|j| q[j] + tau[j] / k), k, damping);
    }

    /// Lift test (docs/algorithms.md §4): grip each touching finger with `grip_force` along its
    /// freshly sensed normal (hybrid control, `grip_step`), raise the palm by
    /// `lift_height` with a minimum-jerk profile (`lift_profile`) and hold for `hold_time`.
    ///
    /// Rise and slip are those of the object's material point at the contact centroid (the
    /// grasped point): an object swinging about the axis through two point contacts (rapier's
    /// contacts have no torsional friction) still rose with the hand and did not slip in it.
    pub fn lift_test(&mut self, grip_force: f64) -> LiftOutcome {
        let p = self.params.clone();
        // The grip carries the object: the lift's substeps, not the search's (`HandParams`).
        self.physics.integration_parameters.num_solver_iterations = p.solver_iterations;
        self.release_mounts();
        self.motion = Motion::Lift;
        let grip = self.squeeze(grip_force);
        // The state the prediction starts from: contacts after the squeeze, the commanded forces,
        // and the directions the fingers push along.
        let palm = self.palm_pose();
        let (contacts, push): (Vec<SensedContact>, Vec<[f64; 3]>) = grip
            .fingers
            .iter()
            .filter_map(|(i, _, n, _)| {
                self.exact_contact(*i).map(|c| (SensedContact { force: grip_force, ..c }, palm.dir_to_world(*n)))
            })
            .unzip();
        let on_face = contacts.iter().map(|c| self.on_object_face(c.normal)).collect();
        let (center_of_mass, mass, inertia) = self.object_mass_properties();
        // The grip holds the object through each finger's commanded tangential stiffness and
        // damping (`grip_step`); the vertical load is tangential at every gripping contact.
        let n = contacts.len() as f64;
        let lift_load = LiftLoad {
            height: p.lift_height,
            lift_time: p.lift_time,
            hold_time: p.hold_time,
            mass,
            stiffness: n * p.grip_tangential_stiffness,
            damping: n * p.grip_tangential_damping,
            gravity: GRAVITY,
        };
        let load = [0.0, 0.0, mass * (GRAVITY + lift_load.peak_acceleration())];
        let mut outcome = LiftOutcome {
            held: false,
            rise: 0.0,
            slip: 0.0,
            sliding_speed: 0.0,
            rotation: 0.0,
            penetration: 0.0,
            grip_force_held: 0.0,
            grip: contacts,
            center_of_mass,
            load,
            spin_radius: spin_radius(p.spin_patch_radius),
            hold: p.lift_hold,
            push,
            on_face,
            tip_radius: self.model.tip_radius,
            max_rotation: p.max_lift_rotation_deg.to_radians(),
            free_stiffness: p.grip_free_stiffness,
            lift_load,
            inertia,
        };
        if !outcome.grip.is_empty() {
            self.raise_and_hold(&grip, grip_force, &mut outcome);
        }
        self.physics.integration_parameters.num_solver_iterations = p.search_solver_iterations;
        outcome
    }

    /// The contacts to squeeze, re-sensed now (anchors at the current fingertip centres), and
    /// the squeeze: the grip force ramped up over `squeeze_time` (a step to full force would
    /// fling the object).
    fn squeeze(&mut self, grip_force: f64) -> Grips {
        let active = self.grasp.map_or([false; NUM_FINGERS], |g| g.active);
        let palm = self.palm_pose();
        let mut grip = Vec::new();
        for i in (0..NUM_FINGERS).filter(|&i| active[i]) {
            if let (Some(exact), Some(c)) = (self.exact_contact(i), self.sensed_contact(i)) {
                let anchor = self.model.fingers[i].fk(&self.joint_angles(i));
                grip.push((i, anchor, palm.dir_to_palm(normalize(c.normal)), exact.force));
            }
        }
        // The motions these pushes leave free, from the contacts a tip radius along them.
        let r = self.model.tip_radius;
        let points: Vec<[f64; 3]> = grip.iter().map(|(_, a, n, _)| [0, 1, 2].map(|k| a[k] + r * n[k])).collect();
        let pushes: Vec<[f64; 3]> = grip.iter().map(|g| g.2).collect();
        let grip = Grips { free: free_push_displacements(&points, &pushes), fingers: grip };
        if !grip.fingers.is_empty() {
            let squeeze_steps = self.steps_of(self.params.squeeze_time).max(1);
            for k in 1..=squeeze_steps {
                self.grip_all(&grip, grip_force, k as f64 / squeeze_steps as f64);
                self.step();
            }
        }
        grip
    }

    /// One grip step of every finger of `grip`, its force a fraction `s` of the way from its
    /// force at the start to `grip_force`, less `grip_free_stiffness` times the fingertips'
    /// displacement along their pushes within the free motions (`grip_modes`).
    fn grip_all(&mut self, grip: &Grips, grip_force: f64, s: f64) {
        // Each free motion's share of the fingertips' displacements along their pushes (none to
        // compute where no motion is free, as in a three-finger grip).
        let shares: Vec<f64> = if grip.free.is_empty() {
            Vec::new()
        } else {
            let along: Vec<f64> = grip
                .fingers
                .iter()
                .map(|(i, anchor, n, _)| {
                    let x = self.model.fingers[*i].fk(&self.joint_angles(*i));
                    (0..3).map(|k| (x[k] - anchor[k]) * n[k]).sum()
                })
                .collect();
            grip.free.iter().map(|b| b.iter().zip(&along).map(|(x, y)| x * y).sum()).collect()
        };
        let stiffness = self.params.grip_free_stiffness;
        for (k, (i, anchor, normal, f0)) in grip.fingers.iter().enumerate() {
            let free: f64 = grip.free.iter().zip(&shares).map(|(b, share)| b[k] * share).sum();
            self.grip_step(*i, *anchor, *normal, f0 + (grip_force.max(0.0) - f0) * s - stiffness * free);
        }
    }

    /// Whole steps in `t` seconds.
    fn steps_of(&self, t: f64) -> usize {
        (t / self.params.dt).round() as usize
    }

    /// Raises the palm by `lift_height` on the minimum-jerk profile, holds it for `hold_time`,
    /// and fills in `outcome`'s measurements and verdict.
    fn raise_and_hold(&mut self, grip: &Grips, grip_force: f64, outcome: &mut LiftOutcome) {
        let p = self.params.clone();
        let (pose0, palm0) = (self.object_pose(), self.palm_pose());
        // The object's material points under the fingertips: how far each ends up from its
        // fingertip's contact is the slip of that contact in the grip.
        let material: Vec<(FingerId, Vector)> = grip
            .fingers
            .iter()
            .zip(&outcome.grip)
            .map(|((i, ..), c)| (*i, pose0.inverse_transform_point(v3(c.position))))
            .collect();
        let fingers: Vec<FingerId> = grip.fingers.iter().map(|g| g.0).collect();
        let mut sliding = SlidingMeter::default();
        sliding.record(&self.contact_poses(&fingers), p.dt);
        let lift_steps = self.steps_of(p.lift_time).max(1);
        let steps = lift_steps + self.steps_of(p.hold_time);
        let mut rest = RestDetector::default();
        let (mut held_force, mut held_samples) = (0.0, 0usize);
        for k in 1..=steps {
            // A minimum-jerk profile: a sudden start would demand an inertial force far above
            // what friction can give and shear the object out of the grip.
            let raised = if k <= lift_steps { lift_profile(k as f64 / lift_steps as f64) } else { 1.0 };
            let z = palm0.z + p.lift_height * raised;
            self.move_palm(PalmPose { z, ..palm0 });
            self.grip_all(grip, grip_force, 1.0);
            self.step();
            sliding.record(&self.contact_poses(&fingers), p.dt);
            for (i, ..) in &grip.fingers {
                outcome.penetration = outcome.penetration.max(self.tip_penetration(self.tip_position(*i)));
                if k > lift_steps {
                    held_force += self.exact_contact(*i).map_or(0.0, |c| c.force);
                    held_samples += 1;
                }
            }
            if !p.lift_early_exit {
                continue;
            }
            rest.record(self.object_pose(), PalmPose { z, ..palm0 }.pose().translation);
            if sliding.has_reached(p.max_sliding_speed)
                || k > lift_steps && self.hold_is_decided(&rest, &pose0, &material, &sliding, outcome, steps - k)
            {
                break;
            }
        }
        outcome.grip_force_held = held_force / held_samples.max(1) as f64;
        let pose1 = self.object_pose();
        (outcome.rise, outcome.slip) = self.rise_and_slip(&pose0, &pose1, &material, outcome.center_of_mass);
        outcome.sliding_speed = sliding.fastest();
        // The palm only translates, so the object's own rotation is its rotation in the hand.
        outcome.rotation = pose1.rotation.angle_between(pose0.rotation) as f64;
        outcome.held = self.is_held(outcome.rise, outcome.slip, outcome.sliding_speed, outcome.rotation);
    }

    /// How far the centre of mass `com` (world, at lift start) has risen and how far the grip
    /// has slipped, with the object at `pose` after starting at `pose0` (m).
    fn rise_and_slip(&self, pose0: &Pose, pose: &Pose, material: &[(FingerId, Vector)], com: [f64; 3]) -> (f64, f64) {
        let centre = *pose * pose0.inverse_transform_point(v3(com));
        (centre.z as f64 - com[2], self.grip_slip(material, pose))
    }

    /// The lift's verdict: the object rose by more than half the lift, slipped less than
    /// `max_slip`, never slid faster than `max_sliding_speed` and, when it must be held rigidly
    /// (`LiftHold::Rigid`), turned in the grip by less than `max_lift_rotation_deg` (`rotation`, rad).
    fn is_held(&self, rise: f64, slip: f64, sliding_speed: f64, rotation: f64) -> bool {
        let p = &self.params;
        let still = p.lift_hold == LiftHold::Swing || rotation < p.max_lift_rotation_deg.to_radians();
        rise > 0.5 * p.lift_height && slip < p.max_slip && sliding_speed < p.max_sliding_speed && still
    }

    /// Whether a hold with `remaining` steps left is sure to end held (`lift_exit`): the object
    /// has rested in the grip for a whole window, has risen, and its slip and rotation, with the
    /// largest drift and turn that still count as rest (`REST_SHIFT`, `REST_TURN` per window)
    /// extrapolated to the end, stay under `max_slip` and `max_lift_rotation_deg`, its sliding
    /// under `max_sliding_speed`. (Extrapolating the window's own drift and turn ended one of
    /// 1,000 checked holds at 3.07° that reached 3.64°: the creep need not stay at its rate.)
    fn hold_is_decided(
        &self,
        rest: &RestDetector,
        pose0: &Pose,
        material: &[(FingerId, Vector)],
        sliding: &SlidingMeter,
        outcome: &LiftOutcome,
        remaining: usize,
    ) -> bool {
        if rest.drift_at_rest().is_none() {
            return false;
        }
        let pose = self.object_pose();
        let (rise, slip) = self.rise_and_slip(pose0, &pose, material, outcome.center_of_mass);
        let rotation = pose.rotation.angle_between(pose0.rotation) as f64;
        let windows = remaining as f64 / REST_WINDOW as f64;
        self.is_held(rise, slip + REST_SHIFT * windows, sliding.fastest(), rotation + REST_TURN * windows)
    }

    /// The largest slip in the grip at the object pose `pose`: the distance between each
    /// contact's material point (object frame, `material`) and that fingertip's contact now.
    /// Turning about the contacts (a two-finger grasp swings about their axis) is not slip;
    /// without a reading, the material point's distance from the fingertip sphere is.
    fn grip_slip(&self, material: &[(FingerId, Vector)], pose: &Pose) -> f64 {
        let r = self.model.tip_radius;
        material
            .iter()
            .map(|(i, local)| {
                let m = *pose * *local;
                let m = [m.x as f64, m.y as f64, m.z as f64];
                match self.exact_contact(*i) {
                    Some(c) => dist(m, c.position),
                    None => (dist(m, self.tip_position(*i)) - r).abs(),
                }
            })
            .fold(0.0, f64::max)
    }

    /// The gripping contacts of `fingers` with the poses the sliding meter needs.
    fn contact_poses(&self, fingers: &[FingerId]) -> Vec<ContactPoses> {
        let object = self.object_pose();
        fingers
            .iter()
            .filter_map(|&i| {
                let c = self.exact_contact(i)?;
                let tip = *self.physics.bodies.get(self.tip_body(i))?.position();
                Some(ContactPoses { finger: i, point: v3(c.position), normal: v3(normalize(c.normal)), object, tip })
            })
            .collect()
    }

    /// The object's centre of mass (world, m), mass (kg) and inertia about it (world).
    fn object_mass_properties(&self) -> ([f64; 3], f64, [[f64; 3]; 3]) {
        self.physics.bodies.get(self.object_body()).map_or(([f64::NAN; 3], f64::NAN, [[f64::NAN; 3]; 3]), |b| {
            let c = b.center_of_mass();
            let local = b.mass_properties().local_mprops.reconstruct_inertia_matrix();
            let r = rapier3d::math::Matrix::from_quat(*b.rotation());
            let world = r * local * r.transpose();
            let cols = [world.x_axis, world.y_axis, world.z_axis];
            let inertia = [0, 1, 2].map(|row| [0, 1, 2].map(|col| cols[col][row] as f64));
            ([c.x as f64, c.y as f64, c.z as f64], b.mass() as f64, inertia)
        })
    }
}
