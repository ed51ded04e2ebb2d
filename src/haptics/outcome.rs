//! What the haptic controller is asked to do (the plan) and what it reports (status, probe
//! trace and outcome).

use serde::{Deserialize, Serialize};

use super::finger_set::FingerSet;
use crate::hand::{FingerId, SensedContact};

/// What the arm and pre-shape do before touching.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct GraspPlan {
    /// Grasp centre on the table (world x, y; m): the approach axis.
    pub center: [f64; 2],
    /// Height of the fingertips (m), e.g. the object's mid-height.
    pub contact_height: f64,
    /// Radius of the open pre-shape circle (m), outside the object.
    pub open_radius: f64,
    /// The controller's finger subset.
    pub fingers: FingerSet,
    /// Initial hand azimuth θ_h (rad).
    pub azimuth: f64,
}

/// How a grasp ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum HapticStatus {
    /// ε fell below ε_tol.
    ConvergedTolerance,
    /// ε did not improve on its best value for `stall_probes` consecutive probes.
    ConvergedStalled,
    /// The best predicted decrease of ε fell below `convergence_fraction`·ε (or no finger can move).
    ConvergedLocalMinimum,
    /// `max_probes` probes without convergence.
    ProbeLimit,
    /// The plan or the parameters are invalid.
    InvalidInput {
        /// What is wrong.
        reason: String,
    },
    /// The hand refused the pre-shape.
    PreshapeFailed {
        /// The hand's error.
        reason: String,
    },
    /// A finger's initial guarded approach reached its travel limit without touching.
    ApproachMissed {
        /// The finger.
        finger: FingerId,
    },
    /// A finger lost contact (or a probe missed) and re-approaching did not regain it.
    ContactLost {
        /// The finger.
        finger: FingerId,
    },
    /// A motion primitive failed during probing.
    MotionFailed {
        /// The finger commanded.
        finger: FingerId,
        /// The hand's error.
        reason: String,
    },
    /// The sensed contacts yield no wrench (non-finite or zero normals).
    BadContacts {
        /// The wrench error.
        reason: String,
    },
}

impl HapticStatus {
    /// Whether the controller converged (any of the three convergence rules).
    pub fn converged(&self) -> bool {
        matches!(self, Self::ConvergedTolerance | Self::ConvergedStalled | Self::ConvergedLocalMinimum)
    }

    /// Whether the grasp ended with a complete contact configuration (converged or probe limit).
    pub fn completed(&self) -> bool {
        self.converged() || matches!(self, Self::ProbeLimit)
    }
}

/// One configuration of the trace: after the initial approach (probe 1) or after a probe.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ProbeRecord {
    /// Probe number (1 = the initial contact configuration).
    pub probe: u32,
    /// The finger displaced (None for the initial approach).
    pub finger: Option<FingerId>,
    /// The commanded displacement (m; zero for the initial approach).
    pub delta: [f64; 3],
    /// The predicted decrease of ε that chose this probe (0 for the initial approach).
    pub predicted_decrease: f64,
    /// Whether the step used the curvature assumption (true for the initial record).
    pub curvature: bool,
    /// ε of the configuration reached.
    pub epsilon: f64,
    /// Its force part ρ_fᵀρ_f.
    pub force_error: f64,
}

/// The result of one haptic grasp.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HapticOutcome {
    /// The controller's finger subset.
    pub fingers: FingerSet,
    /// Initial hand azimuth θ_h (rad, wrapped to [0, 2π)).
    pub initial_azimuth: f64,
    /// Hand orientation θ_H of the final configuration (rad), None without a complete configuration.
    pub final_azimuth: Option<f64>,
    /// Probes executed (the initial contact is probe 1; 0 if it never completed).
    pub probes: u32,
    /// μ0 of the final configuration; None = +∞ (or no configuration).
    pub mu0: Option<f64>,
    /// ε of the final configuration.
    pub epsilon: Option<f64>,
    /// Unresolved residual ε_res of the μ0 computation.
    pub epsilon_res: Option<f64>,
    /// Whether a convergence rule ended the grasp.
    pub converged: bool,
    /// How the grasp ended.
    pub status: HapticStatus,
    /// Final contacts, in the order of `fingers.fingers()` (may be partial after a failure).
    pub contacts: Vec<SensedContact>,
    /// ε after every probe, starting with the initial configuration.
    pub trace: Vec<ProbeRecord>,
    /// How many times a re-sensed finger had lost its contact (each was re-approached).
    #[serde(default)]
    pub contact_losses: u32,
}
