//! The exhaustive ceiling (`compare --ceiling`, condition `exhaustive`): every test object
//! grasped from both finger classes at K evenly spaced initial azimuths
//! (`metrics.exhaustive_azimuths`), keeping the grasp of least μ0. It is what the best
//! possible pre-shape rule could reach with this controller on this object, whatever the
//! object's shape: the category-rule `oracle` knows only the papers' three categories.

use std::f64::consts::TAU;

use super::episode::{GraspResult, Pipeline, Trial};
use super::error::ExperimentError;
use crate::cue::{Decision, Preshape};
use crate::learn::FingerClass;

/// The condition name of the ceiling.
pub const EXHAUSTIVE: &str = "exhaustive";

/// The pre-shapes the ceiling tries: both classes × `k` azimuths 2πj/k.
pub fn ceiling_preshapes(k: u32) -> Vec<Preshape> {
    [FingerClass::Two, FingerClass::Three]
        .into_iter()
        .flat_map(|class| {
            (0..k).map(move |j| Preshape { class, azimuth: TAU * j as f64 / k as f64, cued: false, feature_id: None })
        })
        .collect()
}

/// Grasps `trial` with every ceiling pre-shape and returns the one of least μ0 (an infinite
/// μ0 counts as ∞; the first of equal ones) with its grasp. The search runs without the lift
/// test, which does not change a grasp; the chosen pre-shape is then grasped again, with it
/// (the same world, streams and outcome), so the record is complete at a fraction of the cost.
pub fn best_grasp(p: &Pipeline<'_>, trial: &Trial) -> Result<(Decision<()>, GraspResult), ExperimentError> {
    let mut best: Option<(Preshape, f64)> = None;
    for preshape in ceiling_preshapes(p.scene.metrics.exhaustive_azimuths) {
        let g = p.grasp_with_lift(trial, &preshape, false).map_err(ExperimentError::Grasp)?;
        let mu = g.outcome.mu0.unwrap_or(f64::INFINITY);
        if best.as_ref().is_none_or(|&(_, b)| mu < b) {
            best = Some((preshape, mu));
        }
    }
    let (preshape, _) =
        best.ok_or_else(|| ExperimentError::Argument("metrics.exhaustive_azimuths must be at least 1".into()))?;
    let g = p.grasp(trial, &preshape).map_err(ExperimentError::Grasp)?;
    Ok((Decision::fixed(preshape), g))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_classes_at_every_azimuth() {
        let ps = ceiling_preshapes(12);
        assert_eq!(ps.len(), 24);
        assert_eq!(ps.iter().filter(|p| p.class == FingerClass::Three).count(), 12);
        assert!((ps[3].azimuth - TAU / 4.0).abs() < 1e-15);
    }
}
