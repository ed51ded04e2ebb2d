//! The least max-norm point of a least-squares set: the cone program shared by μ0
//! (`mu0.rs`, docs/algorithms.md §4) and the lift friction (`lift_friction.rs`,
//! docs/lift_friction.md).
//!
//! Given G and ρ, S = argmin_s ‖G s + ρ‖ is the affine set s_LS + N z; the answer is
//! min over S of the largest Euclidean norm among the blocks of s (one block per contact's
//! tangent coordinates, one per soft contact's spin), a second-order cone program.

use clarabel::algebra::CscMatrix;
use clarabel::solver::{DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT};
use rapier3d::na::{DMatrix, DVector};

/// Singular values below this fraction of the largest span the null space of G.
const RANK_RTOL: f64 = 1e-9;

/// The point of the least-squares set of `G s + ρ = 0` with the least max-norm
/// over the blocks of s (see [`least_max_norm`]).
#[derive(Debug, Clone)]
pub(crate) struct MaxNormFit {
    /// The minimiser s (its blocks in order, e.g. contact i's two tangent coordinates).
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
/// friction Jacobian `g` (any number of rows; its columns split into consecutive
/// blocks of the sizes `blocks`, e.g. 2 for a contact's two tangent directions,
/// 1 for a soft contact's spin) and the wrench `rho` the friction must cancel,
/// returns min over S = argmin_s ‖g s + ρ‖ of max over blocks ‖s_b‖ and its minimiser.
///
/// S = s_LS + N z from a one-sided Jacobi SVD; the max-norm over S is the
/// cone program [`minimise_max_norm`] when null(g) ≠ 0. `None` when the SVD
/// fails or the input or least-squares point is not finite.
pub(crate) fn least_max_norm(g: &DMatrix<f64>, rho: &DVector<f64>, blocks: &[usize]) -> Option<MaxNormFit> {
    let n = g.ncols();
    if blocks.iter().sum::<usize>() != n {
        return None;
    }
    // A full SVD is needed for the null space: nalgebra's `SVD` returns a thin Vᵀ (min(rows,
    // cols) rows), so for a wide G (6 × 8 for four contacts) it gives no basis of null(G).
    // The one-sided Jacobi SVD keeps all n columns: G V = W with orthogonal columns w_j,
    // σ_j = |w_j|, and the v_j of vanishing σ_j span null(G).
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
        match minimise_max_norm(&s_ls, &nb, blocks) {
            Some(z) => {
                let s = &s_ls + &nb * z;
                // Guard: the solver's point must not be worse than the LS point.
                if max_block_norm(&s, blocks) <= max_block_norm(&s_ls, blocks) + 1e-12 {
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

/// Removes from the rows of `G s + ρ = 0` the span of `columns` (unknowns that may take any
/// value): G and ρ are projected onto its orthogonal complement, so the least-squares set and
/// the residual are those left once those unknowns have done what they can. `None` when the
/// SVD of the columns fails.
pub(crate) fn project_out(g: &mut DMatrix<f64>, rho: &mut DVector<f64>, columns: &[DVector<f64>]) -> Option<()> {
    if columns.is_empty() {
        return Some(());
    }
    let svd = DMatrix::from_columns(columns).svd(true, false);
    let u = svd.u?;
    let largest = svd.singular_values.iter().cloned().fold(0.0, f64::max);
    for (j, &sigma) in svd.singular_values.iter().enumerate() {
        if sigma > RANK_RTOL * largest && sigma > 0.0 {
            let q = u.column(j).into_owned();
            *g -= &q * (q.transpose() * &*g);
            *rho -= &q * q.dot(rho);
        }
    }
    Some(())
}

/// One-sided (Hestenes) Jacobi SVD: returns (W, V) with A·V = W, V orthogonal
/// and the columns of W mutually orthogonal (their norms are the singular values).
/// `None` if the sweeps do not converge or the input is not finite.
pub(crate) fn jacobi_svd(a: &DMatrix<f64>) -> Option<(DMatrix<f64>, DMatrix<f64>)> {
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

/// max over the consecutive blocks of `s` (sizes `blocks`) of their Euclidean norms.
pub(crate) fn max_block_norm(s: &DVector<f64>, blocks: &[usize]) -> f64 {
    let mut start = 0;
    let mut worst: f64 = 0.0;
    for &b in blocks {
        worst = worst.max(s.rows(start, b).norm());
        start += b;
    }
    worst
}

/// Solves min τ s.t. ‖s0_b + N_b z‖ ≤ τ for every block b (a second-order cone program).
///
/// Variables x = [τ, z]; clarabel's form is A x + σ = b, σ ∈ K with one
/// SOC(size + 1) per block: σ = [τ ; s0_b + N_b z] = b − A x.
fn minimise_max_norm(s0: &DVector<f64>, nb: &DMatrix<f64>, blocks: &[usize]) -> Option<DVector<f64>> {
    let nvar = 1 + nb.ncols();
    let m = blocks.iter().map(|b| b + 1).sum();
    let mut t = Triplets::default();
    let mut b = vec![0.0; m];
    push_block_cones(&mut t, &mut b, s0, nb, blocks);
    let a = CscMatrix::new_from_triplets(m, nvar, t.rows, t.cols, t.vals);
    let cones: Vec<SupportedConeT<f64>> = blocks.iter().map(|&s| SupportedConeT::SecondOrderConeT(s + 1)).collect();
    minimise_first(&a, &b, &cones)
}

/// Appends one SOC(size + 1) per block of the affine map s0 + N z, σ = [τ ; s0_b + N_b z] =
/// b − A x with x = [τ, z], to the entries `t` and right-hand side `b` from row 0 (the zero
/// entries of N are left out); returns the next free row.
fn push_block_cones(t: &mut Triplets, b: &mut [f64], s0: &DVector<f64>, nb: &DMatrix<f64>, blocks: &[usize]) -> usize {
    let (mut row, mut col) = (0, 0);
    for &size in blocks {
        t.push(row, 0, -1.0);
        for a in 0..size {
            b[row + 1 + a] = s0[col + a];
            for j in 0..nb.ncols() {
                let v = nb[(col + a, j)];
                if v != 0.0 {
                    t.push(row + 1 + a, 1 + j, -v);
                }
            }
        }
        row += size + 1;
        col += size;
    }
    row
}

/// Solves min x_0 s.t. A x + σ = b, σ ∈ `cones` with clarabel and returns x_1.. (the
/// variables after the objective τ), or `None` when the solver fails or they are not finite.
fn minimise_first(a: &CscMatrix<f64>, b: &[f64], cones: &[SupportedConeT<f64>]) -> Option<DVector<f64>> {
    let nvar = a.n;
    let p = CscMatrix::<f64>::zeros((nvar, nvar));
    let mut q = vec![0.0; nvar];
    q[0] = 1.0;
    let settings = DefaultSettingsBuilder::default()
        .verbose(false)
        .max_iter(100)
        .tol_gap_abs(1e-10)
        .tol_gap_rel(1e-10)
        .tol_feas(1e-10)
        .build()
        .ok()?;
    let mut solver = DefaultSolver::new(&p, &q, a, b, cones, settings).ok()?;
    solver.solve();
    match solver.solution.status {
        SolverStatus::Solved | SolverStatus::AlmostSolved => {
            let x = DVector::from_column_slice(&solver.solution.x[1..]);
            x.iter().all(|v| v.is_finite()).then_some(x)
        }
        _ => None,
    }
}

/// The least max-norm over the blocks of s (sizes `blocks`) among all s that leave at most
/// `tolerance` of the wrench unbalanced: min τ s.t. ‖s_b‖ ≤ τ for every block and
/// ‖G s + ρ‖ ≤ `tolerance`, one second-order cone program (used by the lift friction).
///
/// Unlike [`least_max_norm`], which minimises over the exact least-squares set, a column that
/// barely moves the residual (a soft contact's spin moment about a nearly axial normal) cannot
/// force a huge coefficient: reducing the residual below the tolerance is never required.
/// Returns (max-norm, s), or `None` when no s is within the tolerance or the solver fails.
pub(crate) fn max_norm_within(
    g: &DMatrix<f64>,
    rho: &DVector<f64>,
    blocks: &[usize],
    tolerance: f64,
) -> Option<(f64, DVector<f64>)> {
    let (rows, n) = g.shape();
    if blocks.iter().sum::<usize>() != n || rho.len() != rows || tolerance.is_nan() || tolerance <= 0.0 {
        return None;
    }
    if g.iter().chain(rho.iter()).any(|x| !x.is_finite()) {
        return None;
    }
    let nvar = 1 + n;
    let m = blocks.iter().map(|b| b + 1).sum::<usize>() + 1 + rows;
    let mut t = Triplets::default();
    let mut b = vec![0.0; m];
    // σ = [τ ; s_b] ∈ SOC(size + 1): the blocks of s itself (offset 0, identity map).
    let row = push_block_cones(&mut t, &mut b, &DVector::zeros(n), &DMatrix::identity(n, n), blocks);
    // σ = [tolerance ; G s + ρ] ∈ SOC(rows + 1).
    b[row] = tolerance;
    for r in 0..rows {
        b[row + 1 + r] = rho[r];
        for j in 0..n {
            if g[(r, j)] != 0.0 {
                t.push(row + 1 + r, 1 + j, -g[(r, j)]);
            }
        }
    }
    let a = CscMatrix::new_from_triplets(m, nvar, t.rows, t.cols, t.vals);
    let mut cones: Vec<SupportedConeT<f64>> = blocks.iter().map(|&s| SupportedConeT::SecondOrderConeT(s + 1)).collect();
    cones.push(SupportedConeT::SecondOrderConeT(rows + 1));
    let s = minimise_first(&a, &b, &cones)?;
    Some((max_block_norm(&s, blocks), s))
}

/// ‖G s + ρ‖ at the least-squares point s = −G⁺ρ (thin SVD; singular values below
/// [`RANK_RTOL`] of the largest are dropped). ∞ when the SVD fails or the input is not finite.
pub(crate) fn least_squares_residual(g: &DMatrix<f64>, rho: &DVector<f64>) -> f64 {
    if g.ncols() == 0 {
        return rho.norm();
    }
    let svd = g.clone().svd(true, true);
    let eps = svd.singular_values.max() * RANK_RTOL;
    match svd.solve(&(-rho), eps.max(1e-300)) {
        Ok(s) => {
            let r = (g * s + rho).norm();
            if r.is_finite() {
                r
            } else {
                f64::INFINITY
            }
        }
        Err(_) => f64::INFINITY,
    }
}

/// The entries (row, column, value) of clarabel's sparse constraint matrix, in insertion order.
#[derive(Default)]
struct Triplets {
    rows: Vec<usize>,
    cols: Vec<usize>,
    vals: Vec<f64>,
}

impl Triplets {
    /// Appends the entry A[r, c] = v.
    fn push(&mut self, r: usize, c: usize, v: f64) {
        self.rows.push(r);
        self.cols.push(c);
        self.vals.push(v);
    }
}
