//! The cheap mode model of a feature that cannot be chosen yet: its offset mode over a
//! uniform background, in O(N).

use std::f64::consts::TAU;

use super::mixture::{finish, CircularData as Data, Component, Mixture};
use super::von_mises::a_inverse;

/// `x.floor() as isize` without the libm call (the baseline x86-64 target has no rounding
/// instruction): the truncation, one lower for negative non-integers; identical for every x
/// (NaN → 0, saturating at both ends).
#[inline]
fn floor_isize(x: f64) -> isize {
    let t = x as isize;
    if (t as f64) > x {
        t.saturating_sub(1)
    } else {
        t
    }
}

/// A cheap mode-seeking model, O(N): the densest 30° arc of a 36-bin circular histogram,
/// refined by two mean shifts over the points within ±`half_window` of it, becomes one
/// concentrated component (weight = its share of the points, κ = A⁻¹ of their R̄); the rest
/// is a uniform (κ = 0) component. Used for features that cannot be chosen yet, so that they
/// keep recording sensible predictions (the offset mode, as k* of a full fit would give)
/// without paying for EM. Its `log_likelihood` and `icl` are not evaluated (left at 0): that
/// pass would cost more than the model itself, and nothing selects among lazy models.
pub fn mode_model(data: &Data, half_window: f64, kappa_max: f64) -> Option<Mixture> {
    if data.is_empty() || data.total <= 0.0 {
        return None;
    }
    const B: usize = 36;
    let mut hist = [0.0; B];
    for i in 0..data.len() {
        let b = floor_isize((data.angles[i] + std::f64::consts::PI) / TAU * B as f64).rem_euclid(B as isize);
        hist[b as usize] += data.w[i];
    }
    let peak = (0..B)
        .max_by(|&x, &y| {
            let s = |j: usize| hist[(j + B - 1) % B] + hist[j] + hist[(j + 1) % B];
            s(x).total_cmp(&s(y)).then(y.cmp(&x))
        })
        .unwrap_or(0);
    let mut mu = -std::f64::consts::PI + (peak as f64 + 0.5) * TAU / B as f64;
    let cos_w = half_window.cos();
    let (mut inside, mut r) = (0.0, 1.0);
    for _ in 0..2 {
        let (mc, ms) = (mu.cos(), mu.sin());
        let (mut c, mut s, mut n) = (0.0, 0.0, 0.0);
        for i in 0..data.len() {
            if data.cos[i] * mc + data.sin[i] * ms >= cos_w {
                c += data.w[i] * data.cos[i];
                s += data.w[i] * data.sin[i];
                n += data.w[i];
            }
        }
        if n <= 0.0 {
            break;
        }
        mu = s.atan2(c);
        inside = n;
        r = ((c * c + s * s).sqrt() / n).min(1.0);
    }
    let share = (inside / data.total).clamp(1e-12, 1.0);
    let mut comps = vec![Component { weight: share, mu, kappa: a_inverse(r).min(kappa_max) }];
    if share < 1.0 {
        comps.push(Component { weight: 1.0 - share, mu: 0.0, kappa: 0.0 });
    }
    let mut m = finish(comps, 0.0, 0.0, data.total);
    m.icl = 0.0;
    Some(m)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fast floor agrees with `f64::floor` everywhere, including the edges.
    #[test]
    fn floor_isize_matches_floor() {
        let edge = [0.0, -0.0, 0.5, -0.5, 1.0, -1.0, 35.999999, -1e-300, 1e300, -1e300, 9.3e18, -9.3e18];
        let special = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY, f64::MAX, f64::MIN, f64::EPSILON];
        for &x in edge.iter().chain(&special) {
            assert_eq!(floor_isize(x), x.floor() as isize, "{x}");
        }
        let mut x = -100.0;
        while x < 100.0 {
            assert_eq!(floor_isize(x), x.floor() as isize, "{x}");
            x += 0.013;
        }
    }
}
