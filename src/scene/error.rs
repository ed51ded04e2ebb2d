//! Why a scene could not be loaded: always names the file and, where there is one, the key.

use thiserror::Error;

/// A scene that could not be read, parsed, overridden or validated.
#[derive(Debug, Error)]
pub enum SceneError {
    /// The file could not be read.
    #[error("{file}: cannot read scene: {source}")]
    Read {
        /// The scene file.
        file: String,
        /// The I/O error.
        source: std::io::Error,
    },
    /// The TOML is malformed or has a key of the wrong type or an unknown key.
    #[error("{file}: {message}")]
    Parse {
        /// The scene file.
        file: String,
        /// The parser's message (with line, column and key).
        message: String,
    },
    /// A `--set KEY=VALUE` override is malformed or names no scene key.
    #[error("--set {key}: {problem}")]
    Override {
        /// The dotted key given.
        key: String,
        /// What is wrong.
        problem: String,
    },
    /// A mesh file of `objects.mesh` cannot be read or used (not closed, not a 2-manifold,
    /// flat, malformed).
    #[error("{mesh}: objects.mesh: {problem} (scene {file})")]
    Mesh {
        /// The scene file.
        file: String,
        /// The mesh file.
        mesh: String,
        /// What is wrong.
        problem: String,
    },
    /// A value is out of range, inconsistent or of the wrong shape.
    #[error("{}", invalid_message(file, key, problem, *set))]
    Invalid {
        /// The scene file.
        file: String,
        /// The dotted key.
        key: String,
        /// What is wrong.
        problem: String,
        /// Whether a `--set` override gave the value.
        set: bool,
    },
}

fn invalid_message(file: &str, key: &str, problem: &str, set: bool) -> String {
    if set {
        format!("--set {key}: {problem} (scene {file})")
    } else {
        format!("{file}: {key}: {problem}")
    }
}
