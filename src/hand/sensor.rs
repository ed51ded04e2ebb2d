//! Fingertip sensors (intrinsic contact sensing, docs/algorithms.md §2): contact point,
//! inward normal and normal force from rapier's contact manifolds, plus sensor noise.

use rapier3d::geometry::{ColliderHandle, ColliderSet, NarrowPhase};

use super::contact::{FingerId, SensedContact};
use super::params::HandParams;
use crate::geometry::cross;
/// Re-exported for `world::physical_hand`, which imports it from here.
pub(crate) use crate::geometry::normalize;
use crate::rng::{standard_normal, PreshapeRng};

/// Largest mismatch (m) between a contact point's distance from the fingertip centre and the
/// fingertip radius for the point to count as a current contact of the sphere.
const STALE_TOLERANCE: f32 = 0.0015;

/// The exact reading of the fingertip collider `tip` against `object`, or `None` when the two
/// do not touch.
///
/// Point: the contact points on the object's surface (impulse-weighted when impulses are
/// present). Normal: the manifold normal oriented from the fingertip into the object. Force:
/// the sum of the normal impulses the solver applied (its `solver_manifolds`, which differ
/// from the geometric manifolds when contact clustering is on) divided by `dt`.
pub fn read_contact(
    narrow_phase: &NarrowPhase,
    colliders: &ColliderSet,
    finger: FingerId,
    tip: ColliderHandle,
    object: ColliderHandle,
    dt: f64,
) -> Option<SensedContact> {
    let (position, normal, force) = read_pair(narrow_phase, colliders, tip, object, dt, true)?;
    Some(SensedContact { finger, position, normal, force })
}

/// The exact reading (point, inward normal, force) of any hand collider `link` against
/// `object`, as [`read_contact`] reads a fingertip but without the sphere's stale-manifold
/// filter (a link is not a sphere).
pub fn read_link_contact(
    narrow_phase: &NarrowPhase,
    colliders: &ColliderSet,
    link: ColliderHandle,
    object: ColliderHandle,
    dt: f64,
) -> Option<([f64; 3], [f64; 3], f64)> {
    read_pair(narrow_phase, colliders, link, object, dt, false)
}

/// Point, inward normal and force of the contact between `a` and `object` (see
/// [`read_contact`]); with `sphere_filter`, points not on `a`'s ball are dropped as stale.
fn read_pair(
    narrow_phase: &NarrowPhase,
    colliders: &ColliderSet,
    a: ColliderHandle,
    object: ColliderHandle,
    dt: f64,
    sphere_filter: bool,
) -> Option<([f64; 3], [f64; 3], f64)> {
    let pair = narrow_phase.contact_pair(a, object)?;
    let a_first = pair.collider1 == a;
    let obj_pose = *colliders.get(object)?.position();
    let a_co = colliders.get(a)?;
    let centre = a_co.position().translation;
    let ball = if sphere_filter { a_co.shape().as_ball().map(|b| b.radius) } else { None };
    let impulse: f64 =
        pair.solver_manifolds().iter().flat_map(|m| m.points.iter()).map(|p| p.data.impulse as f64).sum();
    let (mut wsum, mut p, mut n) = (0.0, [0.0; 3], [0.0; 3]);
    let mut touching = false;
    for m in pair.manifolds() {
        let normal = if a_first { m.data.normal } else { -m.data.normal };
        for c in &m.points {
            if c.dist <= 0.0 || c.data.impulse > 0.0 {
                touching = true;
            }
            let local = if a_first { c.local_p2 } else { c.local_p1 };
            let wp = obj_pose * local;
            // A manifold left over from before a fingertip was repositioned (it lags one
            // step behind a direct joint change) is not a contact of the sphere where it is.
            if ball.is_some_and(|r| ((wp - centre).length() - r).abs() > STALE_TOLERANCE) {
                continue;
            }
            let w = if impulse > 0.0 {
                c.data.impulse as f64
            } else if c.dist <= 1e-5 {
                1.0
            } else {
                0.0
            };
            if w > 0.0 {
                wsum += w;
                for k in 0..3 {
                    p[k] += w * wp[k] as f64;
                    n[k] += w * normal[k] as f64;
                }
            }
        }
    }
    if !touching || wsum <= 0.0 {
        return None;
    }
    let nn = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    if nn <= 0.0 {
        return None;
    }
    Some((p.map(|x| x / wsum), n.map(|x| x / nn), impulse.max(0.0) / dt))
}

/// The reading with sensor noise added (docs/algorithms.md §2): isotropic Gaussian on the point
/// (σ = `noise_position` per axis), a Gaussian tilt of the normal (σ = `noise_normal_deg` per
/// tangent axis), and a relative Gaussian error on the force. Always draws six deviates, so
/// the stream stays aligned whatever the reading; returns the exact reading when noise is off.
pub fn add_noise(c: SensedContact, params: &HandParams, rng: &mut PreshapeRng) -> SensedContact {
    if !params.sensor_noise {
        return c;
    }
    let g: [f64; 6] = std::array::from_fn(|_| standard_normal(rng));
    let n = c.normal;
    // Tangent basis of the normal.
    let a = if n[0].abs() < 0.9 { [1.0, 0.0, 0.0] } else { [0.0, 1.0, 0.0] };
    let t1 = normalize(cross(n, a));
    let t2 = cross(n, t1);
    let s = params.noise_normal_deg.to_radians();
    let noisy_n = normalize([0, 1, 2].map(|k| n[k] + s * (g[3] * t1[k] + g[4] * t2[k])));
    SensedContact {
        finger: c.finger,
        position: [0, 1, 2].map(|k| c.position[k] + params.noise_position * g[k]),
        normal: noisy_n,
        force: (c.force * (1.0 + params.noise_force * g[5])).max(0.0),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{stream, Stage};

    #[test]
    fn noise_has_the_stated_spread_and_can_be_switched_off() {
        let c = SensedContact { finger: 1, position: [0.0; 3], normal: [1.0, 0.0, 0.0], force: 1.0 };
        let p = HandParams::default();
        let mut rng = stream(5, 0, Stage::Sensor);
        let n = 4000;
        let (mut sp, mut sa, mut sf) = (0.0, 0.0, 0.0);
        for _ in 0..n {
            let d = add_noise(c, &p, &mut rng);
            sp += d.position[0] * d.position[0];
            sa += d.normal[0].clamp(-1.0, 1.0).acos().powi(2);
            sf += (d.force - 1.0).powi(2);
        }
        let sp = (sp / n as f64).sqrt();
        let sa = (sa / n as f64 / 2.0).sqrt().to_degrees(); // two tangent axes
        let sf = (sf / n as f64).sqrt();
        assert!((sp - 0.001).abs() < 1e-4, "{sp}");
        assert!((sa - 3.0).abs() < 0.3, "{sa}");
        assert!((sf - 0.05).abs() < 0.005, "{sf}");
        assert_eq!(add_noise(c, &p.clone().noiseless(), &mut rng), c);
    }
}
