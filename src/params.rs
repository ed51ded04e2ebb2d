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

/// A number as a message shows it: in exponent notation when very large or
/// very small (`1e308`, not 309 digits).
pub fn fmt_number(x: f64) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e6).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Checks `lo <= value <= hi` (and finiteness) for the parameter `key`.
pub fn check_range(key: &str, value: f64, lo: f64, hi: f64) -> Result<(), ParamError> {
    if !value.is_finite() || value < lo || value > hi {
        let (lo, hi, value) = (fmt_number(lo), fmt_number(hi), fmt_number(value));
        return Err(ParamError::new(key, format!("must be in [{lo}, {hi}], got {value}")));
    }
    Ok(())
}

/// Checks `value > 0` (and finiteness) for the parameter `key`.
pub fn check_positive(key: &str, value: f64) -> Result<(), ParamError> {
    if !value.is_finite() || value <= 0.0 {
        return Err(ParamError::new(key, format!("must be a positive number, got {}", fmt_number(value))));
    }
    Ok(())
}

/// Checks `value >= 0` (and finiteness) for the real parameter `key` (an
/// integer count is checked with [`check_int_range`]: it is never negative).
pub fn check_non_negative(key: &str, value: f64) -> Result<(), ParamError> {
    if !value.is_finite() || value < 0.0 {
        return Err(ParamError::new(key, format!("must be zero or positive, got {}", fmt_number(value))));
    }
    Ok(())
}

/// Checks `lo <= value <= hi` for the integer parameter `key`.
pub fn check_int_range(key: &str, value: u64, lo: u64, hi: u64) -> Result<(), ParamError> {
    if value < lo || value > hi {
        return Err(ParamError::new(key, format!("must be an integer in [{lo}, {hi}], got {value}")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn range_helpers_reject_non_finite_and_out_of_range_values() {
        assert!(check_range("k", f64::NAN, 0.0, 1.0).is_err());
        assert!(check_range("k", 1e308, 0.0, 1.0).is_err());
        assert!(check_range("k", 0.5, 0.0, 1.0).is_ok());
        assert_eq!(check_range("k", 1e308, 0.0, 1.0).unwrap_err().problem, "must be in [0, 1], got 1e308");
        assert!(check_non_negative("k", -0.0).is_ok());
        assert!(check_non_negative("k", f64::INFINITY).is_err());
        assert!(check_int_range("k", 0, 1, 10).is_err());
        assert!(check_int_range("k", u64::MAX, 1, 10).unwrap_err().problem.contains("18446744073709551615"));
        assert!(check_int_range("k", 10, 1, 10).is_ok());
    }
}
