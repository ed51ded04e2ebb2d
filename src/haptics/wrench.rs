//! The wrench residual of equal unit normal squeezes (docs/algorithms.md §3).
//!
//! Contacts i = 1..k with positions p_i and inward unit normals n_i; the
//! reference point is their mean c, the moment arms r_i = p_i − c, and the
//! characteristic length L = mean |r_i| floored at [`LENGTH_FLOOR`] makes
//! moments commensurate with forces:
//!
//! ```text
//! w_i = [ n_i ; (r_i × n_i) / L ]      ρ = Σ w_i = [ρ_f ; ρ_m]      ε = ρᵀρ
//! ```

use rapier3d::na::{DMatrix, Matrix3x2, Vector3, Vector6};

use crate::hand::SensedContact;

/// Default floor of the characteristic length L (m): 10 mm (docs/algorithms.md §3, design choice).
pub const LENGTH_FLOOR: f64 = 0.010;

/// Why a set of contacts has no wrench.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum WrenchError {
    /// No contacts were given.
    #[error("no contacts")]
    Empty,
    /// Positions and normals differ in number.
    #[error("{positions} positions but {normals} normals")]
    Mismatch {
        /// Number of positions.
        positions: usize,
        /// Number of normals.
        normals: usize,
    },
    /// A coordinate is NaN or infinite.
    #[error("contact {0}: non-finite position or normal")]
    NonFinite(usize),
    /// A normal has (nearly) zero length and cannot be normalised.
    #[error("contact {0}: zero normal")]
    ZeroNormal(usize),
    /// The length floor is not positive.
    #[error("length floor must be positive, got {0}")]
    BadFloor(f64),
}

/// The contact geometry of one grasp configuration and its wrench residual.
#[derive(Debug, Clone, PartialEq)]
pub struct GraspWrench {
    /// Reference point c: the mean contact position (m).
    pub center: Vector3<f64>,
    /// Characteristic length L (m): mean |r_i|, floored.
    pub length: f64,
    /// Moment arms r_i = p_i − c (m).
    pub arms: Vec<Vector3<f64>>,
    /// Inward unit normals n_i (normalised on construction).
    pub normals: Vec<Vector3<f64>>,
    /// Residual ρ = G_n · 1 = [Σ n_i ; Σ (r_i × n_i) / L].
    pub residual: Vector6<f64>,
}

impl GraspWrench {
    /// Builds the residual from positions and (not necessarily unit) inward normals.
    pub fn new(positions: &[[f64; 3]], normals: &[[f64; 3]], length_floor: f64) -> Result<Self, WrenchError> {
        if positions.is_empty() {
            return Err(WrenchError::Empty);
        }
        if positions.len() != normals.len() {
            return Err(WrenchError::Mismatch { positions: positions.len(), normals: normals.len() });
        }
        if !(length_floor.is_finite() && length_floor > 0.0) {
            return Err(WrenchError::BadFloor(length_floor));
        }
        let mut ps = Vec::with_capacity(positions.len());
        let mut ns = Vec::with_capacity(normals.len());
        for (i, (p, n)) in positions.iter().zip(normals).enumerate() {
            if !p.iter().chain(n.iter()).all(|x| x.is_finite()) {
                return Err(WrenchError::NonFinite(i));
            }
            let n = Vector3::from(*n);
            let norm = n.norm();
            if norm < 1e-12 {
                return Err(WrenchError::ZeroNormal(i));
            }
            ps.push(Vector3::from(*p));
            ns.push(n / norm);
        }
        let k = ps.len() as f64;
        let center = ps.iter().sum::<Vector3<f64>>() / k;
        let arms: Vec<Vector3<f64>> = ps.iter().map(|p| p - center).collect();
        let length = (arms.iter().map(|r| r.norm()).sum::<f64>() / k).max(length_floor);
        let force: Vector3<f64> = ns.iter().sum();
        let moment: Vector3<f64> = arms.iter().zip(&ns).map(|(r, n)| r.cross(n)).sum::<Vector3<f64>>() / length;
        let residual = Vector6::new(force.x, force.y, force.z, moment.x, moment.y, moment.z);
        Ok(Self { center, length, arms, normals: ns, residual })
    }

    /// Builds the residual from sensed contacts (in the given order).
    pub fn from_contacts(contacts: &[SensedContact], length_floor: f64) -> Result<Self, WrenchError> {
        let ps: Vec<[f64; 3]> = contacts.iter().map(|c| c.position).collect();
        let ns: Vec<[f64; 3]> = contacts.iter().map(|c| c.normal).collect();
        Self::new(&ps, &ns, length_floor)
    }

    /// Number of contacts k.
    pub fn len(&self) -> usize {
        self.arms.len()
    }

    /// True when there are no contacts (never, for a successfully built wrench).
    pub fn is_empty(&self) -> bool {
        self.arms.is_empty()
    }

    /// The controller's error ε = ρᵀρ.
    pub fn epsilon(&self) -> f64 {
        self.residual.norm_squared()
    }

    /// Force residual ρ_f = Σ n_i.
    pub fn force_residual(&self) -> Vector3<f64> {
        self.residual.fixed_rows::<3>(0).into_owned()
    }

    /// Moment residual ρ_m = Σ (r_i × n_i) / L.
    pub fn moment_residual(&self) -> Vector3<f64> {
        self.residual.fixed_rows::<3>(3).into_owned()
    }

    /// Wrench w_i of a unit force `f` applied at contact `i`: [f ; (r_i × f) / L].
    pub fn unit_wrench(&self, i: usize, f: &Vector3<f64>) -> Vector6<f64> {
        let m = self.arms[i].cross(f) / self.length;
        Vector6::new(f.x, f.y, f.z, m.x, m.y, m.z)
    }

    /// Grip Jacobian of the normal squeezes G_n = [w_1 … w_k] (6×k).
    pub fn normal_jacobian(&self) -> DMatrix<f64> {
        let mut g = DMatrix::zeros(6, self.len());
        for i in 0..self.len() {
            g.set_column(i, &self.unit_wrench(i, &self.normals[i]));
        }
        g
    }

    /// Orthonormal tangent bases B_i (3×2) of every contact (see [`tangent_basis`]).
    pub fn tangent_bases(&self) -> Vec<Matrix3x2<f64>> {
        self.normals.iter().map(tangent_basis).collect()
    }

    /// Friction Jacobian G_t = [B_i ; (r_i × B_i) / L] (6×2k), columns in contact order.
    pub fn friction_jacobian(&self, bases: &[Matrix3x2<f64>]) -> DMatrix<f64> {
        let mut g = DMatrix::zeros(6, 2 * self.len());
        for (i, b) in bases.iter().enumerate() {
            for j in 0..2 {
                let t: Vector3<f64> = b.column(j).into_owned();
                g.set_column(2 * i + j, &self.unit_wrench(i, &t));
            }
        }
        g
    }
}

/// A deterministic orthonormal basis of the plane orthogonal to the unit vector `n`.
///
/// The first column is horizontal (n × z, normalised) unless n is nearly
/// vertical; μ0 does not depend on the choice (‖s_i‖ is basis-independent).
pub fn tangent_basis(n: &Vector3<f64>) -> Matrix3x2<f64> {
    let helper = if n.z.abs() < 0.9 { Vector3::z() } else { Vector3::x() };
    let t1 = n.cross(&helper).normalize();
    let t2 = n.cross(&t1);
    Matrix3x2::from_columns(&[t1, t2])
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn antipodal_collinear_has_zero_residual() {
        let w = GraspWrench::new(&[[-0.02, 0.0, 0.0], [0.02, 0.0, 0.0]], &[[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]], 0.01)
            .unwrap();
        assert_relative_eq!(w.epsilon(), 0.0, epsilon = 1e-15);
        assert_relative_eq!(w.length, 0.02, epsilon = 1e-15);
    }

    #[test]
    fn lateral_offset_gives_moment_delta_over_l() {
        // Offset δ across width w: moment δ (N·m per unit squeeze) about z, L = |r| = ½·sqrt(w² + δ²).
        let (wd, d) = (0.05, 0.01);
        let w =
            GraspWrench::new(&[[-wd / 2.0, 0.0, 0.0], [wd / 2.0, d, 0.0]], &[[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]], 0.01)
                .unwrap();
        let l = 0.5 * (wd * wd + d * d).sqrt();
        assert_relative_eq!(w.length, l, epsilon = 1e-15);
        assert_relative_eq!(w.moment_residual().z, d / l, epsilon = 1e-12);
        assert_relative_eq!(w.epsilon(), (d / l).powi(2), epsilon = 1e-12);
        // G_n · 1 equals the residual.
        let g = w.normal_jacobian();
        let r = &g * rapier3d::na::DVector::from_element(2, 1.0);
        for i in 0..6 {
            assert_relative_eq!(r[i], w.residual[i], epsilon = 1e-14);
        }
    }

    #[test]
    fn length_is_floored_and_normals_normalised() {
        let w = GraspWrench::new(&[[0.0, 0.0, 0.0], [0.002, 0.0, 0.0]], &[[3.0, 0.0, 0.0], [-0.5, 0.0, 0.0]], 0.01)
            .unwrap();
        assert_eq!(w.length, 0.01);
        assert_relative_eq!(w.normals[0].norm(), 1.0, epsilon = 1e-15);
        assert_relative_eq!(w.epsilon(), 0.0, epsilon = 1e-15);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert_eq!(GraspWrench::new(&[], &[], 0.01), Err(WrenchError::Empty));
        assert_eq!(GraspWrench::new(&[[0.0; 3]], &[[0.0; 3]], 0.01), Err(WrenchError::ZeroNormal(0)));
        assert_eq!(GraspWrench::new(&[[f64::NAN, 0.0, 0.0]], &[[1.0, 0.0, 0.0]], 0.01), Err(WrenchError::NonFinite(0)));
        assert!(matches!(GraspWrench::new(&[[0.0; 3]], &[], 0.01), Err(WrenchError::Mismatch { .. })));
        assert_eq!(GraspWrench::new(&[[0.0; 3]], &[[1.0, 0.0, 0.0]], 0.0), Err(WrenchError::BadFloor(0.0)));
    }

    #[test]
    fn tangent_basis_is_orthonormal() {
        for n in [Vector3::new(1.0, 0.0, 0.0), Vector3::new(0.0, 0.0, 1.0), Vector3::new(0.3, -0.4, 0.866).normalize()]
        {
            let b = tangent_basis(&n);
            let (t1, t2) = (b.column(0), b.column(1));
            assert_relative_eq!(t1.norm(), 1.0, epsilon = 1e-14);
            assert_relative_eq!(t2.norm(), 1.0, epsilon = 1e-14);
            assert_relative_eq!(t1.dot(&t2), 0.0, epsilon = 1e-14);
            assert_relative_eq!(t1.dot(&n), 0.0, epsilon = 1e-14);
            assert_relative_eq!(t2.dot(&n), 0.0, epsilon = 1e-14);
        }
    }
}
