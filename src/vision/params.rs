//! Feature-space parameters (`[vision]` in a scene).

use serde::{Deserialize, Serialize};

use crate::params::ParamError;

/// Feature-space settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct VisionParams {}

impl VisionParams {
    /// Checks every range; keys are relative to `vision`.
    pub fn validate(&self) -> Result<(), ParamError> {
        Ok(())
    }
}
