//! Training labels with the pose-error smoothing of Saxena et al. 2006, Eq. 2.
//!
//! A location's label is whether its patch holds the image of the grasping point. The camera
//! stood where its calibration says only up to a Gaussian error, so the image of the point
//! is off by δ ~ N(0, σ²I) pixels; the label we train on is the probability that the patch
//! holds the displaced image: a product of two differences of the normal CDF. σ = 0 gives
//! the exact indicator. (The paper smooths the classifier's output by the same integral; we
//! fit it to the smoothed labels instead, so that its output plays the role of Eq. 2's
//! P(z | C) — up to the constant shift of its log-odds that balancing the classes and
//! subsampling the negatives introduce; the triangulation uses it as it is.)

/// The exact label: does the `patch`-px square centred at `location` contain `point`?
pub fn contains(location: [f64; 2], point: [f64; 2], patch: f64) -> bool {
    (location[0] - point[0]).abs() <= patch / 2.0 && (location[1] - point[1]).abs() <= patch / 2.0
}

/// P(the square of side `patch` centred at `location` holds `point` + δ), δ ~ N(0, σ² I).
pub fn smoothed_label(location: [f64; 2], point: [f64; 2], patch: f64, sigma: f64) -> f64 {
    if sigma <= 0.0 {
        return if contains(location, point, patch) { 1.0 } else { 0.0 };
    }
    (0..2)
        .map(|k| {
            let (lo, hi) = (location[k] - patch / 2.0 - point[k], location[k] + patch / 2.0 - point[k]);
            normal_cdf(hi / sigma) - normal_cdf(lo / sigma)
        })
        .product()
}

/// Φ(x) from erf (Abramowitz & Stegun 7.1.26, |error| < 1.5e-7).
pub fn normal_cdf(x: f64) -> f64 {
    let z = x / std::f64::consts::SQRT_2;
    let t = 1.0 / (1.0 + 0.327_591_1 * z.abs());
    let poly =
        t * (0.254_829_592 + t * (-0.284_496_736 + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))));
    let erf = 1.0 - poly * (-z * z).exp();
    0.5 * (1.0 + erf.copysign(z))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn normal_cdf_matches_known_values() {
        for (x, p) in [(0.0, 0.5), (1.0, 0.841_344_746), (-1.96, 0.024_997_895), (3.0, 0.998_650_102)] {
            assert!((normal_cdf(x) - p).abs() < 2e-7, "{x}: {}", normal_cdf(x));
        }
    }

    #[test]
    fn smoothing_spreads_the_label_and_keeps_its_mass() {
        let point = [10.3, 7.6];
        assert_eq!(smoothed_label([10.0, 8.0], point, 4.0, 0.0), 1.0);
        assert_eq!(smoothed_label([14.0, 8.0], point, 4.0, 0.0), 0.0);
        let centred = smoothed_label([10.3, 7.6], point, 4.0, 1.0);
        let expected = (normal_cdf(2.0) - normal_cdf(-2.0)).powi(2);
        assert!((centred - expected).abs() < 1e-9);
        // Summed over a tiling of patches, the probability is 1 (the point is somewhere).
        let mut total = 0.0;
        for i in -10..=10 {
            for j in -10..=10 {
                total += smoothed_label([10.0 + 4.0 * i as f64, 8.0 + 4.0 * j as f64], point, 4.0, 2.5);
            }
        }
        assert!((total - 1.0).abs() < 1e-6, "{total}");
    }
}
