//! The typed scene: one section per module, each validated by its own params type.

use serde::{Deserialize, Serialize};

use crate::grading::MetricsParams;
use crate::hand::{ArmParams, HandParams};
use crate::haptics::ControllerParams;
use crate::learn::LearnerParams;
use crate::object::ObjectParams;
use crate::params::{in_section, ParamError, Validate};
use crate::reach::ReachParams;
use crate::render::RenderParams;
use crate::vision::VisionParams;

/// A complete, typed scene. Every section and key has a default, so a scene
/// file states only what differs; unknown keys are rejected.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(deny_unknown_fields, default)]
pub struct Scene {
    /// A short name for reports.
    pub name: String,
    /// What a scene is for, in a sentence.
    pub description: String,
    /// Object distributions.
    pub objects: ObjectParams,
    /// The hand and its sensors.
    pub hand: HandParams,
    /// How the arm presents the hand.
    pub arm: ArmParams,
    /// The haptic controller.
    pub controller: ControllerParams,
    /// The overhead renderer.
    pub render: RenderParams,
    /// The feature space.
    pub vision: VisionParams,
    /// The online learner.
    pub learner: LearnerParams,
    /// Outcome classification.
    pub metrics: MetricsParams,
    /// The reach cue: oblique cameras, grasp-point classifier, triangulation.
    pub reach: ReachParams,
}

impl Scene {
    /// Validates every section; the error's key is the full dotted key.
    pub fn validate(&self) -> Result<(), ParamError> {
        in_section("objects", || self.objects.validate())?;
        in_section("hand", || self.hand.validate())?;
        in_section("arm", || self.arm.validate())?;
        in_section("controller", || self.controller.validate())?;
        in_section("render", || self.render.validate())?;
        in_section("vision", || self.vision.validate())?;
        in_section("learner", || self.learner.validate())?;
        in_section("metrics", || self.metrics.validate())?;
        in_section("reach", || self.reach.validate())
    }
}
