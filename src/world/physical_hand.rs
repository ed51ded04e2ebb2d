//! The physical hand's motion primitives ([`Fingertips`]) and the lift test.
//!
//! Every motion is simulated: the arm turns the palm as a kinematic body moved step by step,
//! and the fingers follow moving joint targets through their (bounded) joint motors, so a link
//! that meets the object or the table on the way is stopped by physics and its contact is
//! sensed ([`GraspWorld::link_contacts`]). No pose is set directly after the world is built.
//! Free-space motions run at `move_speed`; the object's shape is used only to plan where an
//! approach slows down to `approach_speed` (`slowdown_distance` before the fingertip would
//! touch), never to skip the motion. The hand's links have no gravity (ideal gravity
//! compensation by the hand's controller).
//!
//! Link contacts (whole-hand contact, `HandParams::phalanx_object_contacts`): a guarded motion
//! of a finger stops as soon as that finger's phalanx presses on the object with more than the
//! touch force — an approach then reports a miss and the controller re-approaches or ends the
//! grasp (`ContactLost`), a probe's tangential move stops there and the finger re-approaches
//! from where it is. Every link contact is logged with its link, point, normal and largest
//! force, whatever the motion. μ0 describes the fingertip contacts only.
//!
//! The lift test grips with hybrid force/position control ([`GraspWorld::lift_test`]): a
//! constant normal force along each sensed normal and a stiff tangential hold — the finger
//! behaviour μ0 assumes. It reports what a physical prediction of its outcome needs (the
//! fingertip contacts at lift start, the commanded grip forces, the load of gravity plus the
//! lift's peak acceleration); the prediction itself (`mu_lift`) is computed in the experiment.

use rapier3d::math::Vector;

use super::grasp_world::{GraspFrame, GraspWorld, PalmPose};
use super::motion_steps::Motion;
use crate::angles::wrap_pm_pi;
use crate::hand::kinematics::FingerJoints;
use crate::hand::sensor::{add_noise, normalize};
use crate::hand::{Approach, FingerId, Fingertips, MotionError, Placement, SensedContact, NUM_FINGERS, THUMB};

/// Palm-frame azimuths at which fingers 1 and 2 sit in a three-finger grasp (rad); used to
/// orient the palm for grasps without the thumb.
const NOMINAL_AZIMUTH: [f64; NUM_FINGERS] = [0.0, 2.0 * std::f64::consts::PI / 3.0, 4.0 * std::f64::consts::PI / 3.0];

pub(super) fn v3(p: [f64; 3]) -> Vector {
    Vector::new(p[0] as f32, p[1] as f32, p[2] as f32)
}

pub(super) fn add(a: [f64; 3], b: [f64; 3], s: f64) -> [f64; 3] {
    [a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]]
}

impl GraspWorld {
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

    /// IK of a world fingertip target for finger `i` on the same branch as `q_prev`: a
    /// solution whose joints differ from `q_prev` by more than [`MAX_JOINT_JUMP`] (the other
    /// abduction branch, beyond a joint limit of this one) is refused, since following it would
    /// swing the finger across the workspace.
    fn ik_continuous(&self, i: FingerId, p: [f64; 3], q_prev: FingerJoints) -> Result<FingerJoints, MotionError> {
        let q = self.ik_world(i, p, q_prev[0])?;
        let jump = (0..3).map(|k| (q[k] - q_prev[k]).abs()).fold(0.0, f64::max);
        if jump > MAX_JOINT_JUMP {
            return Err(MotionError::Unreachable {
                finger: i,
                why: format!("the path leaves this IK branch (a {:.0}° joint jump)", jump.to_degrees()),
            });
        }
        Ok(q)
    }

    /// The farthest s ∈ [0, s_max] (within [`PATH_RESOLUTION`]) such that the fingertip path
    /// `from + t·dir`, t ∈ [0, s], is followed continuously by IK from the joints `q0`.
    fn reachable_along(&self, i: FingerId, from: [f64; 3], dir: [f64; 3], s_max: f64, q0: FingerJoints) -> f64 {
        let (mut s, mut q) = (0.0, q0);
        while s < s_max {
            let next = (s + PATH_RESOLUTION).min(s_max);
            match self.ik_continuous(i, add(from, dir, next), q) {
                Ok(qn) => (s, q) = (next, qn),
                Err(_) => break,
            }
        }
        s
    }

    /// Guarded approach of finger `i` from its commanded position toward the grasp axis:
    /// the target moves at `move_speed` until `slowdown_distance` before the planned touch,
    /// then at `approach_speed`, until the fingertip senses the touch force (then it presses
    /// with `hold_force`), the finger's phalanx presses on the object, or the reach is spent.
    fn guarded_approach(&mut self, i: FingerId) -> Result<Approach, MotionError> {
        let g = self.check_active(i)?;
        self.motion = Motion::Approach;
        let start = self.commanded_tip(i);
        let to_axis = [g.center[0] - start[0], g.center[1] - start[1], 0.0];
        let dist_axis = to_axis[0].hypot(to_axis[1]);
        if dist_axis < 1e-9 {
            return Ok(Approach::Miss { travel: 0.0 });
        }
        let dir = normalize(to_axis);
        let p = self.params.clone();
        let limit = p.travel_limit.min(dist_axis);
        let reach = self.reachable_along(i, start, dir, limit, self.target(i));
        // Speed profile only: where the fingertip sphere would first meet the object.
        let slow_from =
            self.tip_time_of_impact(start, dir, reach).map_or(reach, |t| (t - p.slowdown_distance).max(0.0));
        let time = slow_from / p.move_speed + (reach - slow_from) / p.approach_speed + p.max_approach_time;
        let mut s = 0.0;
        for _ in 0..(time / p.dt).ceil() as usize {
            if s < reach {
                let v = if s < slow_from { p.move_speed } else { p.approach_speed };
                s = (s + v * p.dt).min(reach);
                if let Ok(q) = self.ik_continuous(i, add(start, dir, s), self.target(i)) {
                    self.command(i, q);
                }
            }
            self.step();
            match self.guard(i) {
                Some(Moved::Touched(c)) => return Ok(Approach::Touch(c)),
                // The phalanx, not the fingertip, met the object: the finger stopped there.
                Some(_) => return Ok(Approach::Miss { travel: s }),
                None => {}
            }
        }
        Ok(Approach::Miss { travel: s })
    }

    /// The reading a touch reports: sensor noise added, remembered for the next motion.
    fn report(&mut self, c: SensedContact) -> SensedContact {
        let sensed = add_noise(c, &self.params, &mut self.rng);
        self.last_sensed[c.finger] = Some(sensed);
        sensed
    }

    /// Moves the fingertip of finger `i` along the straight segment `from → to` (world) at
    /// `move_speed`, the joint motors tracking a target that advances every step. With
    /// `guarded`, the motion stops when the fingertip senses the touch force (returned, the
    /// finger then presses) or a phalanx of the finger presses on the object.
    fn move_tip(&mut self, i: FingerId, from: [f64; 3], to: [f64; 3], guarded: bool) -> Result<Moved, MotionError> {
        let p = self.params.clone();
        let d = [to[0] - from[0], to[1] - from[1], to[2] - from[2]];
        let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let n = ((len / p.move_speed) / p.dt).ceil().max(1.0) as usize;
        // Plan the joint path first: an unreachable or discontinuous path is an error, not a half motion.
        let mut path = Vec::with_capacity(n);
        let mut q = self.target(i);
        for k in 1..=n {
            q = self.ik_continuous(i, add(from, d, k as f64 / n as f64), q)?;
            path.push(q);
        }
        for q in path {
            self.command(i, q);
            self.step();
            if guarded {
                if let Some(end) = self.guard(i) {
                    return Ok(end);
                }
            }
        }
        Ok(Moved::Arrived)
    }

    /// The guard of a moving finger `i` after a step: its fingertip senses the touch force
    /// (the finger then presses with `hold_force`; the noisy reading is returned), or one of its
    /// phalanges presses on the object (the finger stops where it is); `None` otherwise.
    fn guard(&mut self, i: FingerId) -> Option<Moved> {
        let p = &self.params;
        let (touch, hold, stiffness) = (p.touch_force, p.hold_force, p.press_stiffness);
        if let Some(c) = self.exact_contact(i).filter(|c| c.force > touch) {
            self.press(i, &c, c.normal, hold, stiffness);
            return Some(Moved::Touched(self.report(c)));
        }
        if self.link_force(Some(i)) > touch {
            self.command(i, self.joint_angles(i));
            return Some(Moved::Blocked);
        }
        None
    }

    /// Steps for `HandParams::settle_time` with the current targets.
    fn settle(&mut self) {
        for _ in 0..(self.params.settle_time / self.params.dt).round() as usize {
            self.step();
        }
    }
}

/// The fractions s(t) = 3t² − 2t³ at the steps of a smooth-step motion lasting `time` (a
/// smooth step peaks at 1.5× its mean rate, so the motion takes 1.5× the time at the mean rate).
fn smooth_steps(time: f64, dt: f64) -> impl Iterator<Item = f64> {
    let n = (1.5 * time / dt).ceil().max(1.0) as usize;
    (1..=n).map(move |k| {
        let t = k as f64 / n as f64;
        t * t * (3.0 - 2.0 * t)
    })
}

/// Euclidean distance.
pub(super) fn dist(a: [f64; 3], b: [f64; 3]) -> f64 {
    ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
}

/// Largest joint change (rad) between consecutive IK solutions of a continuous fingertip path.
const MAX_JOINT_JUMP: f64 = 0.35;

/// Spacing (m) of the points at which a fingertip path is checked for a continuous IK solution.
const PATH_RESOLUTION: f64 = 5e-4;

/// Gravitational acceleration of the world (m/s²).
pub(super) const GRAVITY: f64 = 9.81;

/// How a simulated fingertip motion ended.
enum Moved {
    /// The whole path was followed.
    Arrived,
    /// The fingertip touched the object on the way (the sensed reading; the finger presses).
    Touched(SensedContact),
    /// A phalanx of the moving finger pressed on the object; the finger stopped there.
    Blocked,
}

/// Which fingers `placements` places: an error for a finger that does not exist or is placed twice.
fn placed_fingers(placements: &[Placement]) -> Result<[bool; NUM_FINGERS], MotionError> {
    let mut active = [false; NUM_FINGERS];
    for p in placements {
        if p.finger >= NUM_FINGERS || active[p.finger] {
            return Err(MotionError::Unreachable { finger: p.finger, why: "no such finger, or placed twice".into() });
        }
        active[p.finger] = true;
    }
    Ok(active)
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
    /// Opens the hand above `center`: the arm turns and moves the palm (its bases
    /// `palm_clearance` above the top the plan implies, twice the fingertip height `z`; +x toward
    /// the thumb) while each placed finger
    /// unfolds through its joint motors to its fingertip target at `radius` from the centre, at
    /// its azimuth and height `z`; the other fingers stay parked. All simulated (smooth-step
    /// profiles at `arm_turn_rate`, `joint_speed` and `preshape_speed`), then the motors settle.
    fn preshape(&mut self, center: [f64; 2], z: f64, radius: f64, placements: &[Placement]) -> Result<(), MotionError> {
        let active = placed_fingers(placements)?;
        // A finger parked by an earlier pre-shape may be the one placed now.
        self.wake_parked_fingers();
        self.motion = Motion::Preshape;
        let az = palm_azimuth(placements);
        // The plan puts the fingertips at the object's mid-height, so its top is at 2z: the palm
        // clears that (the truth for a true reach, the estimate for a reach from vision).
        let palm = PalmPose { x: center[0], y: center[1], z: 2.0 * z + self.params.palm_clearance, azimuth: az };
        let mut goal = self.model.fingers.map(|f| f.parked());
        for p in placements {
            let rel = wrap_pm_pi(p.azimuth - az);
            let target = [radius * rel.cos(), radius * rel.sin(), z - palm.z];
            goal[p.finger] = self.model.fingers[p.finger].ik(target, 0.0)?;
            if self.tip_clearance(palm.to_world(target)) <= 0.0 {
                return Err(MotionError::Unreachable {
                    finger: p.finger,
                    why: format!("a pre-shape radius of {:.1} mm puts the fingertip inside the object", radius * 1e3),
                });
            }
        }
        // Stage 1: the arm turns (and moves) the palm while each placed finger swings its
        // abduction joint to the goal's, its flexion joints staying parked (fingertips far out).
        let (palm0, start) = (self.palm_pose(), [0, 1, 2].map(|i| self.target(i)));
        let mut swung = start;
        for i in (0..NUM_FINGERS).filter(|&i| active[i]) {
            swung[i][0] = goal[i][0];
        }
        let turn = wrap_pm_pi(az - palm0.azimuth);
        let shift = (palm.x - palm0.x).hypot(palm.y - palm0.y) + (palm.z - palm0.z).abs();
        let swing = (0..NUM_FINGERS).map(|i| (swung[i][0] - start[i][0]).abs()).fold(0.0, f64::max);
        let p = &self.params;
        let time = (turn.abs() / p.arm_turn_rate).max(swing / p.joint_speed).max(shift / p.move_speed);
        for s in smooth_steps(time, p.dt) {
            let at = |a: f64, b: f64| a + (b - a) * s;
            let azimuth = palm0.azimuth + turn * s;
            self.move_palm(PalmPose {
                x: at(palm0.x, palm.x),
                y: at(palm0.y, palm.y),
                z: at(palm0.z, palm.z),
                azimuth,
            });
            for i in 0..NUM_FINGERS {
                self.command(i, [0, 1, 2].map(|j| at(start[i][j], swung[i][j])));
            }
            self.step();
        }
        // The same rotation as `palm`, but reached continuously: a kinematic target given as
        // the other quaternion of the pair would be read as a 2π turn within one step.
        let palm = PalmPose { azimuth: palm0.azimuth + turn, ..palm };
        self.move_palm(palm);
        // Stage 2: each placed fingertip moves in a straight line, within its finger's plane,
        // from where it is (far out, high) to its pre-shape point outside the object.
        let paths: Vec<(FingerId, [f64; 3], [f64; 3])> = (0..NUM_FINGERS)
            .filter(|&i| active[i])
            .map(|i| (i, self.model.fingers[i].fk(&swung[i]), self.model.fingers[i].fk(&goal[i])))
            .collect();
        let longest = paths.iter().map(|(_, a, b)| dist(*a, *b)).fold(0.0, f64::max);
        for s in smooth_steps(longest / self.params.preshape_speed, self.params.dt) {
            for &(i, a, b) in &paths {
                let q = self.model.fingers[i].ik(add(a, [b[0] - a[0], b[1] - a[1], b[2] - a[2]], s), self.target(i)[0]);
                self.command(i, q.unwrap_or_else(|_| [0, 1, 2].map(|j| swung[i][j] + (goal[i][j] - swung[i][j]) * s)));
            }
            self.step();
        }
        for i in (0..NUM_FINGERS).filter(|&i| active[i]) {
            self.command(i, goal[i]);
        }
        self.settle();
        self.let_parked_fingers_sleep(&active);
        self.grasp = Some(GraspFrame { center, active });
        Ok(())
    }

    fn approach(&mut self, finger: FingerId) -> Result<Approach, MotionError> {
        self.guarded_approach(finger)
    }

    /// Lifts the fingertip `probe_retract` off the surface along the horizontal part of its
    /// last *sensed* outward normal, moves it tangentially by `delta` (a guarded motion: a
    /// touch on the way ends the probe there), and approaches again. All simulated.
    fn probe(&mut self, finger: FingerId, delta: [f64; 3]) -> Result<Approach, MotionError> {
        let g = self.check_active(finger)?;
        self.motion = Motion::Probe;
        let i = finger;
        let tip = self.palm_pose().to_world(self.model.fingers[i].fk(&self.joint_angles(i)));
        let outward = match self.last_sensed[i] {
            Some(c) => normalize([-c.normal[0], -c.normal[1], 0.0]),
            None => normalize([tip[0] - g.center[0], tip[1] - g.center[1], 0.0]),
        };
        self.last_sensed[i] = None;
        let lifted = add(tip, outward, self.params.probe_retract);
        self.move_tip(i, tip, lifted, false)?;
        // The tangential move goes as far along `delta` as the finger can follow it on its IK
        // branch (a probe near the edge of the workspace is shortened, not refused).
        let len = (delta[0] * delta[0] + delta[1] * delta[1] + delta[2] * delta[2]).sqrt();
        let dir = if len > 0.0 { delta.map(|x| x / len) } else { [0.0; 3] };
        let reach = if len > 0.0 { self.reachable_along(i, lifted, dir, len, self.target(i)) } else { 0.0 };
        match self.move_tip(i, lifted, add(lifted, dir, reach), true)? {
            Moved::Touched(c) => Ok(Approach::Touch(c)),
            Moved::Arrived | Moved::Blocked => self.guarded_approach(i),
        }
    }

    fn sense(&mut self, finger: FingerId) -> Option<SensedContact> {
        if finger >= NUM_FINGERS {
            return None;
        }
        let c = self.sensed_contact(finger);
        self.last_sensed[finger] = c;
        c
    }
}
