//! The learner's state and the values it exchanges: instances, class states, measurements,
//! recommendations, executed grasps and learning reports.

use std::collections::VecDeque;

use serde::{Deserialize, Serialize};

use super::feature::LearnedFeature;
use super::space::FingerClass;

/// One executed grasp in a class's instance list (the per-feature columns live in each
/// feature's [`super::feature::Occurrence`] record under the same `seq`).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Instance {
    /// Sequence number within the class.
    pub seq: u64,
    /// Learning episode.
    pub episode: u64,
    /// Initial hand azimuth executed (rad).
    pub azimuth: f64,
    /// Final hand azimuth θ_H after haptic convergence; None when the grasp failed.
    pub final_azimuth: Option<f64>,
    /// Achieved μ0; None = ∞ (no force closure).
    pub mu0: Option<f64>,
    /// Probes the haptic controller needed.
    pub probes: u32,
    /// Whether the *other* class's features spoke in this image when the grasp was chosen
    /// ([`Recommendation::recognised`]; read by `absent_score = "by_other_class"`). A snapshot:
    /// the other class's features change later, and their responses in this image are not kept.
    #[serde(default)]
    pub other_recognised: bool,
}

#[cfg(test)]
impl Instance {
    /// A grasp of episode `seq` that converged at azimuth 0 with `mu0` in one probe (tests).
    pub(crate) fn converged(seq: u64, mu0: f64, other_recognised: bool) -> Self {
        Self { seq, episode: seq, azimuth: 0.0, final_azimuth: Some(0.0), mu0: Some(mu0), probes: 1, other_recognised }
    }
}

/// A feature set F_c with its instance list.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClassState<F> {
    /// F_c.
    pub features: Vec<LearnedFeature<F>>,
    /// Capped instance list, oldest first.
    pub instances: VecDeque<Instance>,
    /// Next instance sequence number.
    pub next_seq: u64,
    /// Sum of effective μ0 over every grasp of this class (exploration score).
    pub mu0_sum: f64,
    /// Number of grasps of this class.
    pub grasps: u64,
    /// Mean effective μ0 of the listed instances on which no usable feature of F_c is present
    /// under the current models, and their number (see [`super::VisualLearner::recommend`]).
    #[serde(default)]
    pub absent_mu0: (f64, u64),
    /// The same over the listed instances on which the other class's features were silent
    /// (index 0) or spoke (index 1) when the grasp was chosen ([`Instance::other_recognised`]).
    #[serde(default)]
    pub absent_by_other: [(f64, u64); 2],
    /// Sum of the class-choice cost ([`super::LearnerParams::grasp_cost`]) over every grasp of this class.
    #[serde(default)]
    pub cost_sum: f64,
    /// For each listed grasp (oldest first, with its `seq`): what the *other* class's
    /// readable features read in its image when it was chosen ([`Recommendation::readings`];
    /// read by `absent_score = "nearest_by_other"`).
    #[serde(default)]
    pub other_readings: VecDeque<(u64, Vec<(u64, f64)>)>,
    /// The seqs of the listed grasps on which no feature of F_c that could be chosen now was
    /// present (the grasps the absent score averages; recomputed with it). Like
    /// `other_readings`, kept only under `absent_score = "nearest_by_other"`.
    #[serde(default)]
    pub uncovered: Vec<u64>,
}

impl<F> Default for ClassState<F> {
    fn default() -> Self {
        Self {
            features: Vec::new(),
            instances: VecDeque::new(),
            next_seq: 0,
            mu0_sum: 0.0,
            grasps: 0,
            absent_mu0: (0.0, 0),
            absent_by_other: [(0.0, 0); 2],
            cost_sum: 0.0,
            other_readings: VecDeque::new(),
            uncovered: Vec::new(),
        }
    }
}

/// A feature measured in the current image at recommendation time (Algorithm 6.2 step 2a).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Measurement {
    /// Feature id.
    pub id: u64,
    /// Response f_f.
    pub response: f64,
    /// Orientation θ_f (world azimuth).
    pub orientation: f64,
    /// Its prediction θ_h(f), if it has a model.
    pub prediction: Option<f64>,
}

/// What to do before touching (Algorithm 6.2 steps 1–4), plus what learning needs afterwards.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Recommendation {
    /// Finger class c.
    pub class: FingerClass,
    /// θ_h = θ_f* + μ_k*; None = blind (the caller draws a random azimuth).
    pub azimuth: Option<f64>,
    /// Id of f*_c, when a feature is present.
    pub feature: Option<u64>,
    /// Score per class (index by [`FingerClass::index`]; lower is better): what the class-choice
    /// rule reads, or the class's absent score when it reads nothing (0 before any grasp).
    pub scores: [f64; 2],
    /// Whether each class was scored from its own features in this image (what its rule
    /// reads was present), rather than by its absent score.
    #[serde(default)]
    pub recognised: [bool; 2],
    /// Measurements of the features of each class in this image, in feature order: every
    /// feature of the recommended class, and of the other class those that could have changed
    /// the recommendation (see [`super::VisualLearner::recommend`]).
    pub measurements: [Vec<Measurement>; 2],
    /// Ids of the features of each class not measured (they could not change the
    /// recommendation); [`super::VisualLearner::learn`] measures those of the executed class.
    pub unmeasured: [Vec<u64>; 2],
    /// The class was switched by ε-exploration (not the argmin).
    pub explored: bool,
    /// Per class, its readable features (those with a decision floor) as (id, response
    /// clamped at the floor): what the image looked like to that class's rule. Filled only
    /// under `absent_score = "nearest_by_other"`, the rule that stores and reads them.
    #[serde(default)]
    pub readings: [Vec<(u64, f64)>; 2],
}

/// The executed grasp and its outcome, as the learner needs it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GraspRecord {
    /// Class executed.
    pub class: FingerClass,
    /// Initial azimuth executed (the recommendation's, or the caller's random one if blind).
    pub azimuth: f64,
    /// Final azimuth θ_H; None when the grasp failed (no convergence / dropped).
    pub final_azimuth: Option<f64>,
    /// μ0; None = ∞.
    pub mu0: Option<f64>,
    /// Probes used.
    pub probes: u32,
}

/// What one learning step did.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LearnReport {
    /// Learning is frozen: nothing changed.
    pub frozen: bool,
    /// Error of the executed azimuth |θ_H − θ_h| modulo the grasp's symmetry (π for a failed grasp).
    pub error: f64,
    /// t_Δθ in force (rad).
    pub t_delta_theta: f64,
    /// Whether F_c was refitted (step 7).
    pub refitted: bool,
    /// Error of the renewed prediction (step 8); None if no feature was present.
    pub repredicted_error: Option<f64>,
    /// Ids of features added (step 10).
    pub added: Vec<u64>,
    /// Number of features pruned.
    pub pruned: usize,
}
