//! Grasp quality μ0: the smallest friction coefficient with which equal unit
//! normal squeezes can be balanced by tangential friction (docs/algorithms.md §4).
//!
//! Tangential force at contact i: t_i = B_i s_i (B_i an orthonormal tangent
//! basis, s_i ∈ R²); G_t = [B_i ; (r_i × B_i)/L] is the 6×2k friction Jacobian.
//!
//! 1. The least-squares set S = argmin_s ‖G_t s + ρ‖ is the affine set
//!    s_LS + N z (s_LS = −G_t⁺ρ, N a basis of null(G_t), both from an SVD).
//! 2. μ0 = min over S of max_i ‖s_i‖, solved exactly as the second-order cone
//!    program  min τ  s.t.  ‖s_LS,i + N_i z‖ ≤ τ  (clarabel) when null(G_t) ≠ 0;
//!    otherwise S is one point and μ0 = max_i ‖s_LS,i‖ directly.
//! 3. ε_res = ‖G_t s_LS + ρ‖²; when it exceeds the tolerance friction cannot
//!    balance the residual and μ0 = ∞ (`value: None`).

use rapier3d::na::{DVector, Matrix3x2, Vector2, Vector3};

use super::max_norm::{least_max_norm, max_block_norm};
use super::wrench::GraspWrench;

/// Default tolerance on ε_res: an unbalanced wrench of 1 % of one unit squeeze
/// (ε_res ≤ 1e-4) still counts as balanced by friction.
pub const RESIDUAL_TOL: f64 = 1e-2;

/// The result of a μ0 computation.
#[derive(Debug, Clone, PartialEq)]
pub struct Mu0 {
    /// μ0, or `None` for +∞ (friction cannot balance the residual: ε_res above tolerance).
    pub value: Option<f64>,
    /// Unresolved residual ε_res = ‖G_t s + ρ‖² of the least-squares friction set.
    pub epsilon_res: f64,
    /// The optimal tangential friction forces t_i (world frame, per unit squeeze).
    pub tangential: Vec<[f64; 3]>,
    /// Dimension of null(G_t), over which the max-norm was minimised.
    pub null_dim: usize,
    /// False when the cone solver failed and `value` is the minimum-norm
    /// least-squares point's max-norm (an upper bound on the exact μ0).
    pub exact: bool,
}

/// Computes μ0, ε_res and the optimal friction forces of a grasp configuration.
///
/// `residual_tol` is the largest ε_res that still counts as balanced
/// (see [`RESIDUAL_TOL`]). Never panics on finite input.
pub fn mu0(w: &GraspWrench, residual_tol: f64) -> Mu0 {
    let k = w.len();
    let bases = w.tangent_bases();
    let gt = w.friction_jacobian(&bases);
    let rho = DVector::from_column_slice(w.residual.as_slice());
    let Some(fit) = least_max_norm(&gt, &rho, &vec![2; k]) else {
        return infinite(k);
    };
    let tangential = tangent_forces(&bases, &fit.s);
    let value = (fit.residual_sq <= residual_tol).then(|| max_block_norm(&fit.s, &vec![2; k]));
    Mu0 { value, epsilon_res: fit.residual_sq, tangential, null_dim: fit.null_dim, exact: fit.exact }
}

/// World-frame tangential forces t_i = B_i s_i of the pairs of `s`.
pub(crate) fn tangent_forces(bases: &[Matrix3x2<f64>], s: &DVector<f64>) -> Vec<[f64; 3]> {
    bases
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let t: Vector3<f64> = b * Vector2::new(s[2 * i], s[2 * i + 1]);
            [t.x, t.y, t.z]
        })
        .collect()
}

/// The outcome for degenerate numerics: μ0 = ∞.
fn infinite(k: usize) -> Mu0 {
    Mu0 { value: None, epsilon_res: f64::INFINITY, tangential: vec![[0.0; 3]; k], null_dim: 0, exact: false }
}

#[cfg(test)]
#[path = "mu0_tests.rs"]
mod tests;
