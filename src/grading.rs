//! How outcomes are graded (`[metrics]` in a scene): the thresholds that call a grasp good,
//! long or disturbed, below the scene and the experiments that read them.

use serde::{Deserialize, Serialize};

use crate::params::{check_int_range, check_range, ParamError, Validate};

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
    /// Initial azimuths per finger class the exhaustive ceiling tries (`compare --ceiling`).
    pub exhaustive_azimuths: u32,
}

impl Default for MetricsParams {
    fn default() -> Self {
        Self { good_mu0: 0.35, long_probes: 20, max_object_shift: 0.01, curve_window: 50, exhaustive_azimuths: 12 }
    }
}

impl MetricsParams {
    /// Whether a grasp of friction need `mu0` (`None`: infinite) is good: μ0 < `good_mu0`.
    pub fn is_good(&self, mu0: Option<f64>) -> bool {
        mu0.is_some_and(|m| m < self.good_mu0)
    }
}

impl Validate for MetricsParams {
    /// Checks every range; keys are relative to `metrics`.
    fn validate(&self) -> Result<(), ParamError> {
        check_range("good_mu0", self.good_mu0, 0.0, 10.0)?;
        check_int_range("long_probes", self.long_probes as u64, 1, 1000)?;
        check_range("max_object_shift", self.max_object_shift, 0.0, 0.2)?;
        check_int_range("curve_window", self.curve_window as u64, 1, 100_000)?;
        check_int_range("exhaustive_azimuths", self.exhaustive_azimuths as u64, 1, 360)
    }
}
