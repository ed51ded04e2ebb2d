//! The balance inside the lift friction (docs/lift_friction.md, "The cone program and the
//! substitution"): the equations G s + ρ = 0 of the contacts' friction and spin unknowns, the
//! residual band and the cone program that gives the least μ (`lift_friction.rs` for the
//! model and its public functions, `free_grip.rs` for the wrenches a stiffened grip adds).

use rapier3d::na::{DMatrix, DVector, Matrix3x2, Vector3};

use super::max_norm::{
    least_max_norm, least_squares_residual, max_block_norm, max_norm_within, project_out, MaxNormFit,
};
use super::wrench::tangent_basis;
use crate::hand::SensedContact;

/// The unbalanced fraction that still counts as balanced: a residual of 1 % of
/// the largest of ‖F‖ and the largest normal force (see [`LiftFriction::tolerance`]).
pub const LIFT_RESIDUAL_RTOL: f64 = 1e-2;

/// Contacts closer together than this (m) are one point: no moment arm at all.
pub(super) const COINCIDENT: f64 = 1e-12;

/// One gripping fingertip in the lift test.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LiftContact {
    /// Contact point (m, world frame).
    pub position: [f64; 3],
    /// Unit contact normal pointing into the object (normalised again on use).
    pub normal: [f64; 3],
    /// Commanded normal force f_i (N, > 0).
    pub normal_force: f64,
    /// Spin radius ρ_i (m): the contact resists a moment about its normal up to μ ρ_i f_i
    /// (a soft finger's patch, `world::spin_friction::spin_radius`); 0 for a point contact.
    pub spin_radius: f64,
}

impl From<&SensedContact> for LiftContact {
    /// A sensed point contact with its sensed normal force as the commanded one.
    fn from(c: &SensedContact) -> Self {
        Self { position: c.position, normal: c.normal, normal_force: c.force, spin_radius: 0.0 }
    }
}

/// The result of [`lift_friction`].
#[derive(Debug, Clone, PartialEq)]
pub struct LiftFriction {
    /// The least friction coefficient μ, or `None` when no friction suffices
    /// (residual above tolerance) or the input is degenerate or not finite.
    pub value: Option<f64>,
    /// ‖unbalanced wrench‖ of the least-squares friction set (N): force rows in
    /// N, moment rows (⊥ [`Self::axis`] when collinear) divided by
    /// [`Self::length`]. ∞ for degenerate input.
    pub residual: f64,
    /// The largest residual that counts as balanced (N):
    /// [`LIFT_RESIDUAL_RTOL`] · max(‖F‖, max_i f_i).
    pub tolerance: f64,
    /// The optimal tangential (friction) forces t_i (N, world frame), in contact order.
    pub tangential: Vec<[f64; 3]>,
    /// The optimal spin moments τ_i about the contact normals (N·m), in contact order
    /// (0 at point contacts).
    pub spin: Vec<f64>,
    /// The unit direction of the contact line when the answer is that of collinear
    /// contacts after the object swung about it: the moment about it was dropped (see
    /// [`lift_friction`]). `None` for the rigid balance at the given centre of mass.
    pub axis: Option<[f64; 3]>,
    /// The point about which the moments balance: the centre of mass, or for
    /// collinear contacts its position after swinging about the axis.
    pub balance_point: [f64; 3],
    /// Length L (m) dividing the moment rows: the largest distance of a contact
    /// from [`Self::balance_point`] (1 m when all contacts lie on it).
    pub length: f64,
    /// Dimension of the null space over which the max-norm was minimised.
    pub null_dim: usize,
    /// How much of each free wrench (`free_grip`) the balance used, in units
    /// of the wrench as given (empty without free wrenches).
    pub free_amounts: Vec<f64>,
    /// False when the cone solver failed and `value` is an upper bound.
    pub exact: bool,
}

impl LiftFriction {
    /// The outcome for degenerate or non-finite input: no friction suffices.
    pub(crate) fn none(k: usize, center_of_mass: [f64; 3]) -> Self {
        Self {
            value: None,
            residual: f64::INFINITY,
            tolerance: 0.0,
            tangential: vec![[0.0; 3]; k],
            spin: vec![0.0; k],
            axis: None,
            balance_point: center_of_mass,
            length: 0.0,
            null_dim: 0,
            free_amounts: Vec::new(),
            exact: false,
        }
    }
}

/// The contacts as unit-normal [`Unit`]s with the centre of mass and the load as vectors;
/// `None` for fewer than two contacts or invalid input (see [`lift_friction`]).
pub(super) fn validated(
    contacts: &[LiftContact],
    center_of_mass: [f64; 3],
    required_force: [f64; 3],
) -> Option<(Vec<Unit>, Vector3<f64>, Vector3<f64>)> {
    let finite = |v: &[f64; 3]| v.iter().all(|x| x.is_finite());
    if contacts.len() < 2 || !finite(&center_of_mass) || !finite(&required_force) {
        return None;
    }
    let mut cs = Vec::with_capacity(contacts.len());
    for c in contacts {
        let n = Vector3::from(c.normal);
        let norm = n.norm();
        let force_ok = c.normal_force.is_finite() && c.normal_force > 0.0;
        let spin_ok = c.spin_radius.is_finite() && c.spin_radius >= 0.0;
        if !(finite(&c.position) && finite(&c.normal) && norm >= 1e-12 && force_ok && spin_ok) {
            return None;
        }
        cs.push(Unit { p: Vector3::from(c.position), n: n / norm, f: c.normal_force, spin: c.spin_radius });
    }
    Some((cs, Vector3::from(center_of_mass), Vector3::from(required_force)))
}

/// The smallest unbalanced band the cone program is given, as a fraction of the tolerance:
/// keeps an exactly balanced problem's closed-form μ to about 1e-9 relative.
const BAND_FLOOR: f64 = 1e-9;

/// The column indices of the tangential blocks (size 2) among consecutive `blocks`.
fn spin_free_columns(blocks: &[usize]) -> Vec<usize> {
    let mut cols = Vec::new();
    let mut start = 0;
    for &b in blocks {
        if b == 2 {
            cols.extend([start, start + 1]);
        }
        start += b;
    }
    cols
}

/// One validated contact: point, unit inward normal, normal force, spin radius.
pub(super) struct Unit {
    pub(super) p: Vector3<f64>,
    pub(super) n: Vector3<f64>,
    pub(super) f: f64,
    pub(super) spin: f64,
}

/// The cone program of [`lift_friction`] for moments about `com`: the full moment when
/// `axis` is `None`, else its components ⊥ `axis`. `None` when the solver fails.
pub(super) fn balance(
    cs: &[Unit],
    com: Vector3<f64>,
    force: &Vector3<f64>,
    axis: Option<Vector3<f64>>,
    free: &[(Vector3<f64>, Vector3<f64>)],
) -> Option<LiftFriction> {
    let arms: Vec<Vector3<f64>> = cs.iter().map(|c| c.p - com).collect();
    let far = arms.iter().map(|r| r.norm()).fold(0.0, f64::max);
    let length = if far > COINCIDENT { far } else { 1.0 };
    // Moment rows: the full moment, or its components ⊥ the contact axis.
    let moment_rows: Vec<Vector3<f64>> = match axis {
        None => vec![Vector3::x(), Vector3::y(), Vector3::z()],
        Some(a) => {
            let b = tangent_basis(&a);
            vec![b.column(0).into_owned(), b.column(1).into_owned()]
        }
    };
    let rows = 3 + moment_rows.len();
    let bases: Vec<_> = cs.iter().map(|c| tangent_basis(&c.n)).collect();
    // The scaled wrench [v ; P (r × v + m) / L] of a force v at arm r plus a moment m.
    let wrench = |r: &Vector3<f64>, v: &Vector3<f64>, m: &Vector3<f64>| {
        let m = (r.cross(v) + m) / length;
        DVector::from_iterator(rows, (0..3).map(|a| v[a]).chain(moment_rows.iter().map(|e| e.dot(&m))))
    };
    let zero = Vector3::zeros();
    let blocks: Vec<usize> = cs.iter().flat_map(|c| if c.spin > 0.0 { vec![2, 1] } else { vec![2] }).collect();
    let mut g = DMatrix::zeros(rows, blocks.iter().sum());
    let mut rho = DVector::zeros(rows);
    let mut col = 0;
    for (i, c) in cs.iter().enumerate() {
        for j in 0..2 {
            g.set_column(col + j, &wrench(&arms[i], &(bases[i].column(j) * c.f), &zero));
        }
        col += 2;
        if c.spin > 0.0 {
            g.set_column(col, &wrench(&arms[i], &zero, &(c.n * (c.spin * c.f))));
            col += 1;
        }
        rho += wrench(&arms[i], &(c.n * c.f), &zero);
    }
    for a in 0..3 {
        rho[a] -= force[a];
    }
    // Wrenches the grip supplies by itself in whatever amount the balance needs (`free`, force
    // and moment about `com`) leave friction only the part of the equations they cannot reach.
    let free_cols: Vec<DVector<f64>> = free.iter().map(|(f, m)| wrench(&zero, f, m)).collect();
    let unprojected = (!free_cols.is_empty()).then(|| (g.clone(), rho.clone()));
    project_out(&mut g, &mut rho, &free_cols)?;
    let tolerance = LIFT_RESIDUAL_RTOL * cs.iter().map(|c| c.f).fold(force.norm(), f64::max);
    let (value, residual, fit) = least_mu(&g, &rho, &blocks, tolerance)?;
    // The free wrenches' amounts: what they must add to the friction's wrench.
    let free_amounts = match unprojected {
        Some((g0, rho0)) => {
            let left = -(g0 * &fit.s + rho0);
            let h = DMatrix::from_columns(&free_cols);
            h.svd(true, true).solve(&left, 1e-12).ok()?.iter().copied().collect()
        }
        None => Vec::new(),
    };
    let (tangential, spin) = contact_forces(cs, &bases, &fit.s);
    Some(LiftFriction {
        value,
        residual,
        tolerance,
        tangential,
        spin,
        axis: axis.map(|a| [a.x, a.y, a.z]),
        balance_point: [com.x, com.y, com.z],
        length,
        null_dim: fit.null_dim,
        free_amounts,
        exact: fit.exact,
    })
}

/// The least μ of `G s + ρ = 0` (blocks `blocks`): the least-squares residual decides
/// feasibility (`None` value above `tolerance`); the cone program then finds the least
/// max-norm among the forces that leave no more unbalanced than `band`: the least-squares
/// remainder, or, when point contacts alone balance within the tolerance, what they leave.
/// Soft contacts never have to balance better than that: otherwise a spin column that barely
/// moves the residual (a normal nearly along the contact axis) would demand a huge spin to
/// cancel a remainder the point contacts leave inside the tolerance. Returns (μ, residual, fit).
fn least_mu(
    g: &DMatrix<f64>,
    rho: &DVector<f64>,
    blocks: &[usize],
    tolerance: f64,
) -> Option<(Option<f64>, f64, MaxNormFit)> {
    let fit = least_max_norm(g, rho, blocks)?;
    let residual = fit.residual_sq.sqrt();
    let point_columns: Vec<usize> = spin_free_columns(blocks);
    let point_residual = least_squares_residual(&g.select_columns(&point_columns), rho);
    let point_remainder = if point_residual <= tolerance { point_residual } else { 0.0 };
    let band = residual.max(point_remainder).max(BAND_FLOOR * tolerance);
    let within = (residual <= tolerance).then(|| max_norm_within(g, rho, blocks, band)).flatten();
    let exact = within.is_some() || (residual <= tolerance && fit.exact);
    let (value, s) = match within {
        Some((mu, s)) => (Some(mu), s),
        None => ((residual <= tolerance).then(|| max_block_norm(&fit.s, blocks)), fit.s.clone()),
    };
    Some((value, residual, MaxNormFit { s, exact, ..fit }))
}

/// The tangential forces t_i (N, world) and spin moments τ_i (N·m) of the unknowns `s`.
fn contact_forces(cs: &[Unit], bases: &[Matrix3x2<f64>], s: &DVector<f64>) -> (Vec<[f64; 3]>, Vec<f64>) {
    let (mut tangential, mut spin, mut col) = (Vec::with_capacity(cs.len()), Vec::with_capacity(cs.len()), 0);
    for (c, b) in cs.iter().zip(bases) {
        let t = b * rapier3d::na::Vector2::new(s[col], s[col + 1]) * c.f;
        tangential.push([t.x, t.y, t.z]);
        col += 2;
        spin.push(if c.spin > 0.0 { s[col] * c.spin * c.f } else { 0.0 });
        col += usize::from(c.spin > 0.0);
    }
    (tangential, spin)
}
