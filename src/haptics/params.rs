//! Haptic controller parameters (`[controller]` in a scene), docs/algorithms.md §3–4.

use serde::{Deserialize, Serialize};

use crate::params::{check_int_range, check_range, ParamError, Validate};

/// Haptic controller settings.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ControllerParams {
    /// Converged when ε = ρᵀρ falls below this (dimensionless, unit squeezes).
    /// Default 0.03: just above the noise floor of ε for a perfect grasp under
    /// the default sensor noise (1 mm, 3°: E\[ε\] ≈ 0.02), so that the physical
    /// hand can converge on first contact; on the exact hand it corresponds to
    /// an antipodal offset of ≈ 4 mm on a 50 mm cube (μ0 ≈ 0.03–0.08).
    pub epsilon_tol: f64,
    /// Step gain α (dimensionless). The step is Δ_i = −α·(L²/2)·g_i: the
    /// −α g_i of docs/algorithms.md §3 with α measured in units of L²/2, so that α = 1 is the
    /// one-finger Gauss–Newton step that cancels a pure moment residual.
    pub alpha: f64,
    /// Smallest step length (m): shorter steps are lengthened to this.
    pub d_min: f64,
    /// Largest step length (m): longer steps are shortened to this.
    pub d_max: f64,
    /// Give up after this many probes (the initial contact is probe 1).
    pub max_probes: u32,
    /// Floor of the characteristic length L (m).
    pub length_floor: f64,
    /// Assumed curvature radius R = max(curvature_scale·L, curvature_min) for the force gradient.
    pub curvature_scale: f64,
    /// Floor of the assumed curvature radius (m).
    pub curvature_min: f64,
    /// Converged when the best predicted decrease of ε is below this fraction of ε.
    pub convergence_fraction: f64,
    /// Converged when ε has not improved on its best value for this many consecutive probes.
    pub stall_probes: u32,
    /// Whether the controller may drop the curvature assumption (see the
    /// controller's two phases); false runs docs/algorithms.md §3 literally, with
    /// the curvature model throughout.
    pub two_phase: bool,
    /// The curvature assumption is dropped (flat-face model from then on) after
    /// this many consecutive probes without a new lowest force error ρ_fᵀρ_f.
    pub curvature_patience: u32,
    /// In the flat-face phase, a probe that raised ε is undone (the finger is
    /// probed back to its previous contact, one more probe) and that finger
    /// sits out the next choice.
    pub undo_worse_probes: bool,
    /// Largest unresolved residual ε_res for which μ0 is finite.
    pub mu0_residual_tol: f64,
    /// When a finger loses contact (or a probe misses), re-approach it this many times before giving up.
    pub reapproach_attempts: u32,
}

impl Default for ControllerParams {
    fn default() -> Self {
        Self {
            epsilon_tol: 0.03,
            alpha: 1.0,
            d_min: 0.002,
            d_max: 0.015,
            max_probes: 30,
            length_floor: super::wrench::LENGTH_FLOOR,
            curvature_scale: 1.0,
            curvature_min: 0.010,
            convergence_fraction: 0.01,
            stall_probes: 3,
            two_phase: true,
            curvature_patience: 3,
            undo_worse_probes: true,
            mu0_residual_tol: super::mu0::RESIDUAL_TOL,
            reapproach_attempts: 1,
        }
    }
}

impl Validate for ControllerParams {
    /// Checks every range; keys are relative to `controller`.
    fn validate(&self) -> Result<(), ParamError> {
        check_range("epsilon_tol", self.epsilon_tol, 0.0, 1.0)?;
        check_range("alpha", self.alpha, 1e-3, 10.0)?;
        check_range("d_min", self.d_min, 0.0, 0.01)?;
        check_range("d_max", self.d_max, self.d_min.max(1e-4), 0.05)?;
        check_int_range("max_probes", self.max_probes as u64, 1, 1000)?;
        check_range("length_floor", self.length_floor, 1e-4, 0.1)?;
        check_range("curvature_scale", self.curvature_scale, 0.1, 100.0)?;
        check_range("curvature_min", self.curvature_min, 1e-4, 1.0)?;
        check_range("convergence_fraction", self.convergence_fraction, 0.0, 1.0)?;
        check_int_range("stall_probes", self.stall_probes as u64, 1, 100)?;
        check_int_range("curvature_patience", self.curvature_patience as u64, 0, 100)?;
        check_range("mu0_residual_tol", self.mu0_residual_tol, 0.0, 1.0)?;
        check_int_range("reapproach_attempts", self.reapproach_attempts as u64, 0, 10)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_bad_values_are_named() {
        assert_eq!(ControllerParams::default().validate(), Ok(()));
        let p = ControllerParams { d_max: 0.001, ..Default::default() };
        assert_eq!(p.validate().unwrap_err().key, "d_max");
        let p = ControllerParams { max_probes: 0, ..Default::default() };
        assert_eq!(p.validate().unwrap_err().key, "max_probes");
        let p = ControllerParams { alpha: f64::NAN, ..Default::default() };
        assert_eq!(p.validate().unwrap_err().key, "alpha");
    }

    #[test]
    fn unknown_keys_are_rejected_and_missing_ones_default() {
        let p: ControllerParams = toml::from_str("d_max = 0.01").unwrap();
        assert_eq!(p.d_max, 0.01);
        assert_eq!(p.max_probes, 30);
        assert!(toml::from_str::<ControllerParams>("dmax = 0.01").is_err());
    }
}
