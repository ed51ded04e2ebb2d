//! The motions a grip's pushes leave free (docs/lift_friction.md, "The grip's free motions").
//!
//! The lift's grip holds each fingertip stiffly across its push direction u_i and pushes along
//! it with a set force (`lift_test`). A rigid motion (v, ω) of the object that moves every
//! stuck contact only along its push, (v + ω × r_i) ∥ u_i, stretches none of the stiff
//! springs: a squeeze across opposed faces may shift along itself, a pinch across two faces of
//! a wedge may turn about the vertical through the vertex. With constant pushes nothing
//! resists such a motion, and the least imbalance (the sensed normals' noise, a contact off
//! centre) drives the object along it. So the grip also stiffens exactly these motions: the
//! displacements e_i = u_i · (v + ω × r_i) they give the fingertips span a subspace of R^k, and
//! the grip adds −K e_∥ (e_∥ the fingertips' displacements along their pushes, projected onto
//! that subspace) to the pushes. Two fingers leave one such motion (and a turn about the line
//! through their contacts, which moves neither); three fingers in general none, and their grip
//! is unchanged.

use rapier3d::na::{DVector, Matrix6, SymmetricEigen, Vector3, Vector6};

/// Eigenvalues of CᵀC below this fraction of the largest mark a free motion.
const FREE_RTOL: f64 = 1e-9;

/// An orthonormal basis (vectors of length k) of the push displacements e of the rigid motions
/// that move each of the k contacts `points` only along its push `push` (unit, same frame and
/// order; module doc). Empty when the inputs differ in length or hold fewer than two contacts.
pub fn free_push_displacements(points: &[[f64; 3]], push: &[[f64; 3]]) -> Vec<Vec<f64>> {
    let k = points.len();
    if k != push.len() || k < 2 {
        return Vec::new();
    }
    let centre = points.iter().fold(Vector3::zeros(), |s, p| s + Vector3::from(*p)) / k as f64;
    let arms: Vec<Vector3<f64>> = points.iter().map(|p| Vector3::from(*p) - centre).collect();
    let pushes: Vec<Vector3<f64>> = push.iter().map(|u| Vector3::from(*u).normalize()).collect();
    // CᵀC with C's rows [b ; r × b], for two directions b ⊥ u_i per contact.
    let mut ctc = Matrix6::zeros();
    for (r, u) in arms.iter().zip(&pushes) {
        let helper = if u.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
        let b1 = u.cross(&helper).normalize();
        for b in [b1, u.cross(&b1)] {
            let m = r.cross(&b);
            let row = Vector6::new(b.x, b.y, b.z, m.x, m.y, m.z);
            ctc += row * row.transpose();
        }
    }
    if ctc.iter().any(|x| !x.is_finite()) {
        return Vec::new();
    }
    let eig = SymmetricEigen::new(ctc);
    let largest = eig.eigenvalues.iter().cloned().fold(0.0, f64::max);
    let mut basis: Vec<DVector<f64>> = Vec::new();
    // Each free motion's displacements, orthonormalised against the ones already kept
    // (the scale of a displacement is that of a unit motion, so the tolerance is relative).
    for (j, &value) in eig.eigenvalues.iter().enumerate() {
        if value > FREE_RTOL * largest {
            continue;
        }
        let m = eig.eigenvectors.column(j);
        let (v, w) = (Vector3::new(m[0], m[1], m[2]), Vector3::new(m[3], m[4], m[5]));
        let mut e = DVector::from_iterator(k, arms.iter().zip(&pushes).map(|(r, u)| u.dot(&(v + w.cross(r)))));
        let scale = e.norm();
        for b in &basis {
            e -= b * b.dot(&e);
        }
        if e.norm() > 1e-6 * scale.max(1e-12) && e.norm() > 1e-12 {
            basis.push(e.normalize());
        }
    }
    basis.into_iter().map(|b| b.iter().copied().collect()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_opposed_squeeze_may_shift_along_itself() {
        let b = free_push_displacements(&[[-0.02, 0.0, 0.0], [0.02, 0.0, 0.0]], &[[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]]);
        // One motion moves the contacts: the shift along the squeeze, e = (1, −1)/√2 up to sign.
        assert_eq!(b.len(), 1);
        assert!((b[0][0] + b[0][1]).abs() < 1e-9 && (b[0][0].abs() - 0.5f64.sqrt()).abs() < 1e-9);
    }

    #[test]
    fn a_wedge_pinch_may_turn_about_its_vertex() {
        // Two faces of a 60° wedge with its vertex at the origin, contacts 30 and 40 mm out,
        // pushed along the faces' inward normals: the turn about the vertical through the
        // vertex moves them along their normals by 30 and 40 mm per radian (the other free
        // motion, a turn about the line through the contacts, moves neither).
        let (a, b) = (30f64.to_radians(), -30f64.to_radians());
        let p = [[0.03 * a.cos(), 0.03 * a.sin(), 0.0], [0.04 * b.cos(), 0.04 * b.sin(), 0.0]];
        let u = [[a.sin(), -a.cos(), 0.0], [-b.sin(), b.cos(), 0.0]];
        let basis = free_push_displacements(&p, &u);
        assert_eq!(basis.len(), 1);
        assert!((basis[0][0].abs() / basis[0][1].abs() - 0.75).abs() < 1e-9);
    }

    #[test]
    fn three_fingers_around_a_triangle_leave_nothing_free() {
        let p: Vec<[f64; 3]> =
            (0..3).map(|i| (i as f64 * 120f64).to_radians()).map(|t| [0.02 * t.cos(), 0.02 * t.sin(), 0.0]).collect();
        let u: Vec<[f64; 3]> = p.iter().map(|q| [-q[0] / 0.02, -q[1] / 0.02, 0.0]).collect();
        assert!(free_push_displacements(&p, &u).is_empty());
    }
}
