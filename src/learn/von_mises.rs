//! Circular statistics: the von Mises density, A(κ) = I1(κ)/I0(κ) and its
//! inverse, the Best–Fisher sampler, circular distance and mean.
//!
//! All Bessel values are exponentially scaled (`I_ν(κ) e^{-κ}`, pxfm's
//! `f_i0e`/`f_i1e`) so that κ in the thousands never overflows.

use std::f64::consts::{PI, TAU};

use rand::RngExt;

/// Wraps an angle to (−π, π] (the crate's one such wrap, [`crate::angles::wrap_pm_pi`]).
pub use crate::angles::wrap_pm_pi as wrap;

/// Circular distance |a − b| on the circle, in [0, π].
pub fn circular_distance(a: f64, b: f64) -> f64 {
    wrap(a - b).abs()
}

/// Distance between two hand azimuths of an `n`-fold symmetric grasp (2π/n-periodic), in
/// [0, π/n]: the distance to the nearest equivalent of `b`. `n = 1` is [`circular_distance`].
pub fn folded_distance(a: f64, b: f64, n: u32) -> f64 {
    let n = n.max(1) as f64;
    circular_distance(n * a, n * b) / n
}

/// Weighted circular mean and mean resultant length R̄ ∈ [0, 1].
///
/// Returns `(0, 0)` for empty or zero-weight data; `weights = None` means unit weights.
pub fn circular_mean(angles: &[f64], weights: Option<&[f64]>) -> (f64, f64) {
    let (mut c, mut s, mut w) = (0.0, 0.0, 0.0);
    for (i, &a) in angles.iter().enumerate() {
        let wi = weights.map_or(1.0, |ws| ws[i]);
        c += wi * a.cos();
        s += wi * a.sin();
        w += wi;
    }
    if w <= 0.0 {
        return (0.0, 0.0);
    }
    let r = ((c * c + s * s).sqrt() / w).min(1.0);
    (s.atan2(c), r)
}

/// ln(2π I0(κ)) computed through the scaled Bessel function: ln(2π) + ln(I0e(κ)) + κ.
pub fn log_normaliser(kappa: f64) -> f64 {
    TAU.ln() + pxfm::f_i0e(kappa).ln() + kappa
}

/// ln p_vM(θ | μ, κ) = κ cos(θ − μ) − ln(2π I0(κ)), written as κ(cos − 1) − ln(2π I0e(κ)).
pub fn log_density(theta: f64, mu: f64, kappa: f64) -> f64 {
    kappa * ((theta - mu).cos() - 1.0) - TAU.ln() - pxfm::f_i0e(kappa).ln()
}

/// The von Mises density p_vM(θ | μ, κ) = exp(κ cos(θ − μ)) / (2π I0(κ)) (docs/algorithms.md §7).
pub fn density(theta: f64, mu: f64, kappa: f64) -> f64 {
    log_density(theta, mu, kappa).exp()
}

/// A(κ) = I1(κ)/I0(κ), the mean resultant length of a von Mises(κ); A(0) = 0, A(∞) = 1.
pub fn a_ratio(kappa: f64) -> f64 {
    if kappa <= 0.0 {
        return 0.0;
    }
    if kappa < 1e-8 {
        return 0.5 * kappa;
    }
    pxfm::f_i1e(kappa) / pxfm::f_i0e(kappa)
}

/// dA/dκ = 1 − A/κ − A².
fn a_derivative(kappa: f64, a: f64) -> f64 {
    if kappa < 1e-8 {
        return 0.5;
    }
    1.0 - a / kappa - a * a
}

/// Fisher's (1993, §A.3) piecewise approximation of A⁻¹, the Newton start.
fn a_inverse_initial(r: f64) -> f64 {
    if r < 0.53 {
        2.0 * r + r.powi(3) + 5.0 * r.powi(5) / 6.0
    } else if r < 0.85 {
        -0.4 + 1.39 * r + 0.43 / (1.0 - r)
    } else {
        1.0 / (r.powi(3) - 4.0 * r * r + 3.0 * r)
    }
}

/// A⁻¹(r): the κ whose mean resultant length is `r` (the exact ML κ of one von Mises).
///
/// Fisher's approximation followed by safeguarded Newton steps on the scaled
/// Bessel ratio (bisection fallback inside a maintained bracket); relative
/// accuracy better than 1e-9 over κ ∈ [1e-3, 1e3]. Returns 0 for r ≤ 0 and
/// `f64::INFINITY` for r ≥ 1 (callers cap κ).
pub fn a_inverse(r: f64) -> f64 {
    if r.is_nan() || r <= 0.0 {
        return 0.0;
    }
    if r >= 1.0 {
        return f64::INFINITY;
    }
    // Bracket: A is increasing; A(κ) ≤ κ/2 gives κ ≥ 2r; A(κ) ≥ 1 − 1/(2κ) − … gives a crude upper bound.
    let mut lo = 2.0 * r * 0.5;
    let mut hi = (1.0 / (1.0 - r)).max(4.0 * r + 1.0);
    let mut k = a_inverse_initial(r).clamp(lo, hi);
    for _ in 0..60 {
        let a = a_ratio(k);
        let f = a - r;
        if f == 0.0 {
            break;
        }
        if f > 0.0 {
            hi = k;
        } else {
            lo = k;
        }
        let d = a_derivative(k, a);
        let mut next = k - f / d;
        if !(lo..=hi).contains(&next) {
            next = 0.5 * (lo + hi);
        }
        let step = (next - k).abs();
        k = next;
        if step <= 1e-12 * k || hi - lo <= 1e-15 * hi {
            break;
        }
    }
    k
}

/// Draws one angle from p_vM(· | μ, κ) by Best & Fisher's (1979) wrapped-Cauchy rejection sampler.
///
/// κ below 1e-6 is treated as uniform. The result is wrapped to (−π, π].
pub fn sample(mu: f64, kappa: f64, rng: &mut impl RngExt) -> f64 {
    if kappa < 1e-6 {
        return wrap(mu + TAU * rng.random::<f64>());
    }
    let tau = 1.0 + (1.0 + 4.0 * kappa * kappa).sqrt();
    let rho = (tau - (2.0 * tau).sqrt()) / (2.0 * kappa);
    let r = (1.0 + rho * rho) / (2.0 * rho);
    loop {
        let u1: f64 = rng.random();
        let u2: f64 = 1.0 - rng.random::<f64>(); // (0, 1]
        let u3: f64 = rng.random();
        let z = (PI * u1).cos();
        let f = ((1.0 + r * z) / (r + z)).clamp(-1.0, 1.0);
        let c = kappa * (r - f);
        if c * (2.0 - c) - u2 > 0.0 || (c / u2).ln() + 1.0 - c >= 0.0 {
            let sign = if u3 > 0.5 { 1.0 } else { -1.0 };
            return wrap(mu + sign * f.acos());
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{stream, Stage};

    #[test]
    fn folded_distance_respects_the_grasp_symmetry() {
        // Two fingers: θ and θ + π are the same grasp.
        assert!(folded_distance(0.1, 0.1 + PI, 2) < 1e-12);
        assert!((folded_distance(0.0, 0.3 + PI, 2) - 0.3).abs() < 1e-12);
        // Three fingers: 2π/3 periodic, at most π/3 apart.
        assert!(folded_distance(0.2, 0.2 + TAU / 3.0, 3) < 1e-12);
        assert!((folded_distance(0.0, PI / 3.0, 3) - PI / 3.0).abs() < 1e-12);
        assert!((folded_distance(0.0, 0.5 * PI, 3) - PI / 6.0).abs() < 1e-12);
        // n = 1 is the plain circular distance.
        assert!((folded_distance(0.0, 3.0, 1) - circular_distance(0.0, 3.0)).abs() < 1e-12);
    }

    #[test]
    fn density_integrates_to_one() {
        let n = 20_000;
        let h = TAU / n as f64;
        for &kappa in &[0.0, 1e-3, 0.5, 1.0, 5.0, 20.0, 100.0, 500.0] {
            let s: f64 = (0..n).map(|i| density(-PI + i as f64 * h, 0.3, kappa)).sum::<f64>() * h;
            assert!((s - 1.0).abs() < 1e-9, "κ={kappa}: ∫={s}");
        }
    }

    #[test]
    fn a_inverse_is_accurate() {
        let mut worst: f64 = 0.0;
        for i in 0..=600 {
            let kappa = 10f64.powf(-3.0 + 6.0 * i as f64 / 600.0);
            let back = a_inverse(a_ratio(kappa));
            worst = worst.max((back - kappa).abs() / kappa);
        }
        assert!(worst < 1e-6, "worst relative error {worst}");
        assert_eq!(a_inverse(0.0), 0.0);
        assert!(a_inverse(1.0).is_infinite());
    }

    #[test]
    fn sampler_matches_mean_and_concentration() {
        let mut rng = stream(11, 0, Stage::Learn);
        for &(mu, kappa) in &[(1.0, 0.5), (-2.0, 4.0), (3.0, 50.0)] {
            let xs: Vec<f64> = (0..20_000).map(|_| sample(mu, kappa, &mut rng)).collect();
            let (m, r) = circular_mean(&xs, None);
            assert!(circular_distance(m, mu) < 0.05, "mean {m} vs {mu}");
            assert!((r - a_ratio(kappa)).abs() < 0.01, "R̄ {r} vs {}", a_ratio(kappa));
        }
    }

    #[test]
    fn distance_and_wrap() {
        assert!((circular_distance(3.0, -3.0) - (TAU - 6.0)).abs() < 1e-12);
        assert!((wrap(3.0 * PI) - PI).abs() < 1e-12);
        assert!(circular_distance(0.1, 0.1 + TAU) < 1e-12);
    }

    /// The fast path of [`wrap`] is bit-identical to wrapping `rem_euclid`.
    #[test]
    fn wrap_matches_rem_euclid() {
        let reference = |x: f64| {
            let a = x.rem_euclid(TAU);
            if a > PI {
                a - TAU
            } else {
                a
            }
        };
        let mut x = -20.0;
        while x < 20.0 {
            assert_eq!(wrap(x).to_bits(), reference(x).to_bits(), "{x}");
            x += 0.0137;
        }
        for x in [0.0, -0.0, TAU, -TAU, PI, -PI, TAU - 1e-15, -TAU + 1e-15, 1e300, -1e-300] {
            assert_eq!(wrap(x).to_bits(), reference(x).to_bits(), "{x}");
        }
        assert!(wrap(f64::NAN).is_nan());
    }
}
