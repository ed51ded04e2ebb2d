//! The turn of a two-finger pinch whose fingers leave it free to rotate (docs/lift_friction.md,
//! "Pinches that turn").
//!
//! Two fingertip spheres (radius ρ) on two flat faces push with constant forces f_i along
//! fixed horizontal directions u_i and are held stiffly only across them. A turn of the object
//! about the vertical through P, where the lines through the contacts across u_i meet (the
//! vertex between the faces, for pushes along the face normals), moves each contact along its
//! u_i, so no spring and no friction resists it. Turned by θ, face i tilts under its sphere,
//! which must back away by ρ (sec θ − 1) to stay tangent, and the contact's offset a_i along
//! the face from P moves it by a_i tan θ. The pushes' potential U(θ) = −Σ f_i (a_i tan θ −
//! ρ sec θ) is stationary where
//!
//! ```text
//! sin θ* = Σ f_i a_i / Σ f_i ρ        a_i = ((p_i − P) × u_i)_z
//! ```
//!
//! (Σ f_i a_i is the pushes' moment about P). U'' = Σ f_i ρ / cos θ* > 0 there, so the pinch
//! settles turned by θ*; with |Σ f_i a_i| ≥ Σ f_i ρ it has no equilibrium and turns until the
//! grasp breaks. A pinch held "where it is" therefore needs its contacts within 2ρ sin θ_max of
//! balancing about P: about 0.7 mm for 8 mm spheres and the default 2.6° bound.
//!
//! Simplifications: the pushes are taken along the faces' normals (the sensed normal's noise
//! changes the balance by a term of the order of its angle); the lift's vertical load and the
//! friction do no work along the turn and are left out; the turn is that of the statics, not
//! how fast it comes.

use rapier3d::na::Vector2;

use super::lift_friction::LiftContact;

/// The lines across the two pushes must meet within this multiple of the contacts' distance
/// from their midpoint for the free motion to be a turn within the grasp; farther (nearly
/// opposed pushes, as on a cube) it is a sideways shift along the squeeze, which turns nothing.
pub const PINCH_REACH: f64 = 2.0;

/// The predicted turn θ* (rad) of a two-finger pinch (module doc), π/2 when it has no
/// equilibrium; `None` when the model does not apply: other than two contacts, a contact not
/// on a flat face (`on_face`), pushes without a horizontal part, or lines across the pushes
/// that meet beyond [`PINCH_REACH`] (or not at all). `push` holds the unit push directions in
/// `contacts` order; `tip_radius` is ρ (m).
pub fn pinch_turn(contacts: &[LiftContact], push: &[[f64; 3]], on_face: &[bool], tip_radius: f64) -> Option<f64> {
    if contacts.len() != 2 || push.len() != 2 || on_face.len() != 2 || !on_face.iter().all(|&f| f) {
        return None;
    }
    if !(tip_radius.is_finite() && tip_radius > 0.0) {
        return None;
    }
    let p: Vec<Vector2<f64>> = contacts.iter().map(|c| Vector2::new(c.position[0], c.position[1])).collect();
    let mut u = Vec::with_capacity(2);
    let mut f = Vec::with_capacity(2);
    for (s, c) in push.iter().zip(contacts) {
        let h = Vector2::new(s[0], s[1]);
        let n = h.norm();
        if !(n > 0.1 && c.normal_force.is_finite() && c.normal_force > 0.0) {
            return None;
        }
        u.push(h / n);
        // Only the horizontal part of the push acts in the turn.
        f.push(c.normal_force * n);
    }
    // P = p_1 + λ t_1 on both lines across the pushes (t_i ⊥ u_i): λ = (d × t_2) / (t_1 × t_2).
    let cross = |a: Vector2<f64>, b: Vector2<f64>| a.x * b.y - a.y * b.x;
    let t: Vec<Vector2<f64>> = u.iter().map(|v| Vector2::new(-v.y, v.x)).collect();
    let (d, det) = (p[1] - p[0], cross(t[0], t[1]));
    let span = d.norm();
    if !(det.abs() > 1e-9 && span.is_finite() && span > 1e-9) {
        return None;
    }
    let vertex = p[0] + t[0] * (cross(d, t[1]) / det);
    let reach = (vertex - (p[0] + p[1]) * 0.5).norm();
    if reach.is_nan() || reach > PINCH_REACH * span {
        return None;
    }
    let moment: f64 = (0..2).map(|i| f[i] * cross(p[i] - vertex, u[i])).sum();
    let restoring: f64 = f.iter().map(|fi| fi * tip_radius).sum();
    let ratio = (moment / restoring).abs();
    Some(if ratio >= 1.0 { std::f64::consts::FRAC_PI_2 } else { ratio.asin() })
}

#[cfg(test)]
#[path = "pinch_turn_tests.rs"]
mod tests;
