//! The probing grasp controller π_c (Coelho & Grupen; docs/algorithms.md §3).
//!
//! Pre-shape around θ_h, guarded approach of every finger, then probes one
//! finger at a time down the gradient of ε (see [`super::step`]), re-sensing
//! every contact after each probe, until a convergence rule holds or the
//! probe budget is spent. Every way a grasp can end is a recorded
//! [`HapticStatus`]; the controller never panics.
//!
//! Probe counting (comparable with the papers' histograms, where "1 probe"
//! is a grasp that converged on first contact): the pre-shape with the
//! initial guarded approaches is probe 1, and every further displacement
//! with its re-approach adds one. `max_probes` = 30 therefore allows 29
//! displacements; a configuration reached by the 30th probe is still tested
//! for convergence before the controller gives up.
//!
//! Convergence (checked on every configuration): ε < ε_tol; no new lowest ε
//! for `stall_probes` consecutive probes ("ε failed to decrease", measured
//! against the best ε so far so that oscillations terminate too); the best
//! predicted decrease is below `convergence_fraction`·ε. The final
//! configuration is the current one (where the hand is), not the best visited.
//!
//! Two phases (design choice, a documented deviation from docs/algorithms.md §3):
//! the curvature assumption that makes contacts migrate across edges is a
//! fiction on flat faces, and where no opposing face exists (two fingers on
//! a triangle, three on a cube) it would keep contacts circling the object
//! while projecting the moment step away. So the controller starts with the
//! curvature model ([`ForceModel::Curvature`]) and, when that phase meets a
//! convergence rule or the force error ρ_fᵀρ_f has not reached a new low for
//! `curvature_patience` probes, continues with the flat-face model
//! ([`ForceModel::Flat`], the true gradient inside a face: moment only),
//! whose convergence ends the grasp. The stall count restarts at the switch.
//!
//! Undo (design choice, `undo_worse_probes`): in the flat-face phase a probe
//! that raised ε — the linear model overshot, or the contact crossed an edge
//! onto a face that is worse — is undone by probing the finger back to its
//! previous contact (a counted probe), and that finger sits out the next
//! choice. The pair counts once toward the stall rule. Without it about 10 %
//! of three-finger triangle grasps end with two contacts on one face (μ0 = ∞);
//! with it 3 % (geometric hand, `tests/haptics_report.rs`).

use super::finger_set::FingerSet;
use super::mu0::mu0;
use super::orientation::hand_orientation;
use super::outcome::{GraspPlan, HapticOutcome, HapticStatus, ProbeRecord};
use super::params::ControllerParams;
use super::step::{best_step_excluding, ForceModel};
use super::wrench::GraspWrench;
use crate::angles::wrap_0_2pi;
use crate::hand::{Approach, FingerId, Fingertips, SensedContact};
#[cfg(doc)]
use crate::params::Checked;
use crate::params::Guard;

/// Runs the controller π_c of `plan.fingers` on `hand` (docs/algorithms.md §3).
/// `params` checked once per run ([`Checked`]) are not checked again here; plain ones are.
pub fn run_grasp<F: Fingertips>(
    hand: &mut F,
    plan: &GraspPlan,
    params: &impl Guard<ControllerParams>,
) -> HapticOutcome {
    let mut run = Run::new(plan);
    let (mut status, params) = match params.checked() {
        Ok(p) => (run.execute(hand, plan, p), p),
        Err(e) => (HapticStatus::InvalidInput { reason: e.to_string() }, params.unchecked()),
    };
    if status.completed() {
        // The configuration μ0 is computed from is read afresh after the last motion.
        if let Err(s) = run.resense(hand, None, params) {
            status = s;
        }
    }
    run.finish(status, params)
}

/// The state of one grasp in progress.
struct Run {
    fingers: FingerSet,
    initial_azimuth: f64,
    contacts: Vec<Option<SensedContact>>,
    probes: u32,
    trace: Vec<ProbeRecord>,
    epsilon: Option<f64>,
    contact_losses: u32,
}

impl Run {
    fn new(plan: &GraspPlan) -> Self {
        Self {
            fingers: plan.fingers,
            initial_azimuth: if plan.azimuth.is_finite() { wrap_0_2pi(plan.azimuth) } else { plan.azimuth },
            contacts: vec![None; plan.fingers.count()],
            probes: 0,
            trace: Vec::new(),
            epsilon: None,
            contact_losses: 0,
        }
    }

    /// The whole grasp: pre-shape, approach, then probes until a stopping rule holds.
    fn execute<F: Fingertips>(&mut self, hand: &mut F, plan: &GraspPlan, params: &ControllerParams) -> HapticStatus {
        match self.start(hand, plan, params) {
            Ok(eps) => self.probe_until_done(hand, eps, params),
            Err(s) => s,
        }
    }

    /// Checks the plan, pre-shapes, approaches every finger and records the first contact
    /// configuration (probe 1); returns its ε.
    fn start<F: Fingertips>(
        &mut self,
        hand: &mut F,
        plan: &GraspPlan,
        params: &ControllerParams,
    ) -> Result<f64, HapticStatus> {
        let finite = plan.center.iter().all(|x| x.is_finite()) && plan.contact_height.is_finite();
        let radius_ok = plan.open_radius.is_finite() && plan.open_radius > 0.0;
        if !(finite && plan.azimuth.is_finite() && radius_ok) {
            return Err(HapticStatus::InvalidInput { reason: format!("non-finite or non-positive plan: {plan:?}") });
        }
        let placements = plan.fingers.placements(plan.azimuth);
        if let Err(e) = hand.preshape(plan.center, plan.contact_height, plan.open_radius, &placements) {
            return Err(HapticStatus::PreshapeFailed { reason: e.to_string() });
        }
        for (slot, &finger) in plan.fingers.fingers().iter().enumerate() {
            match hand.approach(finger) {
                Ok(Approach::Touch(c)) => self.contacts[slot] = Some(c),
                Ok(Approach::Miss { .. }) => return Err(HapticStatus::ApproachMissed { finger }),
                Err(e) => return Err(HapticStatus::MotionFailed { finger, reason: e.to_string() }),
            }
        }
        self.probes = 1;
        self.record(None, [0.0; 3], 0.0, true, params)
    }

    /// The probing loop from the first contacts at `eps` (docs/algorithms.md §3): returns how
    /// it ended.
    fn probe_until_done<F: Fingertips>(
        &mut self,
        hand: &mut F,
        mut eps: f64,
        params: &ControllerParams,
    ) -> HapticStatus {
        let mut model = if params.curvature_patience == 0 { ForceModel::Flat } else { ForceModel::Curvature };
        let (mut best, mut stall) = (eps, 0u32);
        let (mut best_f, mut force_stall) = (self.force_error(params), 0u32);
        let mut blocked: Option<usize> = None;
        loop {
            if eps < params.epsilon_tol {
                return HapticStatus::ConvergedTolerance;
            }
            let w = match self.wrench(params) {
                Ok(w) => w,
                Err(s) => return s,
            };
            let step = best_step_excluding(&w, model, params, blocked)
                .filter(|s| s.predicted_decrease >= params.convergence_fraction * eps);
            let converged = step.is_none() || stall >= params.stall_probes;
            let switch = params.two_phase && (converged || force_stall >= params.curvature_patience);
            if model == ForceModel::Curvature && switch {
                // Migration across edges has stopped paying: the flat-face controller takes over afresh.
                model = ForceModel::Flat;
                (best, stall) = (eps, 0);
                continue;
            }
            if stall >= params.stall_probes {
                return HapticStatus::ConvergedStalled;
            }
            let Some(step) = step else {
                return HapticStatus::ConvergedLocalMinimum;
            };
            if self.probes >= params.max_probes {
                return HapticStatus::ProbeLimit;
            }
            let finger = self.fingers.fingers()[step.contact];
            let delta = [step.delta.x, step.delta.y, step.delta.z];
            let (prev_eps, prev_contact) = (eps, self.contacts[step.contact]);
            if let Err(s) = self.probe(hand, step.contact, delta, params) {
                return s;
            }
            if let Err(s) = self.resense(hand, Some(step.contact), params) {
                return s;
            }
            let curvature = model == ForceModel::Curvature;
            eps = match self.record(Some(finger), delta, step.predicted_decrease, curvature, params) {
                Ok(e) => e,
                Err(s) => return s,
            };
            if eps < best {
                (best, stall) = (eps, 0);
            } else {
                stall += 1;
            }
            let eps_f = self.force_error(params);
            if eps_f < best_f - 1e-12 {
                (best_f, force_stall) = (eps_f, 0);
            } else {
                force_stall += 1;
            }
            blocked = None;
            let undo = params.undo_worse_probes && !curvature && eps > prev_eps && self.probes < params.max_probes;
            if let (true, Some(old), Some(new)) = (undo, prev_contact, self.contacts[step.contact]) {
                // The linear model failed (an overshoot, or an edge crossed): go back, try another finger.
                eps = match self.undo(hand, step.contact, old.position, new.position, params) {
                    Ok(e) => e,
                    Err(s) => return s,
                };
                if eps < best {
                    (best, stall) = (eps, 0);
                }
                blocked = Some(step.contact);
            }
        }
    }

    /// Probes contact `slot` back from `new` to `old` (horizontally) and records the result
    /// (one more probe); returns the new ε.
    fn undo<F: Fingertips>(
        &mut self,
        hand: &mut F,
        slot: usize,
        old: [f64; 3],
        new: [f64; 3],
        params: &ControllerParams,
    ) -> Result<f64, HapticStatus> {
        let finger = self.fingers.fingers()[slot];
        let back = [old[0] - new[0], old[1] - new[1], 0.0];
        self.probe(hand, slot, back, params)?;
        self.resense(hand, Some(slot), params)?;
        self.record(Some(finger), back, 0.0, false, params)
    }

    /// Probe contact `slot` by `delta`. On a miss the finger is off the
    /// object: it is moved back by −Δ and re-approached (one more counted
    /// probe), then re-approached in place, `reapproach_attempts` times in all.
    fn probe<F: Fingertips>(
        &mut self,
        hand: &mut F,
        slot: usize,
        delta: [f64; 3],
        params: &ControllerParams,
    ) -> Result<(), HapticStatus> {
        let finger = self.fingers.fingers()[slot];
        self.probes += 1;
        self.contacts[slot] = None;
        let mut result = hand.probe(finger, delta);
        for attempt in 0..params.reapproach_attempts {
            if !matches!(result, Ok(Approach::Miss { .. })) {
                break;
            }
            result = if attempt == 0 {
                self.probes += 1;
                hand.probe(finger, [-delta[0], -delta[1], -delta[2]])
            } else {
                hand.approach(finger)
            };
        }
        match result {
            Ok(Approach::Touch(c)) => {
                self.contacts[slot] = Some(c);
                Ok(())
            }
            Ok(Approach::Miss { .. }) => Err(HapticStatus::ContactLost { finger }),
            Err(e) => Err(HapticStatus::MotionFailed { finger, reason: e.to_string() }),
        }
    }

    /// Re-reads every contact but the one `probed` has just reported; a lost contact is
    /// re-approached. A re-approach moves the world, so the readings are taken again (every
    /// finger) until one pass needs no re-approach: the contacts are all read after the last motion.
    fn resense<F: Fingertips>(
        &mut self,
        hand: &mut F,
        probed: Option<usize>,
        params: &ControllerParams,
    ) -> Result<(), HapticStatus> {
        let mut skip = probed;
        for _pass in 0..=self.fingers.count() * params.reapproach_attempts.max(1) as usize {
            let mut moved = false;
            for (slot, &finger) in self.fingers.fingers().iter().enumerate() {
                if Some(slot) == skip {
                    continue;
                }
                let mut contact = hand.sense(finger);
                let mut attempts = 0;
                if contact.is_none() {
                    self.contact_losses += 1;
                }
                while contact.is_none() && attempts < params.reapproach_attempts {
                    attempts += 1;
                    moved = true;
                    contact = match hand.approach(finger) {
                        Ok(Approach::Touch(c)) => Some(c),
                        Ok(Approach::Miss { .. }) => None,
                        Err(e) => return Err(HapticStatus::MotionFailed { finger, reason: e.to_string() }),
                    };
                }
                match contact {
                    Some(c) => self.contacts[slot] = Some(c),
                    None => {
                        self.contacts[slot] = None;
                        return Err(HapticStatus::ContactLost { finger });
                    }
                }
            }
            if !moved {
                return Ok(());
            }
            skip = None;
        }
        Ok(())
    }

    fn complete_contacts(&self) -> Option<Vec<SensedContact>> {
        self.contacts.iter().copied().collect()
    }

    fn wrench(&self, params: &ControllerParams) -> Result<GraspWrench, HapticStatus> {
        let cs = self.complete_contacts().ok_or(HapticStatus::BadContacts { reason: "incomplete".into() })?;
        GraspWrench::from_contacts(&cs, params.length_floor)
            .map_err(|e| HapticStatus::BadContacts { reason: e.to_string() })
    }

    /// Appends the current configuration to the trace and returns its ε.
    fn record(
        &mut self,
        finger: Option<FingerId>,
        delta: [f64; 3],
        predicted_decrease: f64,
        curvature: bool,
        params: &ControllerParams,
    ) -> Result<f64, HapticStatus> {
        let w = self.wrench(params)?;
        let eps = w.epsilon();
        self.epsilon = Some(eps);
        let force_error = w.force_residual().norm_squared();
        self.trace.push(ProbeRecord {
            probe: self.probes,
            finger,
            delta,
            predicted_decrease,
            curvature,
            epsilon: eps,
            force_error,
        });
        Ok(eps)
    }

    /// ρ_fᵀρ_f of the last recorded configuration.
    fn force_error(&self, _params: &ControllerParams) -> f64 {
        self.trace.last().map_or(f64::INFINITY, |r| r.force_error)
    }

    fn finish(self, status: HapticStatus, params: &ControllerParams) -> HapticOutcome {
        let complete = if status.completed() { self.complete_contacts() } else { None };
        let wrench = complete.as_ref().and_then(|cs| GraspWrench::from_contacts(cs, params.length_floor).ok());
        let quality = wrench.as_ref().map(|w| mu0(w, params.mu0_residual_tol));
        let final_azimuth = complete.as_ref().and_then(|cs| hand_orientation(self.fingers, cs));
        HapticOutcome {
            fingers: self.fingers,
            initial_azimuth: self.initial_azimuth,
            final_azimuth,
            probes: self.probes,
            mu0: quality.as_ref().and_then(|q| q.value),
            epsilon: wrench.as_ref().map(|w| w.epsilon()).or(self.epsilon),
            epsilon_res: quality.as_ref().map(|q| q.epsilon_res),
            converged: status.converged(),
            status,
            contacts: self.contacts.into_iter().flatten().collect(),
            trace: self.trace,
            contact_losses: self.contact_losses,
        }
    }
}
