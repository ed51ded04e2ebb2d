//! The binary's side of the command line (used by `main.rs` only, not part of the library):
//! the error a command ends with and its exit code, the printed results and the progress
//! bars. Everything the program prints goes through here.
pub mod output;
pub mod progress;
pub mod sweep;

use preshape::experiment::sweep::SweepError;
use preshape::experiment::ExperimentError;
use preshape::scene::SceneError;

/// Why the program stops without success.
#[derive(Debug, thiserror::Error)]
pub enum CliError {
    /// The scene could not be loaded (bad input).
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// The experiment failed (bad input or a failed run, as it says).
    #[error(transparent)]
    Experiment(#[from] ExperimentError),
    /// A sweep command failed (bad input or a failed run, as it says).
    #[error(transparent)]
    Sweep(#[from] SweepError),
    /// The worker pool could not be started.
    #[error("--threads: {0}")]
    Threads(String),
    /// A result could not be written to stdout.
    #[error("stdout: {0}")]
    Stdout(std::io::Error),
    /// A result could not be encoded for printing.
    #[error("encoding the result: {0}")]
    Encode(String),
    /// The reader of stdout went away (`preshape … | head`): stop quietly, successfully.
    #[error("stdout closed")]
    ClosedPipe,
}

impl CliError {
    /// The exit code: 0 for a closed pipe, 2 for bad input, 1 for a failed run.
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::ClosedPipe => 0,
            Self::Scene(_) => 2,
            Self::Experiment(e) if e.is_bad_input() => 2,
            Self::Sweep(e) if e.is_bad_input() => 2,
            Self::Experiment(_) | Self::Sweep(_) | Self::Threads(_) | Self::Stdout(_) | Self::Encode(_) => 1,
        }
    }
}
