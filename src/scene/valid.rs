//! The checked scene: a [`Scene`] whose every section passed validation, once.
//!
//! A [`ValidScene`] can only be made by [`Scene::check`] (or by loading a scene file, which
//! checks), so code that takes one never validates again: the renderer, the learner and the
//! experiments are built from it once per run, and nothing on the per-image or per-grasp path
//! re-runs a `validate`.

use std::ops::Deref;

use serde::Serialize;

use super::schema::Scene;
use crate::params::ParamError;

/// A scene that passed [`Scene::validate`]; read-only (it dereferences to the [`Scene`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(transparent)]
pub struct ValidScene(Scene);

impl Scene {
    /// Validates every section and returns the checked scene; the error's key is dotted.
    pub fn check(self) -> Result<ValidScene, ParamError> {
        self.validate()?;
        Ok(ValidScene(self))
    }
}

impl ValidScene {
    /// The checked scene's values.
    pub fn scene(&self) -> &Scene {
        &self.0
    }

    /// The scene itself, giving up the proof that it is valid.
    pub fn into_inner(self) -> Scene {
        self.0
    }
}

impl Deref for ValidScene {
    type Target = Scene;

    fn deref(&self) -> &Scene {
        &self.0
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
    }
}
