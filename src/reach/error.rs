//! Errors of the reach cue.

use thiserror::Error;

/// What can go wrong training or applying the grasp-point classifier.
#[derive(Debug, Error)]
pub enum ReachError {
    /// The training set cannot be fitted (empty, one class, singular).
    #[error("training the grasp-point classifier: {0}")]
    Training(String),
    /// A saved classifier does not fit this scene (dimension, patch or stride).
    #[error("the grasp-point classifier does not fit this scene: {0}")]
    Mismatch(String),
}
