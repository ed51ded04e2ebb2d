//! One controller step: the probing displacement of each finger and its
//! predicted decrease of ε (docs/algorithms.md §3, "π_m ◁ π_f").
//!
//! Gradients of ε = ρ_fᵀρ_f + ρ_mᵀρ_m with respect to contact i's position:
//! - moment (flat face, ∂ρ_m/∂p_i = −\[n_i\]×/L): g_m = 2 (n_i × ρ_m) / L;
//! - force (assumed sphere of radius R, ∂n_i/∂p_i = −(I − n_i n_iᵀ)/R):
//!   g_f = −2 (I − n_i n_iᵀ) ρ_f / R.
//!
//! The moment objective is subordinate to the force objective: its gradient
//! is projected onto the null space of g_f (the directions that leave the
//! linearised force error unchanged) before the two are added.
//!
//! [`ForceModel::Flat`] drops the curvature assumption (g_f = 0, the true
//! gradient inside a face): the controller switches to it once migrating
//! across edges has stopped reducing the force residual (see the controller).

use rapier3d::na::{Matrix3, Vector3};

use super::params::ControllerParams;
use super::wrench::GraspWrench;

/// How the force residual is assumed to vary as a contact slides.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ForceModel {
    /// The assumed sphere of radius R: contacts migrate across edges.
    Curvature,
    /// A flat face: ∂ρ_f/∂p_i = 0, only the moment residual drives the step.
    Flat,
}

/// The proposed probe of one finger.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepProposal {
    /// Index of the contact within the configuration (not the finger id).
    pub contact: usize,
    /// Displacement Δ_i (world, m): tangent to the surface and parallel to the table.
    pub delta: Vector3<f64>,
    /// Linear prediction of the decrease of ε: −∇ε·Δ_i (positive = decrease).
    pub predicted_decrease: f64,
}

/// The assumed curvature radius R = max(scale·L, R_min).
pub fn curvature_radius(w: &GraspWrench, params: &ControllerParams) -> f64 {
    (params.curvature_scale * w.length).max(params.curvature_min)
}

/// The gradient parts (g_f, g_m) of ε at contact `i` under the force model.
pub fn gradients(
    w: &GraspWrench,
    i: usize,
    model: ForceModel,
    params: &ControllerParams,
) -> (Vector3<f64>, Vector3<f64>) {
    let n = w.normals[i];
    let g_f = match model {
        ForceModel::Curvature => {
            let tangent = Matrix3::identity() - n * n.transpose();
            -2.0 * tangent * w.force_residual() / curvature_radius(w, params)
        }
        ForceModel::Flat => Vector3::zeros(),
    };
    let g_m = 2.0 * n.cross(&w.moment_residual()) / w.length;
    (g_f, g_m)
}

/// The step of contact `i`, or `None` when it has no admissible direction
/// (a vertical normal, or a vanishing gradient).
pub fn propose(w: &GraspWrench, i: usize, model: ForceModel, params: &ControllerParams) -> Option<StepProposal> {
    let (g_f, g_m) = gradients(w, i, model, params);
    let gf2 = g_f.norm_squared();
    let composed = if gf2 > 1e-24 { g_f + (g_m - g_f * (g_f.dot(&g_m) / gf2)) } else { g_m };
    let raw = composed * (-params.alpha * w.length * w.length / 2.0);
    // Tangent-plane ∩ table-parallel direction: the horizontal tangent n × z.
    let h = w.normals[i].cross(&Vector3::z());
    let hl = h.norm();
    if hl < 1e-6 {
        return None;
    }
    let h = h / hl;
    let along = raw.dot(&h);
    if !along.is_finite() || along.abs() < 1e-15 {
        return None;
    }
    let len = along.abs().clamp(params.d_min, params.d_max);
    let delta = h * (len * along.signum());
    let predicted_decrease = -(g_f + g_m).dot(&delta);
    Some(StepProposal { contact: i, delta, predicted_decrease })
}

/// The step with the largest predicted decrease over all contacts (first on ties).
pub fn best_step(w: &GraspWrench, model: ForceModel, params: &ControllerParams) -> Option<StepProposal> {
    best_step_excluding(w, model, params, None)
}

/// [`best_step`] over all contacts but `excluded`.
pub fn best_step_excluding(
    w: &GraspWrench,
    model: ForceModel,
    params: &ControllerParams,
    excluded: Option<usize>,
) -> Option<StepProposal> {
    let mut best: Option<StepProposal> = None;
    for i in (0..w.len()).filter(|i| Some(*i) != excluded) {
        if let Some(p) = propose(w, i, model, params) {
            if best.is_none_or(|b| p.predicted_decrease > b.predicted_decrease) {
                best = Some(p);
            }
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params() -> ControllerParams {
        ControllerParams::default()
    }

    #[test]
    fn offset_antipodal_pair_steps_to_cancel_the_offset() {
        // Contacts on x = ±25 mm with a 6 mm offset: one finger moves ≈ 6 mm along y (Gauss–Newton, α = 1).
        let w =
            GraspWrench::new(&[[-0.025, 0.0, 0.0], [0.025, 0.006, 0.0]], &[[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]], 0.01)
                .unwrap();
        let s = best_step(&w, ForceModel::Curvature, &params()).unwrap();
        assert!(s.delta.x.abs() < 1e-15 && s.delta.z == 0.0);
        assert!((s.delta.norm() - 0.006).abs() < 0.0005, "{s:?}");
        // Moving the chosen contact by Δ reduces the offset.
        let mut ps = [[-0.025, 0.0, 0.0], [0.025, 0.006, 0.0]];
        for (k, d) in s.delta.iter().enumerate() {
            ps[s.contact][k] += d;
        }
        assert!((ps[1][1] - ps[0][1]).abs() < 0.001, "{ps:?}");
        assert!(s.predicted_decrease > 0.0);
    }

    #[test]
    fn adjacent_faces_move_toward_the_opposite_face() {
        // Contacts on the −x face and on the −y face of a square: the force gradient
        // pushes the −x contact toward +y (onto the +y face beyond the corner).
        let w = GraspWrench::new(&[[-0.025, 0.0, 0.0], [0.0, -0.025, 0.0]], &[[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]], 0.01)
            .unwrap();
        let s0 = propose(&w, 0, ForceModel::Curvature, &params()).unwrap();
        assert!(s0.delta.y > 0.0 && (s0.delta.norm() - params().d_max).abs() < 1e-12, "{s0:?}");
        let s1 = propose(&w, 1, ForceModel::Curvature, &params()).unwrap();
        assert!(s1.delta.x > 0.0, "{s1:?}");
        // Without the curvature assumption nothing drives them (the moment is balanced).
        assert_eq!(best_step(&w, ForceModel::Flat, &params()), None);
    }

    #[test]
    fn steps_are_clipped_and_horizontal() {
        let w =
            GraspWrench::new(&[[-0.025, 0.0, 0.0], [0.025, 0.0001, 0.0]], &[[1.0, 0.0, 0.05], [-1.0, 0.0, 0.0]], 0.01)
                .unwrap();
        for i in 0..2 {
            if let Some(s) = propose(&w, i, ForceModel::Curvature, &params()) {
                let l = s.delta.norm();
                assert!(l >= params().d_min - 1e-15 && l <= params().d_max + 1e-15);
                assert_eq!(s.delta.z, 0.0);
                assert!(s.delta.dot(&w.normals[i]).abs() < 1e-12);
            }
        }
        // A vertical normal admits no horizontal tangent step.
        let w =
            GraspWrench::new(&[[0.0, 0.0, 0.0], [0.0, 0.0, 0.05]], &[[0.0, 0.0, 1.0], [0.0, 0.0, -1.0]], 0.01).unwrap();
        assert_eq!(best_step(&w, ForceModel::Curvature, &params()), None);
    }
}
