//! The least friction coefficient that holds an object in the lift test
//! (docs/lift_friction.md).
//!
//! In the lift test every touching fingertip pushes with a constant commanded
//! normal force f_i along its contact normal n_i and holds its place
//! tangentially, so the tangential forces t_i are whatever friction must
//! supply. The contact forces c_i = f_i n_i + t_i (t_i ⊥ n_i) must exert the
//! net force F the object needs (weight plus inertia) and no moment about the
//! centre of mass:
//!
//! ```text
//! Σ c_i = F        Σ (p_i − com) × c_i = 0        ‖t_i‖ ≤ μ f_i
//! ```
//!
//! With t_i = f_i B_i s_i (B_i an orthonormal tangent basis) the least μ is
//! min max_i ‖s_i‖ over the least-squares set of the linear equalities: the
//! problem [μ0](fn@super::mu0::mu0) solves, with the friction Jacobian columns
//! scaled by f_i and the normal forces and the load as the wrench to cancel.
//! Both call the SVD and cone program of `max_norm.rs` (`least_max_norm`).
//!
//! A soft contact (spin radius ρ_i > 0, the simulation's `world::spin_friction`) also
//! resists a moment τ_i n_i about its normal, |τ_i| ≤ μ ρ_i f_i: one more unknown
//! σ_i = τ_i / (ρ_i f_i) per contact, bounded like ‖s_i‖ by μ.

use rapier3d::na::{DMatrix, DVector, Vector3};

use super::max_norm::{least_max_norm, least_squares_residual, max_block_norm, max_norm_within, MaxNormFit};
use super::wrench::tangent_basis;
use crate::hand::SensedContact;

/// The unbalanced fraction that still counts as balanced: a residual of 1 % of
/// the largest of ‖F‖ and the largest normal force (see [`LiftFriction::tolerance`]).
pub const LIFT_RESIDUAL_RTOL: f64 = 1e-2;

/// Contacts whose distances from the line through the two farthest-apart ones
/// are all below this fraction of that pair's separation count as collinear.
pub const COLLINEAR_RTOL: f64 = 1e-6;

/// Contacts closer together than this (m) are one point: no moment arm at all.
const COINCIDENT: f64 = 1e-12;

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
    /// False when the cone solver failed and `value` is an upper bound.
    pub exact: bool,
}

impl LiftFriction {
    /// The outcome for degenerate or non-finite input: no friction suffices.
    fn none(k: usize, center_of_mass: [f64; 3]) -> Self {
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
            exact: false,
        }
    }
}

/// The least friction coefficient μ with which constant normal forces f_i n_i,
/// tangential forces t_i (‖t_i‖ ≤ μ f_i) and spin moments (|τ_i| ≤ μ ρ_i f_i) exert
/// `required_force` F (N, world; e.g. [0, 0, m (g + a)] for a lift) on the object with no
/// moment about `center_of_mass`.
///
/// Second-order cone program: t_i = f_i B_i s_i, τ_i = ρ_i f_i σ_i; minimise the largest
/// of ‖s_i‖, |σ_i| over the least-squares set of `G s + ρ = 0`, with columns
/// f_i [b_ij ; P (r_i × b_ij) / L] and ρ_i f_i [0 ; P n_i / L],
/// ρ = [Σ f_i n_i − F ; P Σ r_i × f_i n_i / L], r_i = p_i − com, P the identity.
/// Moment rows are divided by L = max_i ‖r_i‖; an exactly balanced set does
/// not depend on L, only the residual that decides infeasibility does, and
/// μ = ∞ (`None`) when it exceeds [`LiftFriction::tolerance`].
///
/// Collinear contacts (always so for two fingers): point contacts exert no
/// moment about the line through them, so the object swings about that axis
/// until the load −F at its centre of mass has no moment about it either,
/// i.e. the COM hangs in the plane of the axis and F, on the −F side. Rotation
/// about the axis keeps the COM's axial coordinate and its distance from the
/// axis, so the COM is replaced by that swung position
/// ([`LiftFriction::balance_point`]; for a horizontal axis and vertical F only
/// the axial offset matters) and the moment equations are projected onto the
/// plane ⊥ axis (P = the tangent basis of the axis, transposed): the axial
/// moment holds by itself once the forces balance. Soft contacts may instead hold
/// the object where it is (their spin resists the axial moment): the answer is the
/// smaller μ of the two, since the object swings only when the spin cannot stop it.
/// Three or more non-collinear contacts balance the full moment.
///
/// Fewer than two distinct contact points, a zero normal, a normal force that
/// is not positive, a negative spin radius or any non-finite input give
/// `value: None`; never panics.
pub fn lift_friction(contacts: &[LiftContact], center_of_mass: [f64; 3], required_force: [f64; 3]) -> LiftFriction {
    solve(contacts, center_of_mass, required_force, true)
}

/// [`lift_friction`] of an object held where it is: the full moment balance about the centre
/// of mass, also for collinear contacts, whose axial moment only spin moments can then carry
/// (`LiftHold::Rigid`, the lift test's default: an object that swings in the grip is not held).
/// Never below [`lift_friction`]'s value.
pub fn rigid_lift_friction(
    contacts: &[LiftContact],
    center_of_mass: [f64; 3],
    required_force: [f64; 3],
) -> LiftFriction {
    solve(contacts, center_of_mass, required_force, false)
}

/// [`lift_friction`] (`may_swing`) or [`rigid_lift_friction`].
fn solve(
    contacts: &[LiftContact],
    center_of_mass: [f64; 3],
    required_force: [f64; 3],
    may_swing: bool,
) -> LiftFriction {
    let k = contacts.len();
    let none = || LiftFriction::none(k, center_of_mass);
    let finite = |v: &[f64; 3]| v.iter().all(|x| x.is_finite());
    if k < 2 || !finite(&center_of_mass) || !finite(&required_force) {
        return none();
    }
    let mut cs = Vec::with_capacity(k);
    for c in contacts {
        let n = Vector3::from(c.normal);
        let norm = n.norm();
        let force_ok = c.normal_force.is_finite() && c.normal_force > 0.0;
        let spin_ok = c.spin_radius.is_finite() && c.spin_radius >= 0.0;
        if !(finite(&c.position) && finite(&c.normal) && norm >= 1e-12 && force_ok && spin_ok) {
            return none();
        }
        cs.push(Unit { p: Vector3::from(c.position), n: n / norm, f: c.normal_force, spin: c.spin_radius });
    }
    let force = Vector3::from(required_force);
    let com = Vector3::from(center_of_mass);
    let ps: Vec<Vector3<f64>> = cs.iter().map(|c| c.p).collect();
    let Some((swung, axis)) = balance_point(&ps, com, &force) else {
        return none();
    };
    let Some(a) = axis.filter(|_| may_swing) else {
        return balance(&cs, com, &force, None).unwrap_or_else(none);
    };
    let hanging = balance(&cs, swung, &force, Some(a));
    let rigid = cs.iter().any(|c| c.spin > 0.0).then(|| balance(&cs, com, &force, None)).flatten();
    let mu = |r: &Option<LiftFriction>| r.as_ref().and_then(|r| r.value).unwrap_or(f64::INFINITY);
    let best = if mu(&rigid) < mu(&hanging) { rigid } else { hanging };
    best.unwrap_or_else(none)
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
struct Unit {
    p: Vector3<f64>,
    n: Vector3<f64>,
    f: f64,
    spin: f64,
}

/// The cone program of [`lift_friction`] for moments about `com`: the full moment when
/// `axis` is `None`, else its components ⊥ `axis`. `None` when the solver fails.
fn balance(cs: &[Unit], com: Vector3<f64>, force: &Vector3<f64>, axis: Option<Vector3<f64>>) -> Option<LiftFriction> {
    let k = cs.len();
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
    // The least-squares residual decides feasibility; the cone program then finds the least
    // max-norm among the forces that leave no more unbalanced than `band`: the least-squares
    // remainder, or, when point contacts alone balance within the tolerance, what they leave.
    // Soft contacts never have to balance better than that: otherwise a spin
    // column that barely moves the residual (a normal nearly along the contact axis) would
    // demand a huge spin to cancel a remainder the point contacts leave inside the tolerance.
    let fit = least_max_norm(&g, &rho, &blocks)?;
    let residual = fit.residual_sq.sqrt();
    let tolerance = LIFT_RESIDUAL_RTOL * cs.iter().map(|c| c.f).fold(force.norm(), f64::max);
    let point_columns: Vec<usize> = spin_free_columns(&blocks);
    let point_residual = least_squares_residual(&g.select_columns(&point_columns), &rho);
    let point_remainder = if point_residual <= tolerance { point_residual } else { 0.0 };
    let band = residual.max(point_remainder).max(BAND_FLOOR * tolerance);
    let within = (residual <= tolerance).then(|| max_norm_within(&g, &rho, &blocks, band)).flatten();
    let exact = within.is_some() || (residual <= tolerance && fit.exact);
    let (value, s) = match within {
        Some((mu, s)) => (Some(mu), s),
        None => ((residual <= tolerance).then(|| max_block_norm(&fit.s, &blocks)), fit.s.clone()),
    };
    let fit = MaxNormFit { s, exact, ..fit };
    let (mut tangential, mut spin, mut col) = (Vec::with_capacity(k), Vec::with_capacity(k), 0);
    for (c, b) in cs.iter().zip(&bases) {
        let t = b * rapier3d::na::Vector2::new(fit.s[col], fit.s[col + 1]) * c.f;
        tangential.push([t.x, t.y, t.z]);
        col += 2;
        spin.push(if c.spin > 0.0 { fit.s[col] * c.spin * c.f } else { 0.0 });
        col += usize::from(c.spin > 0.0);
    }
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
        exact: fit.exact,
    })
}

/// The point the moments balance about and, for collinear contacts, the unit
/// contact axis (see [`lift_friction`]). `None` when all contacts coincide.
fn balance_point(
    ps: &[Vector3<f64>],
    com: Vector3<f64>,
    force: &Vector3<f64>,
) -> Option<(Vector3<f64>, Option<Vector3<f64>>)> {
    // The line through the two farthest-apart contacts.
    let mut best = (0.0, 0, 0);
    for (i, p) in ps.iter().enumerate() {
        for (j, q) in ps.iter().enumerate().skip(i + 1) {
            let d = (q - p).norm();
            if d > best.0 {
                best = (d, i, j);
            }
        }
    }
    let (span, i, j) = best;
    if span.is_nan() || span <= COINCIDENT {
        return None;
    }
    let (origin, axis) = (ps[i], (ps[j] - ps[i]) / span);
    let off_line = |p: &Vector3<f64>| {
        let d = p - origin;
        (d - axis * d.dot(&axis)).norm()
    };
    if ps.iter().any(|p| off_line(p) > COLLINEAR_RTOL * span) {
        return Some((com, None));
    }
    // Swing: keep the axial coordinate and the distance from the axis, and hang
    // the COM on the −F side in the plane of the axis and F.
    let d = com - origin;
    let along = d.dot(&axis);
    let radius = (d - axis * along).norm();
    let f_perp = force - axis * force.dot(&axis);
    let swung = if f_perp.norm() > 1e-12 * force.norm() && f_perp.norm() > 0.0 {
        origin + axis * along - f_perp.normalize() * radius
    } else {
        com // F along the axis (or zero) has no moment about it: any angle balances.
    };
    Some((swung, Some(axis)))
}

#[cfg(test)]
#[path = "lift_friction_tests.rs"]
mod tests;
