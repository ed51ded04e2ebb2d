//! Online learner parameters (`[learner]` in a scene).

use serde::{Deserialize, Serialize};

use crate::params::ParamError;

/// Online learner settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct LearnerParams {}

impl LearnerParams {
    /// Checks every range; keys are relative to `learner`.
    pub fn validate(&self) -> Result<(), ParamError> {
        Ok(())
    }
}
