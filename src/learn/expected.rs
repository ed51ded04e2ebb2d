//! Expected grasp quality of a feature's recommendations, Ê(μ0(f)) (Piater Eq. 6.8).

/// Ê(μ0) = Σ_i μ0_i p(Δθ_i) / Σ_i p(Δθ_i) over `(μ0_i, Δθ_i)` pairs.
///
/// The density evaluated is that of the component k* the feature recommends from,
/// centred on the prediction: p(Δθ) = p_vM(Δθ | 0, κ_k*), with Δθ_i = |θ_H − θ_h(f)| the
/// recorded prediction error (the density is symmetric, so the sign is immaterial). Grasps
/// close to what the feature recommends thus dominate the estimate. The caller passes only
/// instances with f_f > α_f, and μ0 = ∞ (no force closure) or a failed grasp as a large finite
/// μ0 with Δθ = π. None when there are no pairs.
pub fn expected_mu0(pairs: &[(f64, f64)], kappa: f64) -> Option<f64> {
    if pairs.is_empty() {
        return None;
    }
    // Densities relative to the mode, exp(κ(cos Δθ − 1)): the normaliser cancels, no underflow.
    let (mut num, mut den) = (0.0, 0.0);
    for &(mu0, err) in pairs {
        let p = (kappa * (err.cos() - 1.0)).exp();
        num += mu0 * p;
        den += p;
    }
    if den > 1e-300 {
        Some(num / den)
    } else {
        // Every error is far outside the component: fall back to the plain mean.
        Some(pairs.iter().map(|p| p.0).sum::<f64>() / pairs.len() as f64)
    }
}

/// Ê(μ0) as the plain mean of the μ0 of the instances on which the feature was present.
///
/// Deviation from Eq. 6.8 (the default, `expected_mu0 = "instance_mean"`): the error weights
/// assume that a grasp far from the feature's prediction failed *because* it was placed far
/// away. On-line that is not so: when a class does not suit an object (three fingers on a
/// cube) the haptic controller wanders, θ_H lands far from any prediction, and Eq. 6.8 gives
/// exactly those poor grasps almost no weight, so a feature firing on both shapes looks as
/// good as its best cases. The plain mean is the unbiased estimate of the μ0 the class gets
/// when the feature is present, which is what the class choice (Algorithm 6.2 step 2c)
/// compares. None when there are no instances.
pub fn mean_mu0(mu0: impl IntoIterator<Item = f64>) -> Option<f64> {
    let (mut sum, mut n) = (0.0, 0usize);
    for m in mu0 {
        sum += m;
        n += 1;
    }
    (n > 0).then(|| sum / n as f64)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_follow_the_error_density() {
        // Accurate grasps had μ0 = 0.2, inaccurate ones 0.9: the estimate leans to 0.2.
        let pairs = [(0.2, 0.01), (0.2, 0.05), (0.9, 1.5), (0.9, 2.5)];
        let e = expected_mu0(&pairs, 20.0).unwrap();
        assert!((e - 0.2).abs() < 1e-6, "{e}");
        // κ = 0: the plain mean.
        assert!((expected_mu0(&pairs, 0.0).unwrap() - 0.55).abs() < 1e-12);
        assert!(expected_mu0(&[], 5.0).is_none());
        assert!(expected_mu0(&[(0.4, 3.0)], 1000.0).unwrap().is_finite());
        assert!((mean_mu0(pairs.iter().map(|p| p.0)).unwrap() - 0.55).abs() < 1e-12);
        assert!(mean_mu0(std::iter::empty()).is_none());
    }
}
