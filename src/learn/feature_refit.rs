//! Algorithm 6.1 for one feature: the refit of α_f and KSD_f, the mixture of offsets, the
//! quality threshold and Ê(μ0), with the caches that make a refit cheap.

use std::collections::VecDeque;
use std::f64::consts::PI;

use super::{LearnedFeature, Occurrence};
use crate::learn::expected::{expected_mu0, mean_mu0};
use crate::learn::ksd::{response_key, threshold_presorted, Tally, Threshold};
use crate::learn::mixture::{fit_data, refine_data, CircularData, FitOptions};
use crate::learn::mode_model::mode_model;
use crate::learn::params::{AngleLabel, CorrectWhen, ExpectedMu0, LearnerParams};
use crate::learn::von_mises::folded_distance;
use crate::rng::PreshapeRng;

/// Everything a refit that took the lazy (non-characteristic) path or found no data read:
/// the same occurrences (none recorded or forgotten since: the memo is dropped then), the same
/// labelling modes, t_Δθ, fold and parameters. Such a refit draws no random numbers and does
/// not read the previous mixture beyond its modes, so repeating it reproduces the current
/// model bit for bit and can be skipped. Not part of the feature's state.
#[derive(Debug, Clone)]
pub(super) struct RefitMemo {
    t_bits: u64,
    fold: u32,
    modes: Vec<u64>,
    params: LearnerParams,
}

/// Sorted `(response key, absolute position)` of a feature's occurrences plus refit scratch.
///
/// The absolute position of `occurrences[i]` is `base + i`: it counts every occurrence ever
/// pushed, so expiring old ones from the front does not renumber the rest.
#[derive(Debug, Clone, Default)]
pub(super) struct ResponseOrder {
    /// `(response_key(response), absolute position)`, ascending.
    pub(super) sorted: Vec<(u64, u64)>,
    /// Absolute position of `occurrences[0]`.
    pub(super) base: u64,
    /// Scratch: angle labels (bits 0–1: false, correct, unlabelled) and quality labels (bit 2)
    /// in history order.
    labels: Vec<u8>,
    /// Scratch: keys handed to the KS scan.
    keys: Vec<u64>,
}

impl ResponseOrder {
    /// Rebuilds the order from scratch when it does not describe `occ` (e.g. after deserializing).
    pub(super) fn sync(&mut self, occ: &VecDeque<Occurrence>) {
        if self.sorted.len() == occ.len() {
            return;
        }
        self.base = 0;
        self.sorted.clear();
        self.sorted.extend(occ.iter().enumerate().map(|(i, o)| (response_key(o.response), i as u64)));
        self.sorted.sort_unstable();
    }
}

/// The tallies of one labelling pass over a feature's record.
struct Labelled {
    /// Angle labels (of the occurrences with a recorded prediction).
    tally: Tally,
    /// Quality labels "μ0 < `mu0_good`" (of every occurrence).
    quality: Tally,
    /// The lowest response.
    low: f64,
}

impl<F> LearnedFeature<F> {
    /// Algorithm 6.1: (1) α_f, KSD_f from the occurrences labelled correct when Δθ_f < t_Δθ
    /// (and μ0 < `mu0_good` with `correct_when = "angle_and_quality"`, a deviation, see
    /// [`CorrectWhen`]); (2) the mixture of offsets over occurrences with f_f > α_f; (3) Ê(μ0)
    /// (Eq. 6.8, or the plain mean over present instances, see [`ExpectedMu0`]).
    ///
    /// Occurrences without a recorded prediction (the feature had no model yet) carry no label;
    /// while *no* occurrence is labelled the model is provisional: α below every response, KSD 0
    /// (never chosen) but a mixture over all occurrences, so that the feature starts recording
    /// predictions. Cost control (a documented simplification): a feature whose KSD lower bound
    /// is not positive — it cannot be chosen — gets the O(N) [`mode_model`] (its offset mode over
    /// a uniform background: enough to keep recording predictions); a usable feature gets full
    /// K = 1..K_max ICL selection when N_f is small, new, or has changed by the factor
    /// `reselect_growth` since the last selection, and otherwise `warm_iterations` of EM
    /// warm-started from its current mixture.
    pub fn refit(&mut self, t_delta_theta: f64, p: &LearnerParams, rng: &mut PreshapeRng) {
        let modes = self.label_modes(t_delta_theta, p);
        let mode_bits: Vec<u64> = modes.iter().map(|m| m.to_bits()).collect();
        if let Some(m) = &self.memo {
            if m.t_bits == t_delta_theta.to_bits() && m.fold == self.fold && m.modes == mode_bits && m.params == *p {
                return;
            }
        }
        self.memo = None;
        // One sorted order serves both KS scans (angle labels here, quality labels below).
        self.order.sync(&self.occurrences);
        let mut order = std::mem::take(&mut self.order);
        let l = self.label(&mut order, &modes, t_delta_theta, p);
        order.keys.clear();
        if l.tally.needs_keys() {
            let (labels, base) = (&order.labels, order.base);
            order.keys.extend(order.sorted.iter().filter_map(|&(k, pos)| {
                let l = labels[(pos - base) as usize] & 3;
                (l != 2).then_some(k | l as u64)
            }));
        }
        self.threshold = if !l.tally.is_empty() {
            threshold_presorted(&l.tally, &order.keys)
        } else {
            let alpha = if l.low.is_finite() { l.low - 1e-9 } else { 1.0 };
            Threshold { alpha, ksd: 0.0, n_correct: 0, n_false: 0 }
        };
        let (data_empty, characteristic) = self.fit_mixture(l.low, p, rng);
        if p.class_choice.by_quality() {
            self.fit_quality(&mut order, &l.quality, p);
        }
        self.fit_expected(characteristic, p);
        self.order = order;
        if data_empty || !characteristic {
            self.memo = Some(Box::new(RefitMemo {
                t_bits: t_delta_theta.to_bits(),
                fold: self.fold,
                modes: mode_bits,
                params: p.clone(),
            }));
        }
    }

    /// The offsets of the current model's components that predict at the t_Δθ resolution
    /// (real-angle spread 1/(n√κ) ≤ t_Δθ) and model ≥ `min_component_points` points: the modes
    /// an occurrence is also compared with under `angle_label = "any_mode"` (none otherwise).
    fn label_modes(&self, t_delta_theta: f64, p: &LearnerParams) -> Vec<f64> {
        let n_fold = self.fold as f64;
        match (&self.mixture, p.angle_label) {
            (Some(m), AngleLabel::AnyMode) => m
                .components
                .iter()
                .filter(|c| m.n * c.weight >= p.min_component_points - 1e-9)
                .filter(|c| c.kappa * (n_fold * t_delta_theta).powi(2) >= 1.0)
                .map(|c| c.mu)
                .collect(),
            _ => Vec::new(),
        }
    }

    /// One pass over the record: each occurrence's angle label and quality label into
    /// `order.labels`, both tallies, and the lowest response.
    fn label(&self, order: &mut ResponseOrder, modes: &[f64], t_delta_theta: f64, p: &LearnerParams) -> Labelled {
        let n_fold = self.fold as f64;
        let angle_label = |o: &Occurrence| {
            let e = o.error?;
            let any_mode = o
                .offset
                .map_or(PI, |off| modes.iter().map(|&mu| folded_distance(off, mu, 1) / n_fold).fold(PI, f64::min));
            Some((
                o.response,
                e.min(any_mode) < t_delta_theta && (p.correct_when == CorrectWhen::Angle || o.mu0 < p.mu0_good),
            ))
        };
        let mut out = Labelled { tally: Tally::default(), quality: Tally::default(), low: f64::INFINITY };
        order.labels.clear();
        for o in &self.occurrences {
            let l = match angle_label(o) {
                Some((v, c)) => {
                    out.tally.add(v, c);
                    c as u8
                }
                None => 2,
            };
            let good = o.mu0 < p.mu0_good;
            out.quality.add(o.response, good);
            out.low = out.low.min(o.response);
            order.labels.push(l | (good as u8) << 2);
        }
        out
    }

    /// Step 2: the mixture of the offsets above α_f (above every response for a
    /// non-characteristic feature); returns whether there were no offsets and whether the
    /// feature is characteristic (a positive KSD lower bound).
    fn fit_mixture(&mut self, low: f64, p: &LearnerParams, rng: &mut PreshapeRng) -> (bool, bool) {
        // A non-characteristic feature still needs a model to keep recording predictions.
        let alpha = if self.threshold.ksd > 0.0 { self.threshold.alpha } else { low - 1e-9 };
        let mut data = CircularData::with_capacity(self.occurrences.len());
        for o in self.occurrences.iter().filter(|o| o.response > alpha) {
            if let Some(off) = o.offset {
                data.push(off, o.offset_cs.0, o.offset_cs.1);
            }
        }
        let opt = FitOptions {
            k_max: p.k_max,
            restarts: p.restarts,
            kappa_max: p.kappa_max,
            min_points_per_component: p.min_component_points.max(1.0),
            ..FitOptions::default()
        };
        let n = data.len() as f64;
        let characteristic = self.threshold.lower_bound(p.ksd_confidence) > 0.0;
        let reselect = data.len() < p.reselect_below
            || n >= p.reselect_growth * self.n_at_selection
            || n < self.n_at_selection / p.reselect_growth;
        let data_empty = data.is_empty();
        self.mixture = if data_empty {
            None
        } else if !characteristic {
            // Lazy model: the offset mode over a uniform background, until the feature is usable.
            self.n_at_selection = 0.0;
            mode_model(&data, (p.mode_half_window_deg * self.fold as f64).to_radians().min(PI), p.kappa_max)
        } else {
            match (&self.mixture, reselect) {
                (Some(m), false) => Some(refine_data(&data, m, &FitOptions { max_iter: p.warm_iterations, ..opt })),
                _ => {
                    self.n_at_selection = n;
                    fit_data(&data, &opt, rng)
                }
            }
        };
        (data_empty, characteristic)
    }

    /// The quality threshold from the quality labels, and the mean μ0 above it while it
    /// separates something.
    fn fit_quality(&mut self, order: &mut ResponseOrder, tally: &Tally, p: &LearnerParams) {
        order.keys.clear();
        if tally.needs_keys() {
            let (labels, base) = (&order.labels, order.base);
            order.keys.extend(order.sorted.iter().map(|&(k, pos)| k | (labels[(pos - base) as usize] >> 2) as u64));
        }
        self.quality = threshold_presorted(tally, &order.keys);
        let qa = self.quality.alpha;
        // Without a single poor grasp on record the threshold separates nothing (α would sit
        // below every response): the feature cannot yet say where its class does well.
        self.quality_mu0 = if self.quality.n_false > 0 && self.quality.lower_bound(p.ksd_confidence) > 0.0 {
            mean_mu0(self.occurrences.iter().filter(|o| o.response > qa).map(|o| o.mu0))
        } else {
            None
        };
    }

    /// Step 3: Ê(μ0), which matters only for a feature that can be chosen (None otherwise:
    /// saves time).
    fn fit_expected(&mut self, characteristic: bool, p: &LearnerParams) {
        let alpha = self.threshold.alpha;
        let n_fold = self.fold as f64;
        self.expected_mu0 = match self.offset(p.min_component_points) {
            Some(_) if !characteristic => None,
            None => None,
            Some((_, kappa)) if p.expected_mu0 == ExpectedMu0::ErrorWeighted => {
                let pairs: Vec<(f64, f64)> = self
                    .occurrences
                    .iter()
                    .filter(|o| o.response > alpha)
                    .filter_map(|o| o.error.map(|e| (o.mu0, e * n_fold)))
                    .collect();
                expected_mu0(&pairs, kappa)
            }
            Some(_) => mean_mu0(self.occurrences.iter().filter(|o| o.response > alpha).map(|o| o.mu0)),
        };
    }
}
