//! Why a sweep command could not do its work.

use crate::experiment::output::OutputError;
use crate::experiment::ExperimentError;
use crate::scene::SceneError;

/// Why `sweep plan`, `sweep run` or `sweep merge` failed.
#[derive(Debug, thiserror::Error)]
pub enum SweepError {
    /// A command-line request that cannot be planned or run (bad input).
    #[error("{0}")]
    Argument(String),
    /// A grid point's scene does not load (bad input): names the file and the key.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// `plan.json` is missing, unreadable or from another version (bad input).
    #[error("{file}: {reason}")]
    Plan {
        /// The plan file.
        file: String,
        /// Why.
        reason: String,
    },
    /// A task's protocol failed (bad input or a failed run, as the inner error says).
    #[error("task {task}: {source}")]
    Task {
        /// The task index.
        task: usize,
        /// Why.
        source: ExperimentError,
    },
    /// Tasks of `sweep run --all` failed; their errors are in their folders' `failed.txt`.
    #[error("{} of {total} tasks failed: {}", failed.len(), list(failed))]
    Failed {
        /// The failed task indices.
        failed: Vec<usize>,
        /// Tasks in the plan.
        total: usize,
    },
    /// An output could not be read or written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

fn list(ids: &[usize]) -> String {
    let shown: Vec<String> = ids.iter().take(20).map(|i| i.to_string()).collect();
    if ids.len() > 20 {
        format!("{}, …", shown.join(", "))
    } else {
        shown.join(", ")
    }
}

impl SweepError {
    /// Whether the input was at fault (exit code 2) rather than the run (1).
    pub fn is_bad_input(&self) -> bool {
        match self {
            Self::Argument(_) | Self::Scene(_) | Self::Plan { .. } => true,
            Self::Task { source, .. } => source.is_bad_input(),
            Self::Output(e) => e.is_bad_input(),
            Self::Failed { .. } => false,
        }
    }
}
