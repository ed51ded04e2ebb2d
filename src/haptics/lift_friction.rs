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
//! Both call the SVD and cone program of `mu0.rs` (`least_max_norm`).

use rapier3d::na::{DMatrix, DVector, Vector3};

use super::mu0::{least_max_norm, max_pair_norm, tangent_forces};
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
}

impl From<&SensedContact> for LiftContact {
    /// A sensed contact with its sensed normal force as the commanded one.
    fn from(c: &SensedContact) -> Self {
        Self { position: c.position, normal: c.normal, normal_force: c.force }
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
    /// The unit direction of the contact line when the contacts are collinear:
    /// the moment about it was dropped (see [`lift_friction`]).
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
            axis: None,
            balance_point: center_of_mass,
            length: 0.0,
            null_dim: 0,
            exact: false,
        }
    }
}

/// The least friction coefficient μ with which constant normal forces f_i n_i
/// and tangential forces t_i (‖t_i‖ ≤ μ f_i) exert `required_force` F (N, world;
/// e.g. [0, 0, m (g + a)] for a lift) on the object with no moment about
/// `center_of_mass`.
///
/// Second-order cone program: t_i = f_i B_i s_i, minimise max_i ‖s_i‖ over the
/// least-squares set of `G s + ρ = 0`, with columns f_i [b_ij ; P (r_i × b_ij) / L],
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
/// moment holds by itself once the forces balance. Three or more
/// non-collinear contacts balance the full moment.
///
/// Fewer than two distinct contact points, a zero normal, a normal force that
/// is not positive or any non-finite input give `value: None`; never panics.
pub fn lift_friction(contacts: &[LiftContact], center_of_mass: [f64; 3], required_force: [f64; 3]) -> LiftFriction {
    let k = contacts.len();
    let none = || LiftFriction::none(k, center_of_mass);
    let finite = |v: &[f64; 3]| v.iter().all(|x| x.is_finite());
    if k < 2 || !finite(&center_of_mass) || !finite(&required_force) {
        return none();
    }
    let mut ps = Vec::with_capacity(k);
    let mut ns = Vec::with_capacity(k);
    let mut fs = Vec::with_capacity(k);
    for c in contacts {
        let n = Vector3::from(c.normal);
        let norm = n.norm();
        let force_ok = c.normal_force.is_finite() && c.normal_force > 0.0;
        if !(finite(&c.position) && finite(&c.normal) && norm >= 1e-12 && force_ok) {
            return none();
        }
        ps.push(Vector3::from(c.position));
        ns.push(n / norm);
        fs.push(c.normal_force);
    }
    let force = Vector3::from(required_force);
    let Some((com, axis)) = balance_point(&ps, Vector3::from(center_of_mass), &force) else {
        return none();
    };
    let arms: Vec<Vector3<f64>> = ps.iter().map(|p| p - com).collect();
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
    let bases: Vec<_> = ns.iter().map(tangent_basis).collect();
    // The scaled wrench [v ; P (r × v) / L] of a force v at arm r.
    let wrench = |r: &Vector3<f64>, v: &Vector3<f64>| {
        let m = r.cross(v) / length;
        DVector::from_iterator(rows, (0..3).map(|a| v[a]).chain(moment_rows.iter().map(|e| e.dot(&m))))
    };
    let mut g = DMatrix::zeros(rows, 2 * k);
    let mut rho = DVector::zeros(rows);
    for i in 0..k {
        for j in 0..2 {
            g.set_column(2 * i + j, &wrench(&arms[i], &(bases[i].column(j) * fs[i])));
        }
        rho += wrench(&arms[i], &(ns[i] * fs[i]));
    }
    for a in 0..3 {
        rho[a] -= force[a];
    }
    let Some(fit) = least_max_norm(&g, &rho) else {
        return none();
    };
    let residual = fit.residual_sq.sqrt();
    let tolerance = LIFT_RESIDUAL_RTOL * fs.iter().cloned().fold(force.norm(), f64::max);
    let value = (residual <= tolerance).then(|| max_pair_norm(&fit.s, k));
    let s = DVector::from_iterator(2 * k, fit.s.iter().enumerate().map(|(j, x)| x * fs[j / 2]));
    LiftFriction {
        value,
        residual,
        tolerance,
        tangential: tangent_forces(&bases, &s),
        axis: axis.map(|a| [a.x, a.y, a.z]),
        balance_point: [com.x, com.y, com.z],
        length,
        null_dim: fit.null_dim,
        exact: fit.exact,
    }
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

/// Peak acceleration (m/s²) of the lift's cosine position profile
/// z(t) = h/2 · (1 − cos(π t / T)) over 0 ≤ t ≤ T: π² h / (2 T²).
///
/// ż = (π h / 2T) · sin(π t / T) and z̈ = (π² h / 2T²) · cos(π t / T), largest
/// in magnitude at t = 0 (accelerating) and t = T (decelerating), where
/// the contacts must exert m (g + a) and m (g − a). For h = 0.05 m and
/// T = 0.15 s, a ≈ 10.97 m/s², more than g. Meaningful for `time` > 0.
pub fn cosine_lift_peak_acceleration(height: f64, time: f64) -> f64 {
    std::f64::consts::PI.powi(2) * height / (2.0 * time * time)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn antipodal(f: f64) -> Vec<LiftContact> {
        vec![
            LiftContact { position: [-0.02, 0.0, 0.0], normal: [1.0, 0.0, 0.0], normal_force: f },
            LiftContact { position: [0.02, 0.0, 0.0], normal: [-1.0, 0.0, 0.0], normal_force: f },
        ]
    }

    #[test]
    fn peak_acceleration_of_the_default_lift() {
        let a = cosine_lift_peak_acceleration(0.05, 0.15);
        assert!((a - 10.966227112321507).abs() < 1e-9, "{a}");
        // Twice the time, a quarter of the acceleration.
        assert!((cosine_lift_peak_acceleration(0.05, 0.3) - a / 4.0).abs() < 1e-12);
    }

    #[test]
    fn degenerate_input_is_none_without_panic() {
        let one = &antipodal(1.0)[..1];
        assert_eq!(lift_friction(one, [0.0; 3], [0.0, 0.0, 1.0]).value, None);
        assert_eq!(lift_friction(&[], [0.0; 3], [0.0, 0.0, 1.0]).value, None);
        let mut cs = antipodal(1.0);
        cs[1].normal_force = 0.0;
        assert_eq!(lift_friction(&cs, [0.0; 3], [0.0, 0.0, 1.0]).value, None);
        cs[1].normal_force = -1.0;
        assert_eq!(lift_friction(&cs, [0.0; 3], [0.0, 0.0, 1.0]).value, None);
        let mut cs = antipodal(1.0);
        cs[0].position[2] = f64::NAN;
        assert_eq!(lift_friction(&cs, [0.0; 3], [0.0, 0.0, 1.0]).value, None);
        let mut cs = antipodal(1.0);
        cs[0].normal = [0.0; 3];
        assert_eq!(lift_friction(&cs, [0.0; 3], [0.0, 0.0, 1.0]).value, None);
        cs[0].normal = [f64::INFINITY, 0.0, 0.0];
        assert_eq!(lift_friction(&cs, [0.0; 3], [0.0, 0.0, 1.0]).value, None);
        cs[0].normal = [1.0, 0.0, 0.0];
        cs[0].normal_force = f64::NAN;
        assert_eq!(lift_friction(&cs, [0.0; 3], [0.0, 0.0, 1.0]).value, None);
        let cs = antipodal(1.0);
        assert_eq!(lift_friction(&cs, [f64::NAN; 3], [0.0, 0.0, 1.0]).value, None);
        assert_eq!(lift_friction(&cs, [0.0; 3], [0.0, f64::INFINITY, 1.0]).value, None);
        // Two fingers on the same point are one contact.
        let mut cs = antipodal(1.0);
        cs[1].position = cs[0].position;
        let r = lift_friction(&cs, [0.0; 3], [0.0, 0.0, 1.0]);
        assert_eq!(r.value, None);
        assert_eq!(r.tangential.len(), 2);
    }

    #[test]
    fn two_contacts_on_one_face_are_infeasible() {
        // Both normals +x: the net 2 N push cannot be cancelled by friction ⊥ x.
        let cs = [
            LiftContact { position: [-0.02, -0.01, 0.0], normal: [1.0, 0.0, 0.0], normal_force: 1.0 },
            LiftContact { position: [-0.02, 0.01, 0.0], normal: [1.0, 0.0, 0.0], normal_force: 1.0 },
        ];
        let r = lift_friction(&cs, [0.0; 3], [0.0, 0.0, 0.5]);
        assert_eq!(r.value, None);
        assert!((r.residual - 2.0).abs() < 1e-9, "{r:?}");
    }
}
