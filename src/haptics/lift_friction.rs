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

use rapier3d::na::Vector3;

use super::lift_balance::{balance, validated, COINCIDENT};
pub use super::lift_balance::{LiftContact, LiftFriction, LIFT_RESIDUAL_RTOL};

/// Contacts whose distances from the line through the two farthest-apart ones
/// are all below this fraction of that pair's separation count as collinear.
pub const COLLINEAR_RTOL: f64 = 1e-6;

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
    let Some((cs, com, force)) = validated(contacts, center_of_mass, required_force) else {
        return none();
    };
    let ps: Vec<Vector3<f64>> = cs.iter().map(|c| c.p).collect();
    let Some((swung, axis)) = balance_point(&ps, com, &force) else {
        return none();
    };
    let Some(a) = axis.filter(|_| may_swing) else {
        return balance(&cs, com, &force, None, &[]).unwrap_or_else(none);
    };
    let hanging = balance(&cs, swung, &force, Some(a), &[]);
    let rigid = cs.iter().any(|c| c.spin > 0.0).then(|| balance(&cs, com, &force, None, &[])).flatten();
    let mu = |r: &Option<LiftFriction>| r.as_ref().and_then(|r| r.value).unwrap_or(f64::INFINITY);
    let best = if mu(&rigid) < mu(&hanging) { rigid } else { hanging };
    best.unwrap_or_else(none)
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
