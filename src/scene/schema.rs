//! The typed scene: one section per module, each validated by its own params type.

use serde::{Deserialize, Serialize};

use crate::grading::MetricsParams;
use crate::hand::{ArmParams, HandParams};
use crate::haptics::ControllerParams;
use crate::learn::LearnerParams;
use crate::params::ParamError;
use crate::render::RenderParams;
use crate::vision::VisionParams;
use crate::world::ObjectParams;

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
}

impl Scene {
    /// Validates every section; the error's key is the full dotted key.
    pub fn validate(&self) -> Result<(), ParamError> {
        self.objects.validate().map_err(|e| e.within("objects"))?;
        self.hand.validate().map_err(|e| e.within("hand"))?;
        self.arm.validate().map_err(|e| e.within("arm"))?;
        self.controller.validate().map_err(|e| e.within("controller"))?;
        self.render.validate().map_err(|e| e.within("render"))?;
        self.vision.validate().map_err(|e| e.within("vision"))?;
        self.learner.validate().map_err(|e| e.within("learner"))?;
        self.metrics.validate().map_err(|e| e.within("metrics"))
    }
}
