//! The checked scene: a [`Scene`] whose every section passed validation, once.
//!
//! A [`ValidScene`] can only be made by [`Scene::check`] (or by loading a scene file, which
//! checks), so code that takes one never validates again: the renderer, the learner and the
//! experiments are built from it once per run, and the per-grasp and per-image paths
//! (`GraspWorld::new`, `run_grasp`, `Measurements::new`) receive its [`Checked`] sections,
//! which they take as they are.

use std::ops::Deref;

use serde::{Serialize, Serializer};

use super::schema::Scene;
use crate::hand::HandParams;
use crate::haptics::ControllerParams;
use crate::params::{Checked, ParamError};
use crate::vision::VisionParams;

/// A scene that passed [`Scene::validate`]; read-only (it dereferences to the [`Scene`]), with
/// the sections the per-grasp and per-image paths take as [`Checked`] parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidScene {
    scene: Scene,
    hand: Checked<HandParams>,
    controller: Checked<ControllerParams>,
    vision: Checked<VisionParams>,
}

impl Scene {
    /// Validates every section and returns the checked scene; the error's key is dotted.
    pub fn check(self) -> Result<ValidScene, ParamError> {
        self.validate()?;
        // The sections passed just now, so these checks cannot fail; they make the proofs.
        Ok(ValidScene {
            hand: Checked::new(self.hand.clone()).map_err(|e| e.within("hand"))?,
            controller: Checked::new(self.controller.clone()).map_err(|e| e.within("controller"))?,
            vision: Checked::new(self.vision.clone()).map_err(|e| e.within("vision"))?,
            scene: self,
        })
    }
}

impl ValidScene {
    /// The checked scene's values.
    pub fn scene(&self) -> &Scene {
        &self.scene
    }

    /// The scene itself, giving up the proof that it is valid.
    pub fn into_inner(self) -> Scene {
        self.scene
    }

    /// The scene with the prepared meshes of `objects.mesh` (read by the experiment's inputs;
    /// their geometry is checked where they are made, `object::mesh::mesh_template`).
    pub fn with_meshes(mut self, meshes: Vec<crate::object::mesh::MeshTemplate>) -> Self {
        self.scene.objects.meshes = meshes;
        self
    }

    /// Text that identifies the scene's content for fingerprints: its JSON, followed by the
    /// loaded meshes when it has any (their geometry is not part of the scene's own
    /// serialisation, so an edited mesh file changes this but not the scene file).
    pub fn identity_text(&self) -> Result<String, serde_json::Error> {
        let mut text = serde_json::to_string(&self.scene)?;
        if !self.scene.objects.meshes.is_empty() {
            text.push_str(&serde_json::to_string(&self.scene.objects.meshes)?);
        }
        Ok(text)
    }

    /// The hand section, checked: what `GraspWorld::new` takes without checking it again.
    pub fn checked_hand(&self) -> &Checked<HandParams> {
        &self.hand
    }

    /// The controller section, checked (`run_grasp`).
    pub fn checked_controller(&self) -> &Checked<ControllerParams> {
        &self.controller
    }

    /// The vision section, checked (`Measurements::new`).
    pub fn checked_vision(&self) -> &Checked<VisionParams> {
        &self.vision
    }
}

impl Deref for ValidScene {
    type Target = Scene;

    fn deref(&self) -> &Scene {
        &self.scene
    }
}

impl Serialize for ValidScene {
    /// Serialises as the plain scene (the checked sections are copies of its own).
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.scene.serialize(serializer)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_a_valid_scene_is_checked() {
        assert!(Scene::default().check().is_ok());
        let mut s = Scene::default();
        s.render.noise_sigma = f64::NAN;
        assert_eq!(s.check().unwrap_err().key, "render.noise_sigma");
        let v = Scene::default().check().unwrap();
        assert_eq!(**v.checked_hand(), v.scene().hand);
        assert_eq!(**v.checked_controller(), v.scene().controller);
        assert_eq!(**v.checked_vision(), v.scene().vision);
    }
}
