//! Haptic controller parameters (`[controller]` in a scene).

use serde::{Deserialize, Serialize};

use crate::params::ParamError;

/// Haptic controller settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerParams {}

impl ControllerParams {
    /// Checks every range; keys are relative to `controller`.
    pub fn validate(&self) -> Result<(), ParamError> {
        Ok(())
    }
}
