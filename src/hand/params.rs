//! Hand parameters (`[hand]` in a scene).

use serde::{Deserialize, Serialize};

use crate::params::{check_range, ParamError};

/// Parameters of the simulated hand and its fingertip sensors.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HandParams {
    /// Coulomb friction coefficient of the fingertips (μ_sim).
    pub fingertip_friction: f64,
}

impl Default for HandParams {
    fn default() -> Self {
        Self { fingertip_friction: 0.5 }
    }
}

impl HandParams {
    /// Checks every range; keys are relative to `hand`.
    pub fn validate(&self) -> Result<(), ParamError> {
        check_range("fingertip_friction", self.fingertip_friction, 0.0, 2.0)
    }
}
