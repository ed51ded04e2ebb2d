//! Spin (torsional) friction of a soft fingertip: the moment about the contact normal that
//! a finite contact patch resists and a point contact cannot (docs/physics.md, "Soft-finger
//! spin friction").
//!
//! rapier's contacts between a multibody link and a rigid body use per-point Coulomb friction
//! only (its "twist" friction exists for rigid-body pairs under the simplified friction model,
//! never for multibodies). One sphere touching a face is one contact point, so a two-finger
//! grasp offered no resistance at all to turning about the line through its contacts: a lifted
//! cube whose centre of mass was a few millimetres off that line swung through 180° and back
//! for the whole hold. A real fingertip is a rubber pad that flattens into a patch of radius a;
//! Coulomb friction integrated over a Hertzian pressure distribution gives a spin moment of
//! at most (3π/16) μ a f_n before the patch slides in rotation.
//!
//! This module adds that moment as a velocity-level Coulomb constraint solved once per step
//! before rapier's own solver: the torque impulse that would cancel the object's spin relative
//! to the fingertip about the normal, clamped to the patch's capacity. The impulse never
//! reverses the relative spin (it at most stops it), so it only dissipates energy.
//!
//! Simplifications, stated: the effective inertia is the object's alone (the position-controlled
//! finger is treated as much stiffer about its contact normal than the object is light), the
//! normal force is last step's contact force, and a is a constant (Hertz gives a ∝ f^⅓).

use rapier3d::dynamics::{RigidBodyHandle, RigidBodySet};
use rapier3d::math::Vector;

use crate::hand::SensedContact;

/// (3π/16): the spin moment of a Hertzian patch of radius a sliding in rotation under normal
/// force f with friction μ is (3π/16) μ a f (uniform pressure would give 2/3).
pub const HERTZ_SPIN_FACTOR: f64 = 3.0 * std::f64::consts::PI / 16.0;

/// The effective spin radius of a patch of radius `patch_radius` (m): the length ρ with
/// |τ| ≤ μ ρ f_n, used alike by the simulation and the lift prediction (`haptics::lift_friction`).
pub fn spin_radius(patch_radius: f64) -> f64 {
    HERTZ_SPIN_FACTOR * patch_radius.max(0.0)
}

/// The fraction of a stuck patch's accumulated twist that one step's impulse turns back
/// (`apply_spin_friction`). Under a steady moment the twist settles at (moment dt² / I) / β
/// instead of growing; each of k contacts on one axis corrects the same twist, so k β < 2
/// keeps the correction from overshooting (0.3: stable for up to six).
pub const TWIST_CORRECTION: f64 = 0.3;

/// The spin of `object` relative to `tip` about the unit `normal` (rad/s), `None` when a body
/// is missing or the value is not finite.
pub fn relative_spin(
    bodies: &RigidBodySet,
    object: RigidBodyHandle,
    tip: RigidBodyHandle,
    normal: [f64; 3],
) -> Option<f64> {
    let [x, y, z] = normal;
    let norm = (x * x + y * y + z * z).sqrt();
    let n = Vector::new((x / norm) as f32, (y / norm) as f32, (z / norm) as f32);
    let spin = (bodies.get(object)?.angvel() - bodies.get(tip)?.angvel()).dot(n) as f64;
    (norm > 0.0 && spin.is_finite()).then_some(spin)
}

/// Applies one step's spin friction at the fingertip `contact` between `object` and the
/// fingertip link `tip`: a torque impulse on the object about the contact normal that stops
/// their relative spin and turns back a fraction [`TWIST_CORRECTION`] of the `twist` (rad) the
/// stuck patch has accumulated, at most μ ρ f_n dt (`moment_per_newton` = μ ρ, in m), and the
/// reaction as a torque on the tip for this step. Returns whether a torque was put on `tip` (the caller resets it after the step).
///
/// `twist` is the patch's state: the relative turn about the normal since it last stuck, grown
/// by the caller with [`relative_spin`] before any patch of this step acts (so each patch
/// counts the turn the last step integrated, not what an earlier patch's impulse left), and
/// restarted here at 0 when the impulse hits the capacity (the patch slides in rotation) or
/// there is nothing to apply. Without it the patch would creep: the impulse cancels the spin
/// that gravity's moment adds in one step, but rapier's step adds it again before integrating,
/// so a held object would turn by moment·dt²/I every step however far the moment is below the
/// capacity (several degrees over a lift test).
pub fn apply_spin_friction(
    bodies: &mut RigidBodySet,
    object: RigidBodyHandle,
    tip: RigidBodyHandle,
    contact: &SensedContact,
    moment_per_newton: f64,
    dt: f64,
    twist: &mut f64,
) -> bool {
    let capacity = moment_per_newton * contact.force * dt;
    let [x, y, z] = contact.normal;
    let norm = (x * x + y * y + z * z).sqrt();
    if !(capacity > 0.0 && norm > 0.0 && dt > 0.0) {
        *twist = 0.0;
        return false;
    }
    let n = Vector::new((x / norm) as f32, (y / norm) as f32, (z / norm) as f32);
    let Some(tip_spin) = bodies.get(tip).map(|b| b.angvel()) else { return false };
    let Some(body) = bodies.get_mut(object) else { return false };
    let relative_spin = (body.angvel() - tip_spin).dot(n) as f64;
    let inverse_inertia = n.dot(body.mass_properties().effective_world_inv_inertia * n) as f64;
    if !(inverse_inertia > 0.0 && relative_spin.is_finite()) {
        *twist = 0.0;
        return false;
    }
    let wanted = (relative_spin + TWIST_CORRECTION * *twist / dt) / inverse_inertia;
    let impulse = wanted.clamp(-capacity, capacity);
    if impulse != wanted {
        *twist = 0.0;
    }
    body.apply_torque_impulse(-n * impulse as f32, true);

    match bodies.get_mut(tip) {
        Some(t) => {
            t.add_torque(n * (impulse / dt) as f32, true);
            true
        }
        None => false,
    }
}
