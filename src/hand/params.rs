//! Hand parameters (`[hand]` in a scene).

use serde::{Deserialize, Serialize};

use crate::params::{check_range, ParamError, Validate};

/// Parameters of the simulated hand, its motors and its fingertip sensors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HandParams {
    /// Coulomb friction coefficient of the fingertips (μ_sim): the effective fingertip–object friction.
    pub fingertip_friction: f64,
    /// Whether the fingertip sensors add noise (off for exact tests).
    pub sensor_noise: bool,
    /// Standard deviation of the sensed contact point, per axis (m); docs/algorithms.md §2: ~1 mm.
    pub noise_position: f64,
    /// Standard deviation of the sensed normal's direction (degrees); docs/algorithms.md §2: ~3°.
    pub noise_normal_deg: f64,
    /// Relative standard deviation of the sensed normal force; docs/algorithms.md §2: ~5 %.
    pub noise_force: f64,
    /// Normal force that ends a guarded approach (N), f_touch. docs/algorithms.md §2 says ≈0.2 N and
    /// that it must not push the object around; the lightest objects (≈35 g triangles) slide on
    /// the table (friction 0.5) at ≈0.17 N, so 0.2 N pushed them while the other fingers held
    /// with only `hold_force`: measured (piater2001, 120 episodes, seeds 1–3) > 2 mm shifts in
    /// 3.3 / 7.1 / 4.6 % of grasps at 0.2 N and 2.5 / 3.3 / 4.6 % at 0.12 N.
    pub touch_force: f64,
    /// Longest fingertip travel of one guarded approach before it reports a miss (m).
    pub travel_limit: f64,
    /// Fingertip speed of the final, physically simulated part of an approach (m/s).
    pub approach_speed: f64,
    /// Fingertip speed of free-space motions (m/s): the fast part of an approach, the probe's
    /// retract and tangential move. Every motion is simulated (the joint motors track a moving
    /// target), so a link that meets the object or the table on the way is stopped by physics.
    pub move_speed: f64,
    /// Distance before the planned touch at which an approach slows from `move_speed` to
    /// `approach_speed` (m). The plan uses the object's shape only for this speed profile; the
    /// touch itself is detected by the fingertip sensor.
    pub slowdown_distance: f64,
    /// Mean fingertip speed (m/s) of the pre-shape's unfolding: each placed fingertip's
    /// straight line from its parked height to its pre-shape point outside the object, a
    /// free-space motion of about 50 mm that ends before any contact (a smooth step, so the
    /// peak is 1.5× this). Faster than `move_speed`, which also paces motions beside the object.
    pub preshape_speed: f64,
    /// Largest joint speed of a pre-shape motion (rad/s).
    pub joint_speed: f64,
    /// Largest turning rate of the arm while it orients the palm for a pre-shape (rad/s).
    pub arm_turn_rate: f64,
    /// Time the motors get to settle after a pre-shape or retract motion (s).
    pub settle_time: f64,
    /// Distance a probe lifts the fingertip off the surface before moving tangentially (m).
    pub probe_retract: f64,
    /// Position-motor stiffness of every joint (N·m/rad, `MotorModel::ForceBased`).
    pub motor_stiffness: f64,
    /// Lower motor stiffness with which a touching fingertip presses (N·m/rad): force control
    /// through a compliant position target, so sub-0.1 mm contact offsets do not change the force much.
    pub press_stiffness: f64,
    /// Position-motor damping of every joint (N·m·s/rad).
    pub motor_damping: f64,
    /// Bound on each joint motor's torque (N·m).
    pub motor_max_torque: f64,
    /// Simulation time step (s).
    pub dt: f64,
    /// Constraint-solver iterations per step (rapier's substeps of its soft TGS solver) while
    /// the grip carries the object: the lift test's squeeze, raise and hold.
    pub solver_iterations: usize,
    /// Solver iterations (substeps) per step during the haptic search: the pre-shape, the
    /// guarded approaches and the probes, where the fingertips press with 0.1 N and carry
    /// nothing. Each substep recomputes every finger's multibody, so one substep halves the
    /// dominant cost. By measurement (README, "Physics speed") one substep leaves the search's
    /// figures (good rate, μ0, probes, penetration, object shift) within the seeds' spread,
    /// while the lift needs two: with one its two-finger held rate halves.
    pub search_solver_iterations: usize,
    /// rapier's PGS iterations inside each solver iteration (`num_internal_pgs_iterations`).
    /// With rapier's default of 1 (and 2 solver iterations), friction at a loaded, sticking
    /// contact creeps: three-finger grasps that the static prediction says hold slid a median
    /// 0.8 mm over the lift and hold, hiding the 0.5–2 mm slips of grasps that truly lack
    /// friction. With 4 the creep is about 0.1–0.2 mm, as with 8 solver iterations, at no
    /// measurable extra cost (the substeps, not the PGS sweeps, recompute the multibody).
    pub internal_pgs_iterations: usize,
    /// Natural frequency of the contact constraints (Hz), rapier's `contact_softness`. rapier's
    /// default (30 Hz, ζ = 10) is tuned for piles and lets an 8 mm fingertip sink ~3 mm into a
    /// prism at a 2 N grip. Measured at a 2 N grip with whole-hand contact (noise off, 54 grasps
    /// of cubes, triangles and cylinders, `tests/physics_contacts.rs`): 300 Hz, ζ = 1 sinks a
    /// median 0.04 mm but up to 2.3 mm in a two-finger triangle grasp; 1000 Hz, ζ = 1 (static
    /// 2000 Hz) a median 0.04 mm and at most 1 mm. The response is not monotone (100 Hz, ζ = 1 is
    /// worse than the default), so choose by measurement.
    pub contact_frequency: f64,
    /// Damping ratio of the contact constraints (rapier's `contact_softness`).
    pub contact_damping_ratio: f64,
    /// Natural frequency of contacts with a fixed body (the table), rapier's `static_contact_softness` (Hz).
    pub static_contact_frequency: f64,
    /// Longest simulated time of one approach before it gives up (s), a safety bound.
    pub max_approach_time: f64,
    /// Normal force a touching fingertip keeps pressing with after its approach (N).
    pub hold_force: f64,
    /// Height of the palm's finger bases above the object's top (m); the workspace needs 15–25 mm.
    pub palm_clearance: f64,
    /// Whether the phalanges (proximal and distal links) and the palm collide with the object.
    /// On by default (whole-hand contact): every link is a physical body, a link contact is
    /// sensed and reported (`GraspWorld::link_contacts`) and the motions treat it as described
    /// in `physical_hand`. Off is a simplification: the links pass through the object and only
    /// the fingertips touch it (they still collide with the table).
    pub phalanx_object_contacts: bool,
    /// Pin each finger's mount to the palm while the palm is still (`world::mounts`): a 3-dof
    /// multibody per finger instead of 9 during the search, half the cost of a search step and
    /// the same dynamics by every physical check, but off by default: trained and tested under
    /// changed light, the learner did worse with it over 16 seeds (docs/physics.md, "Pinned mounts").
    pub pin_mounts: bool,
    /// Let a finger the pre-shape parks (the third finger of a two-finger grasp) sleep while
    /// the palm is still (`world::parked`): its mount pinned to the palm and its links left to
    /// rapier's sleeping, so a two-finger step skips a third of the hand's multibody work. The
    /// grasps are the same bit for bit with it off (`tests/parked_fingers.rs`).
    pub sleep_parked_fingers: bool,
    /// Lift test: how far the arm raises the palm (m).
    pub lift_height: f64,
    /// Lift test: time to build up the grip force before lifting (s).
    pub squeeze_time: f64,
    /// Lift test: duration of the raise (s).
    pub lift_time: f64,
    /// Lift test: how long the raised grasp is held (s).
    pub hold_time: f64,
    /// Lift test: end the hold as soon as its outcome is decided (`world::lift_exit`): a slide
    /// fails it at once, a whole window at rest in the grip holds it. Off runs every lift for
    /// the full `hold_time`; `held` is the same either way (checked), the lift's other
    /// measurements then cover the lift up to its end.
    pub lift_early_exit: bool,
    /// Lift test: tangential stiffness with which a gripping fingertip holds its place (N/m);
    /// the normal force is the grip force itself (hybrid force/position control).
    pub grip_tangential_stiffness: f64,
    /// Lift test: tangential damping of a gripping fingertip (N·s/m).
    pub grip_tangential_damping: f64,
    /// Lift test: stiffness (N/m) with which the grip resists the motions its pushes leave free
    /// (`world::grip_modes`: a two-finger squeeze shifting along itself, a pinch turning about
    /// its vertex), acting along the pushes; 0 leaves them free. 200 N/m by measurement
    /// (docs/lift_friction.md): a fingertip 1 mm along such a motion changes its push by 0.2 N.
    pub grip_free_stiffness: f64,
    /// Lift test: the joint motors' own stiffness while they realise the grip torques (N·m/rad),
    /// re-anchored every step (see `physical_hand`), small so the normal force stays the grip force.
    pub grip_motor_stiffness: f64,
    /// Lift test: the joint motors' damping while gripping (N·m·s/rad); small for the same reason.
    pub grip_motor_damping: f64,
    /// Lift test: the largest slip of the object in the grip that still counts as held (m): the
    /// distance between a contact's material point on the object at lift start and that
    /// fingertip's contact at the end. 2 mm allows for the fingertips' rolling and the solver's
    /// residual creep (measured, piater2001 seed 1, μ_sim 0.8: grasps predicted to hold moved a
    /// median 0.2 mm in three-finger grasps and 1.0 mm in two-finger grasps, which swing about
    /// their contact axis), so "held" means held without sliding, the outcome `mu_lift` predicts.
    pub max_slip: f64,
    /// Lift test: the fastest sliding at a contact (m/s, averaged over 10 ms; `world::sliding`)
    /// that still counts as held. 20 mm/s by measurement (piater2001 and default, seed 1,
    /// μ_sim 0.15 and 0.8, 1,600 lifts): contacts `mu_lift` says stick read 4–9 mm/s (5th–95th
    /// percentile; the contact point's step-to-step jitter), three-finger grasps it says slide
    /// read 35 mm/s and up (5th percentile), a slip at the lift's acceleration peak that stops
    /// again after 1–2 mm shows only here, not in `max_slip`.
    pub max_sliding_speed: f64,
    /// Lift test: what counts as holding the object, and so what `mu_lift` predicts
    /// ([`LiftHold`]; `"rigid"` by default, `"swing"` the earlier, laxer rule).
    pub lift_hold: LiftHold,
    /// Lift test with `lift_hold = "rigid"`: the largest rotation of the object in the grip
    /// (degrees) that still counts as held. 2.6° by measurement (piater2001 and default, seeds
    /// 1–2, μ_sim 0.15–0.8): 98 % of the lifts predicted to hold that neither slid nor slipped
    /// turned less (2.59° of 2,285 lifts; the compliant grip's tilt at the lift's peak);
    /// two-finger grasps whose spin friction cannot carry the axial moment swing 40–150°. (By
    /// the same rule 5° while the fingertips' spin friction still let a stuck patch creep,
    /// `world::spin_friction`, and 3.3° before the grip stiffened its free motions.)
    pub max_lift_rotation_deg: f64,
    /// Radius a (m) of a fingertip's contact patch, which resists spin about the contact normal
    /// up to (3π/16) μ a f_n (soft-finger friction, `world::spin_friction`; 0 = point contacts).
    /// 3 mm is a soft elastomer pad on the 8 mm fingertip at the 2 N grip (Hertz, E ≈ 0.35 MPa).
    pub spin_patch_radius: f64,
}

/// What the lift test counts as holding the object (`hand.lift_hold`), and so which balance
/// `mu_lift` solves (docs/lift_friction.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LiftHold {
    /// The object is carried where it is in the grip (the default, the usual meaning of a
    /// stable grasp): it must also turn less than `max_lift_rotation_deg`, and `mu_lift` is the
    /// least friction with which the contacts, spin moments included, hold it rigidly.
    #[default]
    Rigid,
    /// A two-finger grasp may also hold by swinging about its contact axis until the centre of
    /// mass hangs below it: the rotation is not checked, and `mu_lift` is the smaller μ of the
    /// rigid and the swung balance.
    Swing,
}

impl Default for HandParams {
    fn default() -> Self {
        Self {
            fingertip_friction: 0.5,
            sensor_noise: true,
            noise_position: 0.001,
            noise_normal_deg: 3.0,
            noise_force: 0.05,
            touch_force: 0.12,
            travel_limit: 0.06,
            approach_speed: 0.05,
            move_speed: 0.2,
            slowdown_distance: 0.002,
            preshape_speed: 0.5,
            joint_speed: 15.0,
            arm_turn_rate: 20.0,
            settle_time: 0.01,
            probe_retract: 0.003,
            motor_stiffness: 5.0,
            press_stiffness: 1.0,
            motor_damping: 0.05,
            motor_max_torque: 0.5,
            dt: 0.002,
            solver_iterations: 2,
            search_solver_iterations: 1,
            internal_pgs_iterations: 4,
            contact_frequency: 1000.0,
            contact_damping_ratio: 1.0,
            static_contact_frequency: 2000.0,
            max_approach_time: 0.2,
            hold_force: 0.1,
            palm_clearance: 0.02,
            phalanx_object_contacts: true,
            pin_mounts: false,
            sleep_parked_fingers: true,
            lift_height: 0.05,
            squeeze_time: 0.04,
            lift_time: 0.15,
            hold_time: 0.3,
            lift_early_exit: true,
            grip_tangential_stiffness: 1000.0,
            grip_tangential_damping: 4.0,
            grip_free_stiffness: 200.0,
            grip_motor_stiffness: 1.0,
            grip_motor_damping: 0.002,
            max_slip: 0.002,
            max_sliding_speed: 0.02,
            lift_hold: LiftHold::Rigid,
            max_lift_rotation_deg: 2.6,
            spin_patch_radius: 0.003,
        }
    }
}

impl HandParams {
    /// The same parameters with sensor noise switched off (exact tests).
    pub fn noiseless(mut self) -> Self {
        self.sensor_noise = false;
        self
    }
}

impl Validate for HandParams {
    /// Checks every range; keys are relative to `hand`.
    fn validate(&self) -> Result<(), ParamError> {
        check_range("fingertip_friction", self.fingertip_friction, 0.0, 2.0)?;
        check_range("noise_position", self.noise_position, 0.0, 0.01)?;
        check_range("noise_normal_deg", self.noise_normal_deg, 0.0, 30.0)?;
        check_range("noise_force", self.noise_force, 0.0, 0.5)?;
        check_range("touch_force", self.touch_force, 0.01, 5.0)?;
        check_range("travel_limit", self.travel_limit, 0.005, 0.1)?;
        check_range("approach_speed", self.approach_speed, 0.001, 0.5)?;
        check_range("move_speed", self.move_speed, 0.001, 2.0)?;
        check_range("slowdown_distance", self.slowdown_distance, 0.0, 0.05)?;
        check_range("preshape_speed", self.preshape_speed, 0.001, 2.0)?;
        check_range("joint_speed", self.joint_speed, 0.1, 50.0)?;
        check_range("arm_turn_rate", self.arm_turn_rate, 0.1, 100.0)?;
        check_range("settle_time", self.settle_time, 0.0, 1.0)?;
        check_range("probe_retract", self.probe_retract, 0.0005, 0.02)?;
        check_range("motor_stiffness", self.motor_stiffness, 1e-3, 1e3)?;
        check_range("press_stiffness", self.press_stiffness, 1e-3, 1e3)?;
        check_range("motor_damping", self.motor_damping, 0.0, 10.0)?;
        check_range("motor_max_torque", self.motor_max_torque, 1e-3, 100.0)?;
        check_range("dt", self.dt, 1e-4, 0.005)?;
        check_range("solver_iterations", self.solver_iterations as f64, 1.0, 64.0)?;
        check_range("search_solver_iterations", self.search_solver_iterations as f64, 1.0, 64.0)?;
        check_range("internal_pgs_iterations", self.internal_pgs_iterations as f64, 1.0, 64.0)?;
        check_range("contact_frequency", self.contact_frequency, 1.0, 1e5)?;
        check_range("contact_damping_ratio", self.contact_damping_ratio, 0.0, 100.0)?;
        check_range("static_contact_frequency", self.static_contact_frequency, 1.0, 1e5)?;
        check_range("max_approach_time", self.max_approach_time, 0.01, 5.0)?;
        check_range("hold_force", self.hold_force, 0.0, 5.0)?;
        check_range("palm_clearance", self.palm_clearance, 0.015, 0.025)?;
        check_range("lift_height", self.lift_height, 0.0, 0.2)?;
        check_range("squeeze_time", self.squeeze_time, 0.0, 1.0)?;
        check_range("lift_time", self.lift_time, 0.01, 2.0)?;
        check_range("hold_time", self.hold_time, 0.0, 5.0)?;
        check_range("grip_tangential_stiffness", self.grip_tangential_stiffness, 0.0, 1e5)?;
        check_range("grip_tangential_damping", self.grip_tangential_damping, 0.0, 100.0)?;
        check_range("grip_free_stiffness", self.grip_free_stiffness, 0.0, 1e4)?;
        check_range("grip_motor_stiffness", self.grip_motor_stiffness, 1e-3, 1e3)?;
        check_range("grip_motor_damping", self.grip_motor_damping, 0.0, 10.0)?;
        check_range("max_slip", self.max_slip, 1e-5, 0.1)?;
        check_range("max_sliding_speed", self.max_sliding_speed, 1e-4, 10.0)?;
        check_range("max_lift_rotation_deg", self.max_lift_rotation_deg, 0.1, 90.0)?;
        check_range("spin_patch_radius", self.spin_patch_radius, 0.0, 0.02)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_bad_values_name_their_key() {
        assert!(HandParams::default().validate().is_ok());
        let p = HandParams { dt: 0.1, ..HandParams::default() };
        assert_eq!(p.validate().unwrap_err().key, "dt");
        let p = HandParams { touch_force: -1.0, ..HandParams::default() };
        assert_eq!(p.validate().unwrap_err().key, "touch_force");
        let p = HandParams { max_lift_rotation_deg: 0.0, ..HandParams::default() };
        assert_eq!(p.validate().unwrap_err().key, "max_lift_rotation_deg");
    }

    #[test]
    fn the_lift_hold_rule_reads_as_a_lowercase_word() {
        let p: HandParams = toml::from_str("lift_hold = \"swing\"").expect("parses");
        assert_eq!(p.lift_hold, LiftHold::Swing);
        assert_eq!(HandParams::default().lift_hold, LiftHold::Rigid);
        assert!(toml::from_str::<HandParams>("lift_hold = \"wobble\"").is_err());
    }
}
