//! Checked parameters: the error every `validate` returns, range helpers, and the type that
//! records that a check passed.
//!
//! Each module owns its parameter struct (`render::RenderParams`, …); the scene
//! composes them and prefixes the section name onto the key of any error. As in linfa
//! (`ParamGuard`), a function on a hot path takes any [`Guard`]: plain parameters are checked
//! on the call, [`Checked`] ones, made once per run from the checked scene, are not again.

use std::cell::RefCell;
use std::ops::Deref;

use thiserror::Error;

/// The ranges recorded so far, each as (dotted key, range).
type Ranges = Vec<(String, String)>;

thread_local! {
    /// While [`record_ranges`] runs: the section prefix and the ranges checked so far.
    static RECORDER: RefCell<Option<(String, Ranges)>> = const { RefCell::new(None) };
}

/// Runs `f` and returns, with its result, the range of every key the `check_*` helpers
/// checked meanwhile (dotted key, range as text): validation is the one place that knows the
/// ranges, so a printed scene shows exactly what is enforced.
pub fn record_ranges<T>(f: impl FnOnce() -> T) -> (T, Ranges) {
    RECORDER.with(|r| *r.borrow_mut() = Some((String::new(), Vec::new())));
    let out = f();
    let ranges = RECORDER.with(|r| r.borrow_mut().take()).map_or_else(Vec::new, |(_, v)| v);
    (out, ranges)
}

/// Runs the validation `f` of the section `name`: an error's key gets `name.` in front, and
/// the ranges [`record_ranges`] collects are named by the full key.
pub fn in_section(name: &str, f: impl FnOnce() -> Result<(), ParamError>) -> Result<(), ParamError> {
    let outer = RECORDER
        .with(|r| r.borrow_mut().as_mut().map(|(prefix, _)| std::mem::replace(prefix, format!("{prefix}{name}."))));
    let result = f().map_err(|e| e.within(name));
    if let Some(outer) = outer {
        RECORDER.with(|r| r.borrow_mut().as_mut().map(|(prefix, _)| *prefix = outer));
    }
    result
}

/// Notes the range `text` of `key` when [`record_ranges`] is running.
fn note(key: &str, text: impl FnOnce() -> String) {
    RECORDER.with(|r| {
        if let Some((prefix, ranges)) = r.borrow_mut().as_mut() {
            ranges.push((format!("{prefix}{key}"), text()));
        }
    });
}

/// Parameters with ranges to check.
pub trait Validate {
    /// Checks every key; the error names the key (relative to its section) and the problem.
    fn validate(&self) -> Result<(), ParamError>;
}

/// Parameters `T` that passed [`Validate::validate`]: only [`Checked::new`] makes one, so
/// holding one is the proof; read-only (it dereferences to `T`).
#[derive(Debug, Clone, PartialEq)]
pub struct Checked<T>(T);

impl<T: Validate> Checked<T> {
    /// Checks `params` once.
    pub fn new(params: T) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self(params))
    }
}

impl<T> Checked<T> {
    /// The parameters, giving up the proof.
    pub fn into_inner(self) -> T {
        self.0
    }
}

impl<T> Deref for Checked<T> {
    type Target = T;

    fn deref(&self) -> &T {
        &self.0
    }
}

/// Parameters of type `T` as a function receives them: [`Checked`] ones pass as they are,
/// plain ones are checked on every call.
pub trait Guard<T> {
    /// The parameters, checked (again, unless they already were).
    fn checked(&self) -> Result<&T, ParamError>;

    /// The parameters as they are, checked or not (for reporting what failed).
    fn unchecked(&self) -> &T;
}

impl<T: Validate> Guard<T> for T {
    fn checked(&self) -> Result<&T, ParamError> {
        self.validate()?;
        Ok(self)
    }

    fn unchecked(&self) -> &T {
        self
    }
}

impl<T> Guard<T> for Checked<T> {
    fn checked(&self) -> Result<&T, ParamError> {
        Ok(&self.0)
    }

    fn unchecked(&self) -> &T {
        &self.0
    }
}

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
    note(key, || format!("[{}, {}]", fmt_number(lo), fmt_number(hi)));
    if !value.is_finite() || value < lo || value > hi {
        let (lo, hi, value) = (fmt_number(lo), fmt_number(hi), fmt_number(value));
        return Err(ParamError::new(key, format!("must be in [{lo}, {hi}], got {value}")));
    }
    Ok(())
}

/// Checks `value > 0` (and finiteness) for the parameter `key`.
pub fn check_positive(key: &str, value: f64) -> Result<(), ParamError> {
    note(key, || "> 0".into());
    if !value.is_finite() || value <= 0.0 {
        return Err(ParamError::new(key, format!("must be a positive number, got {}", fmt_number(value))));
    }
    Ok(())
}

/// Checks `value >= 0` (and finiteness) for the real parameter `key` (an
/// integer count is checked with [`check_int_range`]: it is never negative).
pub fn check_non_negative(key: &str, value: f64) -> Result<(), ParamError> {
    note(key, || ">= 0".into());
    if !value.is_finite() || value < 0.0 {
        return Err(ParamError::new(key, format!("must be zero or positive, got {}", fmt_number(value))));
    }
    Ok(())
}

/// Checks `lo <= value <= hi` for the integer parameter `key`.
pub fn check_int_range(key: &str, value: u64, lo: u64, hi: u64) -> Result<(), ParamError> {
    note(key, || format!("integer in [{lo}, {hi}]"));
    if value < lo || value > hi {
        return Err(ParamError::new(key, format!("must be an integer in [{lo}, {hi}], got {value}")));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    /// Parameters that count their checks.
    #[derive(Debug)]
    struct Counted<'a>(f64, &'a Cell<u32>);

    impl Validate for Counted<'_> {
        fn validate(&self) -> Result<(), ParamError> {
            self.1.set(self.1.get() + 1);
            check_positive("x", self.0)
        }
    }

    #[test]
    fn checked_parameters_are_checked_once_and_plain_ones_on_every_call() {
        let calls = Cell::new(0);
        let checked = Checked::new(Counted(1.0, &calls)).unwrap();
        for _ in 0..3 {
            assert_eq!(checked.checked().unwrap().0, 1.0);
        }
        assert_eq!(calls.get(), 1);
        let plain = Counted(1.0, &calls);
        for _ in 0..3 {
            assert!(plain.checked().is_ok());
        }
        assert_eq!(calls.get(), 4);
        let bad = Counted(f64::NAN, &calls);
        assert_eq!(bad.checked().unwrap_err().key, "x");
        assert!(Checked::new(Counted(-1.0, &calls)).is_err());
        assert!(bad.unchecked().0.is_nan());
    }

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

    #[test]
    fn ranges_are_recorded_with_their_section() {
        let (r, ranges) = record_ranges(|| {
            in_section("a", || {
                check_range("x", 0.5, 0.0, 1.0)?;
                in_section("b", || check_int_range("n", 3, 1, 10))
            })
        });
        assert_eq!(r, Ok(()));
        assert_eq!(ranges, [("a.x".to_string(), "[0, 1]".to_string()), ("a.b.n".into(), "integer in [1, 10]".into())]);
        assert_eq!(in_section("a", || check_positive("y", 0.0)).unwrap_err().key, "a.y");
    }
}
