//! Building a run's [`Pipeline`] from a checked scene, a hand model and a seed.

use std::path::Path;

use super::episode::Pipeline;
use super::error::ExperimentError;
use super::inputs::load_hand;
use crate::hand::HandModel;
use crate::render::Renderer;
use crate::scene::ValidScene;

/// The pipeline of `scene` and `seed` with the hand model at `urdf` (the embedded model when
/// `None`). The scene was checked when it was made, so nothing here validates it again.
pub fn pipeline<'a>(scene: &'a ValidScene, urdf: Option<&Path>, seed: u64) -> Result<Pipeline<'a>, ExperimentError> {
    let hand = match urdf {
        Some(path) => load_hand(path)?,
        None => HandModel::default_model(),
    };
    let renderer = Renderer::new(&scene.render).map_err(|e| ExperimentError::params("render", e))?;
    Ok(Pipeline { scene, hand, renderer, seed })
}
