//! Why an experiment failed, as a typed value: the binary decides how to show it and which
//! exit code it means ([`ExperimentError::is_bad_input`]).

use super::inputs::ImageInputError;
use super::output::OutputError;
use crate::hand::HandError;
use crate::params::ParamError;
use crate::reach::ReachError;
use crate::vision::VisionError;

/// Why an experiment could not run or finish.
#[derive(Debug, thiserror::Error)]
pub enum ExperimentError {
    /// The hand model could not be loaded or placed (bad input).
    #[error(transparent)]
    Hand(#[from] HandError),
    /// A grasp could not be simulated (a failed run).
    #[error("grasp: {0}")]
    Grasp(HandError),
    /// A section of the scene cannot build its stage (bad input): the key is dotted.
    #[error("{0}")]
    Params(ParamError),
    /// An input image could not be used (bad input).
    #[error(transparent)]
    Image(#[from] ImageInputError),
    /// An input image cannot be measured (bad input).
    #[error("{file}: {source}")]
    Vision {
        /// The image file, or what the image is.
        file: String,
        /// Why.
        source: VisionError,
    },
    /// `learn --resume` does not match the state in `--out` (bad input).
    #[error(transparent)]
    Resume(#[from] ResumeError),
    /// An output could not be written: bad input when the location is unusable
    /// (not a regular file or directory, locked, not writable), a failed run otherwise.
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A value could not be encoded as JSON (a failed run).
    #[error("encoding {what}: {source}")]
    Encode {
        /// What was being encoded.
        what: &'static str,
        /// The encoder's reason.
        source: serde_json::Error,
    },
    /// A request outside what the command accepts (bad input).
    #[error("{0}")]
    Argument(String),
    /// The grasp-point classifier could not be trained (a failed run) or does not fit the
    /// scene (bad input).
    #[error(transparent)]
    Reach(#[from] ReachError),
    /// A saved grasp-point classifier could not be read (bad input).
    #[error("{file}: {problem}")]
    ReachModel {
        /// The model file.
        file: String,
        /// Why it cannot be used.
        problem: String,
    },
}

impl ExperimentError {
    /// Whether the input was at fault (the caller's exit code 2) rather than the run (1).
    pub fn is_bad_input(&self) -> bool {
        match self {
            Self::Hand(_) | Self::Params(_) | Self::Image(_) | Self::Vision { .. } | Self::Resume(_) => true,
            Self::Argument(_) | Self::ReachModel { .. } => true,
            Self::Reach(e) => matches!(e, ReachError::Mismatch(_)),
            Self::Output(e) => e.is_bad_input(),
            Self::Grasp(_) | Self::Encode { .. } => false,
        }
    }

    /// A section's parameter error with the section's name in front of its key.
    pub fn params(section: &str, e: ParamError) -> Self {
        Self::Params(e.within(section))
    }
}

/// Why a run cannot be resumed (exit code 2).
#[derive(Debug, thiserror::Error)]
pub enum ResumeError {
    /// The checkpoint cannot be read or is not one.
    #[error("--resume: {file}: {reason}")]
    Unreadable {
        /// `learner.json`.
        file: String,
        /// Why.
        reason: String,
    },
    /// The state belongs to another run.
    #[error("--resume: {out} was made with {what}")]
    Mismatch {
        /// The output folder.
        out: String,
        /// What differs.
        what: String,
    },
    /// The run would get shorter.
    #[error("--resume: {out} already holds {done} episodes; --episodes {asked} would shrink the run")]
    Shrink {
        /// The output folder.
        out: String,
        /// Episodes in the state.
        done: u64,
        /// Episodes asked for.
        asked: u64,
    },
    /// Log and checkpoint disagree in a way no interruption produces.
    #[error("--resume: {log}: {reason}")]
    Inconsistent {
        /// `episodes.jsonl`.
        log: String,
        /// What disagrees.
        reason: String,
    },
}
