//! Why a hand could not be built: names the file, the element and the reason.

use crate::params::ParamError;

/// Why a hand could not be built: names the file, the element and the reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum HandError {
    /// The URDF file could not be read.
    #[error("{file}: cannot read the URDF: {reason}")]
    Io {
        /// The file.
        file: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The text is not well-formed URDF XML.
    #[error("{file}: malformed URDF: {reason}")]
    Xml {
        /// The file (or source name).
        file: String,
        /// The parser's reason.
        reason: String,
    },
    /// The URDF parses but does not describe the hand preshape needs.
    #[error("{file}: {element}: {reason}")]
    Model {
        /// The file (or source name).
        file: String,
        /// The element, e.g. `<link name="f1_tip">`.
        element: String,
        /// What is wrong or missing.
        reason: String,
    },
    /// The hand parameters are invalid.
    #[error("hand.{0}")]
    Params(ParamError),
    /// The object cannot be placed in the world.
    #[error("object: {0}")]
    Object(String),
}
