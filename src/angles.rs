//! Angles and order statistics: one wrap per range, named by it, and one median.
//!
//! Every module wraps angles with these two functions; they differ in their range only.

use std::f64::consts::{PI, TAU};

/// Wraps an angle to [0, 2π) (azimuths: of the hand, of a finger, of a feature).
///
/// `rem_euclid` can round a tiny negative angle up to exactly 2π; that case maps to 0.
pub fn wrap_0_2pi(angle: f64) -> f64 {
    let w = angle.rem_euclid(TAU);
    if w >= TAU {
        0.0
    } else {
        w
    }
}

/// Wraps an angle to (−π, π] (differences of angles, offsets).
///
/// An angle already in (−2π, 2π) skips the remainder (it is exact then); the result equals
/// wrapping `angle.rem_euclid(2π)` into (−π, π], bit for bit.
pub fn wrap_pm_pi(angle: f64) -> f64 {
    let r = if angle.abs() < TAU { angle } else { angle % TAU };
    let a = if r < 0.0 { r + TAU } else { r };
    if a > PI {
        a - TAU
    } else {
        a
    }
}

/// The median of `values` (sorted in place, by `total_cmp`); `None` when there are none.
/// An even count gives the mean of the two middle values.
pub fn median(values: &mut [f64]) -> Option<f64> {
    values.sort_by(f64::total_cmp);
    median_of_sorted(values)
}

/// The median of an ascending slice; `None` when it is empty.
pub fn median_of_sorted(sorted: &[f64]) -> Option<f64> {
    let n = sorted.len();
    match n {
        0 => None,
        _ if n % 2 == 1 => Some(sorted[n / 2]),
        _ => Some((sorted[n / 2 - 1] + sorted[n / 2]) / 2.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_wrap_lands_in_its_range() {
        for i in -2000..2000 {
            let a = i as f64 * 0.0137;
            let w = wrap_0_2pi(a);
            assert!((0.0..TAU).contains(&w), "{a} -> {w}");
            assert!(((w - a) / TAU - ((w - a) / TAU).round()).abs() < 1e-9);
            let v = wrap_pm_pi(a);
            assert!(v > -PI && v <= PI, "{a} -> {v}");
            assert!(((v - a) / TAU - ((v - a) / TAU).round()).abs() < 1e-9);
        }
        assert_eq!(wrap_0_2pi(-1e-300), 0.0);
        assert_eq!(wrap_pm_pi(-PI), PI);
        assert_eq!(wrap_pm_pi(PI), PI);
        assert!(wrap_pm_pi(f64::NAN).is_nan() && wrap_0_2pi(f64::NAN).is_nan());
    }

    #[test]
    fn medians() {
        assert_eq!(median(&mut []), None);
        assert_eq!(median(&mut [3.0, 1.0, 2.0]), Some(2.0));
        assert_eq!(median(&mut [4.0, 1.0, 2.0, 3.0]), Some(2.5));
        assert_eq!(median_of_sorted(&[1.0, 5.0]), Some(3.0));
    }
}
