//! The subcommands as library functions: each takes the validated scene and
//! its arguments, runs, writes its files and prints its result.

use std::path::Path;

use crate::scene::Scene;
use crate::world::Category;

/// Why a command failed: bad input (exit code 2) or a failed run (exit code 1).
#[derive(Debug, thiserror::Error)]
pub enum CommandError {
    /// The input was unusable: the message names the file, key and problem.
    #[error("{0}")]
    BadInput(String),
    /// The run itself failed (I/O, an internal error).
    #[error("{0}")]
    Run(String),
}

/// Options shared by every command.
#[derive(Debug, Clone, Default)]
pub struct RunOptions {
    /// Hide progress bars.
    pub quiet: bool,
    /// The scene file given, for reports (`None`: the embedded default).
    pub scene_file: Option<String>,
}

fn not_yet(name: &str) -> Result<(), CommandError> {
    Err(CommandError::Run(format!("`{name}` is not available in this build yet")))
}

/// `preshape grasp`.
#[allow(clippy::too_many_arguments)]
pub fn grasp(
    _scene: &Scene,
    _opts: &RunOptions,
    _object: Category,
    _fingers: u8,
    _azimuth_deg: Option<f64>,
    _seed: u64,
    _json: bool,
    _render: Option<&Path>,
) -> Result<(), CommandError> {
    not_yet("grasp")
}

/// `preshape haptic`.
pub fn haptic(_scene: &Scene, _opts: &RunOptions, _episodes: u64, _seed: u64, _out: &Path) -> Result<(), CommandError> {
    not_yet("haptic")
}

/// `preshape learn`.
pub fn learn(
    _scene: &Scene,
    _opts: &RunOptions,
    _episodes: u64,
    _seed: u64,
    _out: &Path,
    _resume: bool,
) -> Result<(), CommandError> {
    not_yet("learn")
}

/// `preshape compare`.
pub fn compare(
    _scene: &Scene,
    _opts: &RunOptions,
    _train: u64,
    _test: u64,
    _seed: u64,
    _out: &Path,
) -> Result<(), CommandError> {
    not_yet("compare")
}

/// `preshape render`.
pub fn render(
    _scene: &Scene,
    _opts: &RunOptions,
    _object: Option<Category>,
    _seed: u64,
    _count: u32,
    _out: &Path,
) -> Result<(), CommandError> {
    not_yet("render")
}

/// `preshape features`.
pub fn features(
    _scene: &Scene,
    _opts: &RunOptions,
    _image: &Path,
    _out: Option<&Path>,
    _json: bool,
) -> Result<(), CommandError> {
    not_yet("features")
}
