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
    }
}
