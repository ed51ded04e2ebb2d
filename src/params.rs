//! Checked parameters: the error every `validate` returns, and range helpers.
//!
//! Each module owns its parameter struct (`render::RenderParams`, …); the scene
//! composes them and prefixes the section name onto the key of any error.

use thiserror::Error;

/// A parameter that failed validation: the dotted key (relative to its section
/// until the scene prefixes it) and what is wrong with it.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{key}: {problem}")]
pub struct ParamError {
    /// Dotted key, e.g. `render.width`.
    pub key: String,
    /// Human-readable description of the problem.
    pub problem: String,
}

impl ParamError {
    /// A new error for `key`.
    pub fn new(key: impl Into<String>, problem: impl Into<String>) -> Self {
        Self { key: key.into(), problem: problem.into() }
    }

    /// The same error with `section.` put in front of the key.
    pub fn within(mut self, section: &str) -> Self {
        self.key = format!("{section}.{}", self.key);
        self
    }
}

/// Checks `lo <= value <= hi` (and finiteness) for the parameter `key`.
pub fn check_range(key: &str, value: f64, lo: f64, hi: f64) -> Result<(), ParamError> {
    if !value.is_finite() || value < lo || value > hi {
        return Err(ParamError::new(key, format!("must be in [{lo}, {hi}], got {value}")));
    }
    Ok(())
}

/// Checks `value > 0` (and finiteness) for the parameter `key`.
pub fn check_positive(key: &str, value: f64) -> Result<(), ParamError> {
    if !value.is_finite() || value <= 0.0 {
        return Err(ParamError::new(key, format!("must be a positive number, got {value}")));
    }
    Ok(())
}

/// Checks `value >= 0` (and finiteness) for the parameter `key`.
pub fn check_non_negative(key: &str, value: f64) -> Result<(), ParamError> {
    if !value.is_finite() || value < 0.0 {
        return Err(ParamError::new(key, format!("must be zero or positive, got {value}")));
    }
    Ok(())
}
