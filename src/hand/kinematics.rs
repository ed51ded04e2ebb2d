//! Finger kinematics: forward kinematics and the analytic inverse (yaw + planar two-link)
//! of one 3-joint finger, in the palm frame (docs/algorithms.md §2).
//!
//! A finger is a vertical abduction axis (joint 1) at its base, followed by two parallel
//! horizontal flexion axes (joints 2 and 3) whose plane the abduction swings. The knuckle
//! frame's +x points inward (toward the palm axis) at q1 = 0; positive flexion curls inward.

use std::f64::consts::PI;

use super::contact::FingerId;
use super::fingertips::MotionError;
use crate::angles::wrap_pm_pi;

/// Joint angles of one finger: [abduction, flexion 1, flexion 2] (rad).
pub type FingerJoints = [f64; 3];

/// The geometry of one finger, read from the URDF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FingerGeometry {
    /// Which finger.
    pub finger: FingerId,
    /// Abduction/flexion-1 axis point in the palm frame (m).
    pub base: [f64; 3],
    /// Azimuth of the knuckle's inward direction at q1 = 0 (rad, palm frame).
    pub inward: f64,
    /// Proximal link length, joint 2 to joint 3 (m).
    pub proximal: f64,
    /// Distal length, joint 3 to the fingertip centre (m).
    pub distal: f64,
    /// Joint limits [lower, upper] of joints 1, 2, 3 (rad).
    pub limits: [[f64; 2]; 3],
}

impl FingerGeometry {
    /// Horizontal unit vector of the finger plane's inward direction for abduction `q1`.
    fn plane_dir(&self, q1: f64) -> [f64; 2] {
        let a = self.inward + q1;
        [a.cos(), a.sin()]
    }

    /// Planar coordinates (u inward, w up) of the flexion-2 joint and of the fingertip centre.
    fn planar(&self, q: &FingerJoints) -> ([f64; 2], [f64; 2]) {
        let elbow = [self.proximal * q[1].sin(), -self.proximal * q[1].cos()];
        let s = q[1] + q[2];
        (elbow, [elbow[0] + self.distal * s.sin(), elbow[1] - self.distal * s.cos()])
    }

    /// Palm-frame point of planar coordinates (u, w) for abduction `q1`.
    fn lift(&self, q1: f64, uw: [f64; 2]) -> [f64; 3] {
        let d = self.plane_dir(q1);
        [self.base[0] + uw[0] * d[0], self.base[1] + uw[0] * d[1], self.base[2] + uw[1]]
    }

    /// Forward kinematics: the fingertip centre in the palm frame (m).
    pub fn fk(&self, q: &FingerJoints) -> [f64; 3] {
        self.lift(q[0], self.planar(q).1)
    }

    /// Palm-frame points of the chain: [base (joints 1, 2), joint 3, fingertip centre].
    pub fn chain_points(&self, q: &FingerJoints) -> [[f64; 3]; 3] {
        let (elbow, tip) = self.planar(q);
        [self.base, self.lift(q[0], elbow), self.lift(q[0], tip)]
    }

    /// Whether `q` lies within the joint limits (with a tolerance of 1e-9 rad).
    pub fn within_limits(&self, q: &FingerJoints) -> bool {
        q.iter().zip(&self.limits).all(|(x, l)| *x >= l[0] - 1e-9 && *x <= l[1] + 1e-9)
    }

    /// Analytic inverse kinematics to a fingertip-centre `target` in the palm frame.
    ///
    /// The abduction angle points the finger plane at the target (with the fingertip on
    /// either side of the base: two solutions, the one nearer `prefer_q1` is taken); the
    /// planar two-link problem is solved with the elbow outward (q3 ≥ 0).
    pub fn ik(&self, target: [f64; 3], prefer_q1: f64) -> Result<FingerJoints, MotionError> {
        let unreachable = |why: String| MotionError::Unreachable { finger: self.finger, why };
        if target.iter().any(|x| !x.is_finite()) {
            return Err(unreachable("target is not finite".into()));
        }
        let v = [target[0] - self.base[0], target[1] - self.base[1]];
        let rho = v[0].hypot(v[1]);
        let w = target[2] - self.base[2];
        let mut candidates: Vec<(f64, f64)> = Vec::with_capacity(2);
        if rho < 1e-9 {
            candidates.push((prefer_q1.clamp(self.limits[0][0], self.limits[0][1]), 0.0));
        } else {
            let gamma = wrap_pm_pi(v[1].atan2(v[0]) - self.inward);
            candidates.push((gamma, rho));
            candidates.push((wrap_pm_pi(gamma - PI), -rho));
        }
        let (l2, l3) = (self.proximal, self.distal);
        let d2 = rho * rho + w * w;
        let d = d2.sqrt();
        if d > l2 + l3 + 1e-9 {
            return Err(unreachable(format!(
                "{:.1} mm from the base, beyond the reach of {:.1} mm",
                d * 1e3,
                (l2 + l3) * 1e3
            )));
        }
        if d < (l2 - l3).abs() - 1e-9 {
            return Err(unreachable(format!("{:.1} mm from the base, inside the inner reach", d * 1e3)));
        }
        let c3 = ((d2 - l2 * l2 - l3 * l3) / (2.0 * l2 * l3)).clamp(-1.0, 1.0);
        let q3 = c3.acos();
        let mut best: Option<FingerJoints> = None;
        let mut why = String::new();
        for (q1, u) in candidates {
            let q2 = u.atan2(-w) - (l3 * q3.sin()).atan2(l2 + l3 * q3.cos());
            let q = [q1, wrap_pm_pi(q2), q3];
            if self.within_limits(&q) {
                if best.is_none_or(|b| (b[0] - prefer_q1).abs() > (q[0] - prefer_q1).abs()) {
                    best = Some(q);
                }
            } else {
                why = format!(
                    "joints ({:.1}°, {:.1}°, {:.1}°) exceed their limits",
                    q[0].to_degrees(),
                    q[1].to_degrees(),
                    q[2].to_degrees()
                );
            }
        }
        best.ok_or_else(|| unreachable(why))
    }

    /// Joint-space Jacobian of the fingertip centre (palm frame, columns per joint).
    pub fn jacobian(&self, q: &FingerJoints) -> [[f64; 3]; 3] {
        let h = 1e-6;
        let mut j = [[0.0; 3]; 3];
        for k in 0..3 {
            let (mut qp, mut qm) = (*q, *q);
            qp[k] += h;
            qm[k] -= h;
            let (a, b) = (self.fk(&qp), self.fk(&qm));
            for r in 0..3 {
                j[r][k] = (a[r] - b[r]) / (2.0 * h);
            }
        }
        j
    }

    /// Joint torques that produce the fingertip force `f` (palm frame, N): τ = Jᵀ f.
    pub fn torques_for_force(&self, q: &FingerJoints, f: [f64; 3]) -> [f64; 3] {
        let j = self.jacobian(q);
        [0, 1, 2].map(|k| (0..3).map(|r| j[r][k] * f[r]).sum())
    }

    /// A parked pose: the finger swung out and raised, clear of any object under the palm.
    pub fn parked(&self) -> FingerJoints {
        [0.0, (-1.4f64).max(self.limits[1][0]), 0.3f64.clamp(self.limits[2][0], self.limits[2][1])]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn thumb() -> FingerGeometry {
        FingerGeometry {
            finger: 0,
            base: [0.03, 0.0, 0.0],
            inward: PI,
            proximal: 0.05,
            distal: 0.04,
            limits: [[-1.66, 1.66], [-1.6, 1.6], [-0.05, 2.6]],
        }
    }

    #[test]
    fn ik_inverts_fk_and_reports_unreachable() {
        let f = thumb();
        let q = [0.3, -0.4, 1.2];
        let t = f.fk(&q);
        let q2 = f.ik(t, 0.3).unwrap();
        let t2 = f.fk(&q2);
        for k in 0..3 {
            assert!((t[k] - t2[k]).abs() < 1e-9);
            assert!((q[k] - q2[k]).abs() < 1e-9);
        }
        assert!(matches!(f.ik([0.2, 0.0, -0.04], 0.0), Err(MotionError::Unreachable { finger: 0, .. })));
        assert!(f.ik([0.03, 0.0, -0.005], 0.0).is_err());
        assert!(f.ik([f64::NAN, 0.0, 0.0], 0.0).is_err());
    }

    #[test]
    fn jacobian_torques_match_virtual_work() {
        let f = thumb();
        let q = [0.2, -0.5, 1.0];
        let tau = f.torques_for_force(&q, [1.0, 0.0, 0.0]);
        // Moving joint k by dq moves the tip by J dq; the work f·J dq equals τ_k dq.
        let dq = 1e-5;
        for k in 0..3 {
            let mut qp = q;
            qp[k] += dq;
            let dx = f.fk(&qp)[0] - f.fk(&q)[0];
            assert!((dx / dq - tau[k]).abs() < 1e-4);
        }
    }
}
