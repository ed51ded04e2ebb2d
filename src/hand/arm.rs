//! The arm that presents the hand (`[arm]` in a scene): the pre-shape circle and the lift test.

use serde::{Deserialize, Serialize};

use crate::params::{check_range, ParamError, Validate};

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

impl Validate for ArmParams {
    /// Checks every range; keys are relative to `arm`.
    fn validate(&self) -> Result<(), ParamError> {
        check_range("open_radius", self.open_radius, 0.03, 0.06)?;
        check_range("grip_force", self.grip_force, 0.0, 20.0)
    }
}
