//! Hand parameters (`[hand]` in a scene).

use serde::{Deserialize, Serialize};

use crate::params::{check_positive, check_range, ParamError};

/// Parameters of the simulated hand, its motors and its fingertip sensors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HandParams {
    /// Coulomb friction coefficient of the fingertips (μ_sim): the effective fingertip–object friction.
    pub fingertip_friction: f64,
    /// Whether the fingertip sensors add noise (off for exact tests).
    pub sensor_noise: bool,
    /// Standard deviation of the sensed contact point, per axis (m); ALGORITHMS.md §2: ~1 mm.
    pub noise_position: f64,
    /// Standard deviation of the sensed normal's direction (degrees); ALGORITHMS.md §2: ~3°.
    pub noise_normal_deg: f64,
    /// Relative standard deviation of the sensed normal force; ALGORITHMS.md §2: ~5 %.
    pub noise_force: f64,
    /// Normal force that ends a guarded approach (N), f_touch.
    pub touch_force: f64,
    /// Longest fingertip travel of one guarded approach before it reports a miss (m).
    pub travel_limit: f64,
    /// Fingertip speed of the final, physically simulated part of an approach (m/s).
    pub approach_speed: f64,
    /// Gap to the object at which the approach hands over from free-space motion to simulation (m).
    pub contact_gap: f64,
    /// Distance a probe lifts the fingertip off the surface before moving tangentially (m).
    pub probe_retract: f64,
    /// Position-motor stiffness of every joint (N·m/rad, `MotorModel::ForceBased`).
    pub motor_stiffness: f64,
    /// Position-motor damping of every joint (N·m·s/rad).
    pub motor_damping: f64,
    /// Bound on each joint motor's torque (N·m).
    pub motor_max_torque: f64,
    /// Simulation time step (s).
    pub dt: f64,
    /// Constraint-solver iterations per step.
    pub solver_iterations: usize,
    /// Longest simulated time of one approach before it gives up (s), a safety bound.
    pub max_approach_time: f64,
}

impl Default for HandParams {
    fn default() -> Self {
        Self {
            fingertip_friction: 0.5,
            sensor_noise: true,
            noise_position: 0.001,
            noise_normal_deg: 3.0,
            noise_force: 0.05,
            touch_force: 0.2,
            travel_limit: 0.06,
            approach_speed: 0.05,
            contact_gap: 0.0005,
            probe_retract: 0.003,
            motor_stiffness: 5.0,
            motor_damping: 0.05,
            motor_max_torque: 0.5,
            dt: 0.002,
            solver_iterations: 4,
            max_approach_time: 0.2,
        }
    }
}

impl HandParams {
    /// The same parameters with sensor noise switched off (exact tests).
    pub fn noiseless(mut self) -> Self {
        self.sensor_noise = false;
        self
    }

    /// Checks every range; keys are relative to `hand`.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("fingertip_friction", self.fingertip_friction, 0.0, 2.0)?;
        check_range("noise_position", self.noise_position, 0.0, 0.01)?;
        check_range("noise_normal_deg", self.noise_normal_deg, 0.0, 30.0)?;
        check_range("noise_force", self.noise_force, 0.0, 0.5)?;
        check_range("touch_force", self.touch_force, 0.01, 5.0)?;
        check_range("travel_limit", self.travel_limit, 0.005, 0.1)?;
        check_range("approach_speed", self.approach_speed, 0.001, 0.5)?;
        check_range("contact_gap", self.contact_gap, 0.0, 0.01)?;
        check_range("probe_retract", self.probe_retract, 0.0005, 0.02)?;
        check_positive("motor_stiffness", self.motor_stiffness)?;
        check_range("motor_damping", self.motor_damping, 0.0, 10.0)?;
        check_positive("motor_max_torque", self.motor_max_torque)?;
        check_range("dt", self.dt, 1e-4, 0.005)?;
        check_range("solver_iterations", self.solver_iterations as f64, 1.0, 64.0)?;
        check_range("max_approach_time", self.max_approach_time, 0.01, 5.0)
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
    }
}
