//! Metric parameters (`[metrics]` in a scene).

use serde::{Deserialize, Serialize};

use crate::params::{check_int_range, check_range, ParamError};

/// How outcomes are classified in summaries and histograms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct MetricsParams {
    /// A grasp is good when μ0 is below this (the papers' 0.35).
    pub good_mu0: f64,
    /// A grasp is long when it took at least this many probes.
    pub long_probes: u32,
    /// Object displacement during the grasp above which an episode is flagged (m).
    pub max_object_shift: f64,
    /// Window of the rolling means in learning curves (episodes).
    pub curve_window: u32,
}

impl Default for MetricsParams {
    fn default() -> Self {
        Self { good_mu0: 0.35, long_probes: 20, max_object_shift: 0.01, curve_window: 50 }
    }
}

impl MetricsParams {
    /// Checks every range; keys are relative to `metrics`.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("good_mu0", self.good_mu0, 0.0, 10.0)?;
        check_int_range("long_probes", self.long_probes as u64, 1, 1000)?;
        check_range("max_object_shift", self.max_object_shift, 0.0, 0.2)?;
        check_int_range("curve_window", self.curve_window as u64, 1, 100_000)
    }
}

/// How the arm presents the hand (`[arm]` in a scene): the pre-shape circle and the lift test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ArmParams {
    /// Radius of the open pre-shape circle around the grasp centre (m); outside every object.
    pub open_radius: f64,
    /// Run the lift test after each grasp that reached a grasp configuration.
    pub lift_test: bool,
    /// Grip force of the lift test's squeeze along the sensed normals (N).
    pub grip_force: f64,
}

impl Default for ArmParams {
    fn default() -> Self {
        Self { open_radius: 0.05, lift_test: true, grip_force: 2.0 }
    }
}

impl ArmParams {
    /// Checks every range; keys are relative to `arm`.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("open_radius", self.open_radius, 0.03, 0.06)?;
        check_range("grip_force", self.grip_force, 0.0, 20.0)
    }
}
