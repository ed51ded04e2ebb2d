//! The physical hand's motion primitives ([`Fingertips`]) and the lift test.
//!
//! Speed without dishonest contacts: motion through free space (the arm bringing the open
//! hand, a fingertip lifting off and moving tangentially, and the part of an approach
//! before the fingertip comes within `contact_gap` of the object) is not simulated step by
//! step but set directly in joint space, after an exact parry shape cast of the fingertip
//! sphere along the path has shown it to be free. Everything that involves contact — the
//! last `contact_gap` of each approach, the build-up of the touch force, holding, the
//! squeeze and the lift — is simulated by rapier with the joint motors. Simplification:
//! the free-space check covers the fingertip sphere, not the phalanges (their contacts are
//! still simulated in every step taken).
//!
//! The lift test grips with hybrid force/position control ([`GraspWorld::lift_test`]): a
//! constant normal force along each sensed normal and a stiff tangential hold — the finger
//! behaviour μ0 assumes. Measured agreement (`preshape haptic --episodes 120`, μ_sim = 0.5,
//! grip 2 N): of grasps with μ0 < 0.4, 92–96 % held; of grasps with μ0 > 0.625 or infinite,
//! 2–7 % held (piater2001 seeds 1–3, default scene seed 1). The grip force matters: μ0 ignores
//! gravity, and lifting needs an extra friction of about weight / Σ grip (≈0.19 for a 75 g cube
//! in two 2 N contacts), so with a small μ_sim the grip must be larger (`tests/hand_lift.rs`).

use rapier3d::math::{Pose, Vector};
use rapier3d::parry::query;
use rapier3d::parry::shape::Ball;

use super::grasp_world::{GraspFrame, GraspWorld, PalmPose};
use crate::hand::kinematics::{wrap_angle, FingerJoints};
use crate::hand::sensor::{add_noise, normalize};
use crate::hand::{Approach, FingerId, Fingertips, MotionError, Placement, SensedContact, NUM_FINGERS, THUMB};

/// Palm-frame azimuths at which fingers 1 and 2 sit in a three-finger grasp (rad); used to
/// orient the palm for grasps without the thumb.
const NOMINAL_AZIMUTH: [f64; NUM_FINGERS] = [0.0, 2.0 * std::f64::consts::PI / 3.0, 4.0 * std::f64::consts::PI / 3.0];

/// Result of the lift test (ALGORITHMS.md §4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftOutcome {
    /// The object rose with the hand (by more than half the lift) and slipped less than `max_slip`.
    pub held: bool,
    /// How far the object rose (m).
    pub rise: f64,
    /// Displacement of the object relative to the palm during lift and hold (m).
    pub slip: f64,
}

fn v3(p: [f64; 3]) -> Vector {
    Vector::new(p[0] as f32, p[1] as f32, p[2] as f32)
}

fn add(a: [f64; 3], b: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

impl GraspWorld {
    /// Distance (m) a fingertip sphere at `from` can travel along the unit `dir` before it
    /// touches the object, if it touches within `max` (0 when already touching).
    ///
    /// Conservative advancement with exact parry distances (each step moves by the current
    /// clearance, which can never overshoot the surface); converged within 1 µm.
    pub fn tip_time_of_impact(&self, from: [f64; 3], dir: [f64; 3], max: f64) -> Option<f64> {
        let mut s = 0.0;
        for _ in 0..200 {
            let d = self.tip_clearance(add(from, dir, s));
            if d < 1e-6 {
                return Some(s);
            }
            s += d;
            if s > max {
                return None;
            }
        }
        None
    }

    /// Distance (m) from a fingertip sphere centred at `p` to the object (negative: penetrating).
    pub fn tip_clearance(&self, p: [f64; 3]) -> f64 {
        let Some(co) = self.physics.colliders.get(self.object_collider) else { return f64::INFINITY };
        let ball = Ball::new(self.model.tip_radius as f32);
        query::distance(&Pose::from_translation(v3(p)), &ball, co.position(), co.shape())
            .map_or(f64::INFINITY, |d| d.distance as f64)
    }

    /// The commanded fingertip centre of finger `i` (world).
    fn commanded_tip(&self, i: FingerId) -> [f64; 3] {
        self.palm_pose().to_world(self.model.fingers[i].fk(&self.target(i)))
    }

    /// IK of a world fingertip target for finger `i`.
    fn ik_world(&self, i: FingerId, p: [f64; 3], prefer_q1: f64) -> Result<FingerJoints, MotionError> {
        self.model.fingers[i].ik(self.palm_pose().to_palm(p), prefer_q1)
    }

    /// Commands finger `i` to press on its (exact) contact `c` with `force` along the inward
    /// `normal` (world): joint targets q_c + Jᵀ f / K, where q_c places the fingertip sphere
    /// exactly on the contact (IK of p − r n), so the bounded position motors exert that force
    /// at equilibrium with the given (compliant) motor stiffness, whatever transient the touch
    /// left in the measured joints.
    fn press(&mut self, i: FingerId, c: &SensedContact, normal: [f64; 3], force: f64, stiffness: f64) {
        let r = self.model.tip_radius;
        let centre = add(c.position, c.normal, -r);
        let q = self.ik_world(i, centre, self.target(i)[0]).unwrap_or_else(|_| self.joint_angles(i));
        let n = self.palm_pose().dir_to_palm(normalize(normal));
        let tau = self.model.fingers[i].torques_for_force(&q, n.map(|x| x * force));
        let k = stiffness;
        self.command_with_stiffness(i, [0, 1, 2].map(|j| q[j] + tau[j] / k), k);
    }

    fn check_active(&self, i: FingerId) -> Result<GraspFrame, MotionError> {
        match self.grasp {
            Some(g) if i < NUM_FINGERS && g.active[i] => Ok(g),
            _ => Err(MotionError::NotPreshaped(i)),
        }
    }

    /// The farthest s ∈ [0, s_max] (within 0.1 mm) such that `from + s·dir` is reachable.
    fn reachable_along(&self, i: FingerId, from: [f64; 3], dir: [f64; 3], s_max: f64, q1: f64) -> f64 {
        if self.ik_world(i, add(from, dir, s_max), q1).is_ok() {
            return s_max;
        }
        let (mut lo, mut hi) = (0.0, s_max);
        while hi - lo > 1e-4 {
            let mid = 0.5 * (lo + hi);
            if self.ik_world(i, add(from, dir, mid), q1).is_ok() {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lo
    }

    /// Guarded approach of finger `i` from its commanded position toward the grasp axis.
    fn guarded_approach(&mut self, i: FingerId) -> Result<Approach, MotionError> {
        let g = self.check_active(i)?;
        let start = self.commanded_tip(i);
        let to_axis = [g.center[0] - start[0], g.center[1] - start[1], 0.0];
        let dist_axis = to_axis[0].hypot(to_axis[1]);
        if dist_axis < 1e-9 {
            return Ok(Approach::Miss { travel: 0.0 });
        }
        let dir = normalize(to_axis);
        let p = self.params.clone();
        let limit = p.travel_limit.min(dist_axis);
        let q1 = self.target(i)[0];
        let reach = self.reachable_along(i, start, dir, limit, q1);
        // Free-space part: straight to `contact_gap` before the fingertip sphere would touch.
        let toi = self.tip_time_of_impact(start, dir, reach);
        let free = match toi {
            Some(t) => (t - p.contact_gap).max(0.0),
            None => reach,
        };
        if free > 0.0 {
            let q = self.ik_world(i, add(start, dir, free), q1)?;
            self.teleport_finger(i, q);
        }
        if toi.is_none() {
            return Ok(Approach::Miss { travel: free });
        }
        // Simulated part: the target advances at the approach speed until the touch force.
        let mut s = free;
        let ds = p.approach_speed * p.dt;
        let max_steps = (p.max_approach_time / p.dt).ceil() as usize;
        for _ in 0..max_steps {
            if s < reach {
                s = (s + ds).min(reach);
                if let Ok(q) = self.ik_world(i, add(start, dir, s), self.target(i)[0]) {
                    self.command(i, q);
                }
            }
            self.step();
            if let Some(c) = self.exact_contact(i) {
                if c.force > p.touch_force {
                    self.press(i, &c, c.normal, p.hold_force, p.press_stiffness);
                    return Ok(Approach::Touch(add_noise(c, &self.params, &mut self.rng)));
                }
            }
        }
        Ok(Approach::Miss { travel: s })
    }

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

    /// Lift test (ALGORITHMS.md §4): grip each touching finger with `grip_force` along its
    /// sensed normal (hybrid control, [`Self::grip_step`]), raise the palm by `lift_height` and
    /// hold for `hold_time`.
    ///
    /// Rise and slip are those of the object's material point at the contact centroid (the
    /// grasped point): an object swinging about the axis through two point contacts (rapier's
    /// contacts have no torsional friction) still rose with the hand and did not slip in it.
    pub fn lift_test(&mut self, grip_force: f64) -> LiftOutcome {
        let p = self.params.clone();
        let active = self.grasp.map_or([false; NUM_FINGERS], |g| g.active);
        let palm = self.palm_pose();
        // The contacts to squeeze: anchors at the current fingertip centres, sensed normals.
        let mut grip = Vec::new();
        let mut centroid = [0.0; 3];
        for i in (0..NUM_FINGERS).filter(|&i| active[i]) {
            if let (Some(exact), Some(c)) = (self.exact_contact(i), self.sensed_contact(i)) {
                let anchor = self.model.fingers[i].fk(&self.joint_angles(i));
                grip.push((i, anchor, palm.dir_to_palm(normalize(c.normal)), exact.force));
                centroid = add(centroid, exact.position, 1.0);
            }
        }
        if grip.is_empty() {
            return LiftOutcome { held: false, rise: 0.0, slip: 0.0 };
        }
        let centroid = centroid.map(|x| x / grip.len() as f64);
        let n = |t: f64| (t / p.dt).round() as usize;
        let squeeze_steps = n(p.squeeze_time).max(1);
        let grip_all = |w: &mut Self, s: f64| {
            for (i, anchor, normal, f0) in &grip {
                w.grip_step(*i, *anchor, *normal, f0 + (grip_force.max(0.0) - f0) * s);
            }
        };
        // Ramp the grip force up over the squeeze time (a step to full force would fling the object).
        for k in 1..=squeeze_steps {
            grip_all(self, k as f64 / squeeze_steps as f64);
            self.step();
        }
        let (pose0, palm0) = (self.object_pose(), self.palm_pose());
        let local = pose0.inverse_transform_point(v3(centroid));
        let lift_steps = n(p.lift_time).max(1);
        for k in 1..=lift_steps {
            // A smooth (cosine) velocity profile: a sudden start would demand an inertial
            // force far above what friction can give and shear the object out of the grip.
            let s = k as f64 / lift_steps as f64;
            let z = palm0.z + p.lift_height * 0.5 * (1.0 - (std::f64::consts::PI * s).cos());
            self.move_palm(PalmPose { z, ..palm0 });
            grip_all(self, 1.0);
            self.step();
        }
        for _ in 0..n(p.hold_time) {
            self.move_palm(PalmPose { z: palm0.z + p.lift_height, ..palm0 });
            grip_all(self, 1.0);
            self.step();
        }
        let palm1 = self.palm_pose();
        let (g0, g1) = (pose0 * local, self.object_pose() * local);
        let rise = (g1.z - g0.z) as f64;
        let rel = [
            (g1.x - g0.x) as f64 - (palm1.x - palm0.x),
            (g1.y - g0.y) as f64 - (palm1.y - palm0.y),
            rise - (palm1.z - palm0.z),
        ];
        let slip = (rel[0] * rel[0] + rel[1] * rel[1] + rel[2] * rel[2]).sqrt();
        LiftOutcome { held: rise > 0.5 * p.lift_height && slip < p.max_slip, rise, slip }
    }
}

/// The palm azimuth for a pre-shape: the thumb's azimuth when it takes part (palm +x points
/// at the thumb), otherwise the circular mean offset of fingers 1 and 2 from their nominal
/// three-finger azimuths.
fn palm_azimuth(placements: &[Placement]) -> f64 {
    if let Some(t) = placements.iter().find(|p| p.finger == THUMB) {
        return t.azimuth;
    }
    let (s, c) = placements.iter().fold((0.0, 0.0), |(s, c), p| {
        let d = p.azimuth - NOMINAL_AZIMUTH[p.finger];
        (s + d.sin(), c + d.cos())
    });
    s.atan2(c)
}

impl Fingertips for GraspWorld {
    /// Places the palm above `center` (its bases `palm_clearance` above the object's top, +x
    /// toward the thumb), each placed fingertip centre at `radius` from the centre at its
    /// azimuth and at height `z`; the other fingers are parked. The arm's reach is free-space
    /// motion and is not simulated step by step.
    fn preshape(&mut self, center: [f64; 2], z: f64, radius: f64, placements: &[Placement]) -> Result<(), MotionError> {
        let mut active = [false; NUM_FINGERS];
        for p in placements {
            if p.finger >= NUM_FINGERS || active[p.finger] {
                return Err(MotionError::Unreachable {
                    finger: p.finger,
                    why: "no such finger, or placed twice".into(),
                });
            }
            active[p.finger] = true;
        }
        let az = palm_azimuth(placements);
        let palm =
            PalmPose { x: center[0], y: center[1], z: self.object_top() + self.params.palm_clearance, azimuth: az };
        let mut q = self.model.fingers.map(|f| f.parked());
        for p in placements {
            let rel = wrap_angle(p.azimuth - az);
            let target = [radius * rel.cos(), radius * rel.sin(), z - palm.z];
            q[p.finger] = self.model.fingers[p.finger].ik(target, 0.0)?;
            if self.tip_clearance(palm.to_world(target)) < 0.0 {
                return Err(MotionError::Unreachable {
                    finger: p.finger,
                    why: format!("a pre-shape radius of {:.1} mm puts the fingertip inside the object", radius * 1e3),
                });
            }
        }
        self.teleport(palm, q);
        self.grasp = Some(GraspFrame { center, active });
        Ok(())
    }

    fn approach(&mut self, finger: FingerId) -> Result<Approach, MotionError> {
        self.guarded_approach(finger)
    }

    /// Lifts the fingertip `probe_retract` off the surface (along the horizontal outward
    /// normal), moves it by `delta` (stopping `contact_gap` short of the object if the path
    /// would hit it), and approaches again.
    fn probe(&mut self, finger: FingerId, delta: [f64; 3]) -> Result<Approach, MotionError> {
        let g = self.check_active(finger)?;
        let i = finger;
        let q = self.joint_angles(i);
        let tip = self.palm_pose().to_world(self.model.fingers[i].fk(&q));
        let outward = match self.exact_contact(i) {
            Some(c) => normalize([-c.normal[0], -c.normal[1], 0.0]),
            None => normalize([tip[0] - g.center[0], tip[1] - g.center[1], 0.0]),
        };
        let lifted = add(tip, outward, self.params.probe_retract);
        let len = (delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2]).sqrt();
        let mut target = add(lifted, delta, 1.0);
        if len > 0.0 {
            let d = delta.map(|x| x / len);
            if let Some(t) = self.tip_time_of_impact(lifted, d, len) {
                target = add(lifted, d, (t - self.params.contact_gap).max(0.0));
            }
        }
        let qn = self.ik_world(i, target, q[0])?;
        self.teleport_finger(i, qn);
        self.guarded_approach(i)
    }

    fn sense(&mut self, finger: FingerId) -> Option<SensedContact> {
        if finger >= NUM_FINGERS {
            return None;
        }
        self.sensed_contact(finger)
    }
}
