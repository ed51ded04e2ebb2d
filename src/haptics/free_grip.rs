//! The lift's least friction with the grip's free motions stiffened (docs/lift_friction.md,
//! "The grip's free motions").
//!
//! Where the pushes leave the object a motion no stiff spring resists (`world::grip_modes`),
//! the grip resists it with a weak spring along the pushes: the object settles a little along
//! it, and the normal forces change by Δ = −K e_∥, e_∥ within the span of the free motions'
//! push displacements. The balance may therefore use normal-force changes Σ_i β_i n_i (forces)
//! and Σ_i β_i r_i × n_i (moments) for every β in that span, in whatever amount: a pinch across
//! two faces of a wedge is held against the pushes' moment about its vertex, an opposed
//! squeeze against an unequal pair of pushes. Like the friction forces, their size is the one
//! of least μ among those that balance (the grip's springs settle on one of them; the balance
//! gives the friction that the most favourable one needs). Two fingers have a span of
//! dimension one: where the rigid balance of two horizontal pushes is infeasible (the pinch's
//! vertical moment), it fills the missing rank.

use rapier3d::na::Vector3;

use super::lift_balance::{balance, validated};
use super::lift_friction::{rigid_lift_friction, LiftContact, LiftFriction};
use crate::geometry::{cross, normalize};
use crate::world::grip_modes::free_push_displacements;

/// [`rigid_lift_friction`] of `contacts` pushed along the unit directions `push` (world, same
/// order), with the normal-force changes of the grip's free motions free to take any size
/// (module doc); the plain rigid balance when `stiffened` is false (the grip leaves those
/// motions free) or no motion is free.
pub fn free_grip_lift_friction(
    contacts: &[LiftContact],
    push: &[[f64; 3]],
    center_of_mass: [f64; 3],
    required_force: [f64; 3],
    stiffened: bool,
) -> LiftFriction {
    free_grip_balance(contacts, push, center_of_mass, required_force, stiffened, None)
}

/// [`free_grip_lift_friction`] with the moment about `axis` (through the centre of mass's
/// balance) left out when given.
pub fn free_grip_balance(
    contacts: &[LiftContact],
    push: &[[f64; 3]],
    center_of_mass: [f64; 3],
    required_force: [f64; 3],
    stiffened: bool,
    axis: Option<[f64; 3]>,
) -> LiftFriction {
    let points: Vec<[f64; 3]> = contacts.iter().map(|c| c.position).collect();
    let basis = if stiffened { free_push_displacements(&points, push) } else { Vec::new() };
    if basis.is_empty() && axis.is_none() {
        return rigid_lift_friction(contacts, center_of_mass, required_force);
    }
    // The balance's normal forces are those it is given; the free motions change them by
    // Σ_b β_b b_i. Re-solving with the changed forces until the change vanishes makes μ the ratio
    // of friction to the normal forces the grip settles on, not to the commanded ones.
    let solve = |cs: &[LiftContact]| {
        let free = free_wrenches(cs, &basis, center_of_mass);
        rigid_lift_friction_with(cs, center_of_mass, required_force, &free, axis)
    };
    let mut cs = contacts.to_vec();
    let mut result = solve(&cs);
    for _ in 0..SETTLE_SOLVES {
        if result.value.is_none() || result.free_amounts.len() != basis.len() {
            break;
        }
        let mut largest: f64 = 0.0;
        for (i, c) in cs.iter_mut().enumerate() {
            let change: f64 = basis.iter().zip(&result.free_amounts).map(|(b, beta)| beta * b[i]).sum();
            c.normal_force += change;
            largest = largest.max(change.abs() / c.normal_force.abs());
        }
        if cs.iter().any(|c| c.normal_force.is_nan() || c.normal_force <= 0.0) {
            return LiftFriction::none(cs.len(), center_of_mass);
        }
        result = solve(&cs);
        if largest < SETTLED_RTOL {
            break;
        }
    }
    result
}

/// [`rigid_lift_friction`] with `free` wrenches (force, moment about the centre of mass, world)
/// that the grip adds in whatever amount the balance needs: the normal-force changes of the
/// grip's free motions (`grip_modes`).
fn rigid_lift_friction_with(
    contacts: &[LiftContact],
    center_of_mass: [f64; 3],
    required_force: [f64; 3],
    free: &[([f64; 3], [f64; 3])],
    axis: Option<[f64; 3]>,
) -> LiftFriction {
    let k = contacts.len();
    let axis = axis.map(Vector3::from);
    let free: Vec<(Vector3<f64>, Vector3<f64>)> =
        free.iter().map(|(f, m)| (Vector3::from(*f), Vector3::from(*m))).collect();
    match validated(contacts, center_of_mass, required_force) {
        Some((cs, com, force)) => {
            balance(&cs, com, &force, axis, &free).unwrap_or_else(|| LiftFriction::none(k, center_of_mass))
        }
        None => LiftFriction::none(k, center_of_mass),
    }
}

/// Re-solves of [`free_grip_lift_friction`] at most (unsettled after them, the last is kept).
const SETTLE_SOLVES: usize = 20;

/// The relative normal-force change below which those re-solves stop.
const SETTLED_RTOL: f64 = 1e-9;

/// The wrenches (force, moment about `center_of_mass`) of normal-force changes β_i = b_i at the
/// `contacts`, one per vector b of `basis`.
fn free_wrenches(contacts: &[LiftContact], basis: &[Vec<f64>], center_of_mass: [f64; 3]) -> Vec<([f64; 3], [f64; 3])> {
    basis
        .iter()
        .map(|b| {
            let (mut force, mut moment) = ([0.0; 3], [0.0; 3]);
            for (c, &beta) in contacts.iter().zip(b) {
                let n = normalize(c.normal);
                let m = cross([0, 1, 2].map(|k| c.position[k] - center_of_mass[k]), n);
                for k in 0..3 {
                    force[k] += beta * n[k];
                    moment[k] += beta * m[k];
                }
            }
            (force, moment)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two point contacts on the faces of a 60° wedge (vertex at the origin, faces at ±30°),
    /// 30 and 40 mm from the vertex, each pushed with 2 N along its inward normal, no load.
    fn wedge_pinch() -> (Vec<LiftContact>, Vec<[f64; 3]>) {
        let (c, s) = (30f64.to_radians().cos(), 30f64.to_radians().sin());
        let contacts = vec![
            LiftContact {
                position: [0.03 * c, 0.03 * s, 0.0],
                normal: [s, -c, 0.0],
                normal_force: 2.0,
                spin_radius: 0.0,
            },
            LiftContact {
                position: [0.04 * c, -0.04 * s, 0.0],
                normal: [s, c, 0.0],
                normal_force: 2.0,
                spin_radius: 0.0,
            },
        ];
        let push = contacts.iter().map(|k| k.normal).collect();
        (contacts, push)
    }

    #[test]
    fn a_wedge_pinch_is_held_by_its_stiffened_turn_with_the_closed_form_friction() {
        let (contacts, push) = wedge_pinch();
        let com = [0.02, 0.0, 0.0];
        // Constant pushes leave the vertical moment about the vertex unbalanced: no friction holds.
        assert_eq!(free_grip_lift_friction(&contacts, &push, com, [0.0; 3], false).value, None);
        // The stiffened turn shifts the normal forces until d₁ N₁ = d₂ N₂ with N₁ = f + β d₁,
        // N₂ = f − β d₂: β = f (d₂ − d₁) / (d₁² + d₂²). The horizontal balance along the faces
        // (friction τ_i along face i) then gives τ₁ + τ₂ = −(N₁ + N₂) tan 30° and
        // τ₁ − τ₂ = √3 (N₁ − N₂); μ is the larger |τ_i| / N_i.
        let (f, d1, d2) = (2.0, 0.03, 0.04);
        let beta = f * (d2 - d1) / (d1 * d1 + d2 * d2);
        let (n1, n2) = (f + beta * d1, f - beta * d2);
        let (sum, diff) = (-(n1 + n2) * 30f64.to_radians().tan(), 3f64.sqrt() * (n1 - n2));
        let (t1, t2) = ((sum + diff) / 2.0, (sum - diff) / 2.0);
        let expected = (t1.abs() / n1).max(t2.abs() / n2);
        let mu = free_grip_lift_friction(&contacts, &push, com, [0.0; 3], true).value.unwrap();
        assert!((mu - expected).abs() < 1e-6, "{mu} against {expected}");
        assert!((expected - 0.9622).abs() < 1e-3);
    }

    #[test]
    fn three_fingers_are_the_plain_rigid_balance() {
        let contacts: Vec<LiftContact> = (0..3)
            .map(|i| (i as f64 * 120f64).to_radians())
            .map(|t| LiftContact {
                position: [0.02 * t.cos(), 0.02 * t.sin(), 0.0],
                normal: [-t.cos(), -t.sin(), 0.0],
                normal_force: 2.0,
                spin_radius: 0.0015,
            })
            .collect();
        let push: Vec<[f64; 3]> = contacts.iter().map(|c| c.normal).collect();
        let load = [0.0, 0.0, 1.2];
        let free = free_grip_lift_friction(&contacts, &push, [0.001, 0.0, 0.0], load, true);
        assert_eq!(free, rigid_lift_friction(&contacts, [0.001, 0.0, 0.0], load));
    }
}
