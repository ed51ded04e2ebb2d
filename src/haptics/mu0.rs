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

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use rapier3d::na::{DMatrix, DVector, Matrix3x2, Vector2, Vector3};

use super::wrench::GraspWrench;

/// Default tolerance on ε_res: an unbalanced wrench of 1 % of one unit squeeze
/// (ε_res ≤ 1e-4) still counts as balanced by friction.
pub const RESIDUAL_TOL: f64 = 1e-2;

/// Singular values below this fraction of the largest span the null space of G_t.
const RANK_RTOL: f64 = 1e-9;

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
    let Some(fit) = least_max_norm(&gt, &rho) else {
        return infinite(k);
    };
    let tangential = tangent_forces(&bases, &fit.s);
    let value = (fit.residual_sq <= residual_tol).then(|| max_pair_norm(&fit.s, k));
    Mu0 { value, epsilon_res: fit.residual_sq, tangential, null_dim: fit.null_dim, exact: fit.exact }
}

/// The point of the least-squares set of `G s + ρ = 0` with the least max-norm
/// over the pairs s_i = (s_{2i}, s_{2i+1}) (see [`least_max_norm`]).
#[derive(Debug, Clone)]
pub(crate) struct MaxNormFit {
    /// The minimiser s (2k entries, pair i belongs to contact i).
    pub s: DVector<f64>,
    /// ‖G s_LS + ρ‖² of the least-squares set (in the units of the rows of G and ρ).
    pub residual_sq: f64,
    /// Dimension of null(G), over which the max-norm was minimised.
    pub null_dim: usize,
    /// False when the cone solver failed and `s` is the minimum-norm
    /// least-squares point (its max-norm an upper bound on the minimum).
    pub exact: bool,
}

/// The shared core of μ0 and the lift friction (`lift_friction.rs`): given a
/// friction Jacobian `g` (any number of rows, 2k columns, pair i = contact i's
/// two tangent directions) and the wrench `rho` the friction must cancel,
/// returns min over S = argmin_s ‖g s + ρ‖ of max_i ‖s_i‖ and its minimiser.
///
/// S = s_LS + N z from a one-sided Jacobi SVD; the max-norm over S is the
/// cone program [`minimise_max_norm`] when null(g) ≠ 0. `None` when the SVD
/// fails or the input or least-squares point is not finite.
pub(crate) fn least_max_norm(g: &DMatrix<f64>, rho: &DVector<f64>) -> Option<MaxNormFit> {
    let n = g.ncols();
    let k = n / 2;
    // A full SVD because the null space needs a basis: for four contacts G_t is 6×8, and
    // nalgebra's SVD of a wide matrix returns the thin Vᵀ (its first 6 rows only), which spans
    // no part of null(G_t). The one-sided Jacobi SVD gives the complete orthogonal 8×8 V:
    // G V = W with orthogonal columns w_j, σ_j = |w_j|.
    let (w_cols, v) = jacobi_svd(g)?;
    let sigmas: Vec<f64> = (0..n).map(|j| w_cols.column(j).norm()).collect();
    let smax = sigmas.iter().cloned().fold(0.0, f64::max);
    let cut = (smax * RANK_RTOL).max(1e-300);
    // s_LS = −Σ_{σ_j > cut} v_j (w_jᵀρ)/σ_j²; the other v_j span null(G).
    let mut s_ls = DVector::zeros(n);
    let mut null_cols = Vec::new();
    for (j, &sigma) in sigmas.iter().enumerate() {
        let vj = v.column(j).into_owned();
        if sigma > cut {
            s_ls -= vj * (w_cols.column(j).dot(rho) / (sigma * sigma));
        } else {
            null_cols.push(vj);
        }
    }
    let res = g * &s_ls + rho;
    let residual_sq = res.norm_squared();
    if !residual_sq.is_finite() || s_ls.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let null_dim = null_cols.len();
    let (s, exact) = if null_dim == 0 {
        (s_ls, true)
    } else {
        let nb = DMatrix::from_columns(&null_cols);
        match minimise_max_norm(&s_ls, &nb, k) {
            Some(z) => {
                let s = &s_ls + &nb * z;
                // Guard: the solver's point must not be worse than the LS point.
                if max_pair_norm(&s, k) <= max_pair_norm(&s_ls, k) + 1e-12 {
                    (s, true)
                } else {
                    (s_ls, false)
                }
            }
            None => (s_ls, false),
        }
    };
    Some(MaxNormFit { s, residual_sq, null_dim, exact })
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

/// One-sided (Hestenes) Jacobi SVD: returns (W, V) with A·V = W, V orthogonal
/// and the columns of W mutually orthogonal (their norms are the singular values).
/// `None` if the sweeps do not converge or the input is not finite.
fn jacobi_svd(a: &DMatrix<f64>) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
    if a.iter().any(|x| !x.is_finite()) {
        return None;
    }
    let n = a.ncols();
    let mut w = a.clone();
    let mut v = DMatrix::<f64>::identity(n, n);
    // Columns below this squared norm are numerically zero (their direction is rounding noise).
    let negligible = 1e-28 * a.norm_squared();
    for _sweep in 0..80 {
        let mut rotated = false;
        for p in 0..n {
            for q in (p + 1)..n {
                let alpha = w.column(p).norm_squared();
                let beta = w.column(q).norm_squared();
                let gamma = w.column(p).dot(&w.column(q));
                if alpha <= negligible || beta <= negligible || gamma.abs() <= 1e-15 * (alpha * beta).sqrt() {
                    continue;
                }
                rotated = true;
                let zeta = (beta - alpha) / (2.0 * gamma);
                let t = zeta.signum() / (zeta.abs() + (1.0 + zeta * zeta).sqrt());
                let c = 1.0 / (1.0 + t * t).sqrt();
                let s = c * t;
                for m in [&mut w, &mut v] {
                    for r in 0..m.nrows() {
                        let (xp, xq) = (m[(r, p)], m[(r, q)]);
                        m[(r, p)] = c * xp - s * xq;
                        m[(r, q)] = s * xp + c * xq;
                    }
                }
            }
        }
        if !rotated {
            return Some((w, v));
        }
    }
    None
}

/// max_i ‖(s_{2i}, s_{2i+1})‖.
pub(crate) fn max_pair_norm(s: &DVector<f64>, k: usize) -> f64 {
    (0..k).map(|i| s[2 * i].hypot(s[2 * i + 1])).fold(0.0, f64::max)
}

/// The outcome for degenerate numerics: μ0 = ∞.
fn infinite(k: usize) -> Mu0 {
    Mu0 { value: None, epsilon_res: f64::INFINITY, tangential: vec![[0.0; 3]; k], null_dim: 0, exact: false }
}

/// Solves min τ s.t. ‖s0_i + N_i z‖ ≤ τ for all i (a second-order cone program).
///
/// Variables x = [τ, z]; clarabel's form is A x + σ = b, σ ∈ K with one
/// SOC(3) per contact: σ = [τ ; s0_i + N_i z] = b − A x.
fn minimise_max_norm(s0: &DVector<f64>, nb: &DMatrix<f64>, k: usize) -> Option<DVector<f64>> {
    let d = nb.ncols();
    let nvar = 1 + d;
    let m = 3 * k;
    let (mut ri, mut ci, mut vals) = (Vec::new(), Vec::new(), Vec::new());
    let mut b = vec![0.0; m];
    for i in 0..k {
        let row = 3 * i;
        ri.push(row);
        ci.push(0);
        vals.push(-1.0);
        for a in 0..2 {
            b[row + 1 + a] = s0[2 * i + a];
            for j in 0..d {
                let v = nb[(2 * i + a, j)];
                if v != 0.0 {
                    ri.push(row + 1 + a);
                    ci.push(1 + j);
                    vals.push(-v);
                }
            }
        }
    }
    let a = CscMatrix::new_from_triplets(m, nvar, ri, ci, vals);
    let p = CscMatrix::<f64>::zeros((nvar, nvar));
    let mut q = vec![0.0; nvar];
    q[0] = 1.0;
    let cones: Vec<SupportedConeT<f64>> = (0..k).map(|_| SupportedConeT::SecondOrderConeT(3)).collect();
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(100)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .build()
        .ok()?;
    let mut solver = DefaultSolver::new(&p, &q, &a, &b, &cones, settings).ok()?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let z = DVector::from_column_slice(&solver.solution.x[1..]);
            z.iter().all(|x| x.is_finite()).then_some(z)
        }
        _ => None,
    }
}

#[cfg(test)]
#[path = "mu0_tests.rs"]
mod tests;
