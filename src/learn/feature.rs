//! A learned feature: its structure, its record of occurrences, and its model
//! (α_f, KSD_f, the von Mises mixture of offsets, Ê(μ0)) refitted by Algorithm 6.1.

use std::collections::VecDeque;
use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::codec;
use super::expected::{expected_mu0, mean_mu0};
use super::ksd::{response_key, threshold_presorted, Tally, Threshold};
use super::mixture::{fit_data, mode_model, refine_data, CircularData, FitOptions, Mixture};
use super::params::{AngleLabel, CorrectWhen, ExpectedMu0, LearnerParams};
use super::von_mises::{folded_distance, wrap};
use crate::rng::PreshapeRng;

/// One row of the instance list as seen by one feature: what it measured in that image,
/// what it predicted, and how the grasp turned out (copied here so a refit reads one column).
///
/// `seq`, `response`, `orientation`, `prediction`, `final_azimuth` and `mu0` are the record;
/// `error`, `offset` and `offset_cs` follow from them and the feature's fold
/// ([`Occurrence::new`]) and are not written to the checkpoint (see [`super::codec`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Occurrence {
    /// Sequence number of the instance in its class's list.
    pub seq: u64,
    /// Response f_f ∈ [0, 1].
    pub response: f64,
    /// Orientation θ_f (world azimuth, rad).
    pub orientation: f64,
    /// The prediction θ_h(f) = θ_f + μ_k*(f) of the model at that time (None: no usable model).
    pub prediction: Option<f64>,
    /// The grasp's final hand azimuth θ_H (rad); None when the grasp failed.
    pub final_azimuth: Option<f64>,
    /// Δθ_f = |θ_H − θ_h(f)| modulo the grasp's symmetry 2π/n (radians); π when the grasp
    /// failed; None without a prediction.
    pub error: Option<f64>,
    /// Offset n·(θ_H − θ_f) (wrapped) that the mixture models, n = the feature's `fold`;
    /// None when the grasp failed.
    pub offset: Option<f64>,
    /// cos and sin of the offset (cached for the fits; 0 without an offset).
    pub offset_cs: (f64, f64),
    /// The grasp's μ0 (μ0 = ∞ and failures stored as `mu0_poor`).
    pub mu0: f64,
}

impl Occurrence {
    /// The occurrence of a feature of rotational symmetry `fold` measured as
    /// `(response, orientation)`, which predicted `prediction`, in a grasp that ended at
    /// `(θ_H, μ0)`; derives Δθ_f, the offset and its cos/sin.
    pub fn new(
        seq: u64,
        measured: (f64, f64),
        prediction: Option<f64>,
        outcome: (Option<f64>, f64),
        fold: u32,
    ) -> Self {
        let (response, orientation) = measured;
        let (final_azimuth, mu0) = outcome;
        let n = fold;
        let offset = final_azimuth.map(|t| wrap(n as f64 * (t - orientation)));
        let error = prediction.map(|h| final_azimuth.map_or(PI, |t| folded_distance(t, h, n)));
        Self {
            seq,
            response,
            orientation,
            prediction,
            final_azimuth,
            error,
            offset,
            offset_cs: offset.map_or((0.0, 0.0), |o| (o.cos(), o.sin())),
            mu0,
        }
    }
}

/// A feature of F_c with its model (Algorithm 6.1 output) and bookkeeping.
///
/// Serialised field by field, except the occurrence record, which is one compact string
/// ([`super::codec`]); the caches (`order`, `memo`) are not serialised and take no part in
/// `==`, which compares the state.
#[derive(Debug, Clone)]
pub struct LearnedFeature<F> {
    /// Unique id (over both classes).
    pub id: u64,
    /// The feature's structure.
    pub feature: F,
    /// Learning episode in which it was created.
    pub created: u64,
    /// Times it provided the executed recommendation.
    pub times_chosen: u64,
    /// Times it was present (f_f > α_f) when a recommendation was made for its class.
    pub times_present: u64,
    /// α_f and KSD_f.
    pub threshold: Threshold,
    /// The mixture of offsets over occurrences with f_f > α_f.
    pub mixture: Option<Mixture>,
    /// Ê(μ0(f)) (Eq. 6.8).
    pub expected_mu0: Option<f64>,
    /// The quality threshold: α and KSD from the labels "μ0 < `mu0_good`" over every
    /// occurrence (angle ignored), for the class choice (see [`LearnerParams::class_choice`]).
    pub quality: Threshold,
    /// Mean μ0 over occurrences above the quality threshold, while its KSD lower bound is
    /// positive (the feature then says "this class does well here").
    pub quality_mu0: Option<f64>,
    /// N_f at the last full model selection (warm starts in between).
    pub n_at_selection: f64,
    /// The occurrence record (oldest first).
    pub occurrences: VecDeque<Occurrence>,
    /// Rotational symmetry n of the class's grasp (2 for an opposition pair, 3 for the
    /// 120°-spaced triple; 1 = none): hand azimuths θ and θ + 2π/n give the same contacts, so
    /// the mixture models the offsets on the n-fold circle (the usual treatment of axial
    /// data) and a prediction is any of the n equivalent azimuths. A deviation from the
    /// dissertation, which modelled full-circle offsets and so needed n mixture components
    /// (each with 1/n of the data) for what is one hand orientation.
    pub fold: u32,
    /// The occurrences' response keys in sorted order, kept up to date by [`Self::record`] and
    /// [`Self::forget_before`] so that a refit sorts nothing (a cache: not serialized, rebuilt
    /// when out of step with `occurrences`, and ignored by `==`).
    order: ResponseOrder,
    /// The inputs of the last refit when its result was a pure function of them (see
    /// [`RefitMemo`]); None after any change to the occurrences.
    memo: Option<Box<RefitMemo>>,
}

/// The serialised form of a [`LearnedFeature`] (borrowed for writing).
#[derive(Serialize)]
#[serde(rename = "LearnedFeature")]
struct FeatureOut<'a, F> {
    id: u64,
    feature: &'a F,
    created: u64,
    times_chosen: u64,
    times_present: u64,
    threshold: &'a Threshold,
    mixture: &'a Option<Mixture>,
    expected_mu0: Option<f64>,
    quality: &'a Threshold,
    quality_mu0: Option<f64>,
    n_at_selection: f64,
    fold: u32,
    /// [`codec::encode_occurrences`].
    occurrences: String,
}

/// The serialised form of a [`LearnedFeature`] (owned, for reading).
#[derive(Deserialize)]
#[serde(rename = "LearnedFeature", deny_unknown_fields)]
struct FeatureIn<F> {
    id: u64,
    feature: F,
    created: u64,
    times_chosen: u64,
    times_present: u64,
    threshold: Threshold,
    mixture: Option<Mixture>,
    expected_mu0: Option<f64>,
    quality: Threshold,
    quality_mu0: Option<f64>,
    n_at_selection: f64,
    fold: u32,
    occurrences: String,
}

impl<F: Serialize> Serialize for LearnedFeature<F> {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        FeatureOut {
            id: self.id,
            feature: &self.feature,
            created: self.created,
            times_chosen: self.times_chosen,
            times_present: self.times_present,
            threshold: &self.threshold,
            mixture: &self.mixture,
            expected_mu0: self.expected_mu0,
            quality: &self.quality,
            quality_mu0: self.quality_mu0,
            n_at_selection: self.n_at_selection,
            fold: self.fold,
            occurrences: codec::encode_occurrences(&self.occurrences),
        }
        .serialize(s)
    }
}

impl<'de, F: Deserialize<'de>> Deserialize<'de> for LearnedFeature<F> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let f = FeatureIn::<F>::deserialize(d)?;
        if f.fold == 0 {
            return Err(serde::de::Error::custom("feature fold must be at least 1"));
        }
        let occurrences = codec::decode_occurrences(&f.occurrences, f.fold)
            .ok_or_else(|| serde::de::Error::custom(format!("feature {}: damaged occurrence record", f.id)))?;
        Ok(Self {
            id: f.id,
            feature: f.feature,
            created: f.created,
            times_chosen: f.times_chosen,
            times_present: f.times_present,
            threshold: f.threshold,
            mixture: f.mixture,
            expected_mu0: f.expected_mu0,
            quality: f.quality,
            quality_mu0: f.quality_mu0,
            n_at_selection: f.n_at_selection,
            occurrences,
            fold: f.fold,
            order: ResponseOrder::default(),
            memo: None,
        })
    }
}

impl<F: PartialEq> PartialEq for LearnedFeature<F> {
    /// Equal state: every field but the caches `order` and `memo`, which a restored feature
    /// rebuilds.
    fn eq(&self, o: &Self) -> bool {
        self.id == o.id
            && self.feature == o.feature
            && self.created == o.created
            && self.times_chosen == o.times_chosen
            && self.times_present == o.times_present
            && self.threshold == o.threshold
            && self.mixture == o.mixture
            && self.expected_mu0 == o.expected_mu0
            && self.quality == o.quality
            && self.quality_mu0 == o.quality_mu0
            && self.n_at_selection == o.n_at_selection
            && self.occurrences == o.occurrences
            && self.fold == o.fold
    }
}

/// Everything a refit that took the lazy (non-characteristic) path or found no data read:
/// the same occurrences (none recorded or forgotten since: the memo is dropped then), the same
/// labelling modes, t_Δθ, fold and parameters. Such a refit draws no random numbers and does
/// not read the previous mixture beyond its modes, so repeating it reproduces the current
/// model bit for bit and can be skipped. Ignored by `==`.
#[derive(Debug, Clone)]
struct RefitMemo {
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
struct ResponseOrder {
    /// `(response_key(response), absolute position)`, ascending.
    sorted: Vec<(u64, u64)>,
    /// Absolute position of `occurrences[0]`.
    base: u64,
    /// Scratch: angle labels in history order (0 false, 1 correct, 2 unlabelled).
    labels: Vec<u8>,
    /// Scratch: keys handed to the KS scan.
    keys: Vec<u64>,
}

impl ResponseOrder {
    /// Rebuilds the order from scratch when it does not describe `occ` (e.g. after deserializing).
    fn sync(&mut self, occ: &VecDeque<Occurrence>) {
        if self.sorted.len() == occ.len() {
            return;
        }
        self.base = 0;
        self.sorted.clear();
        self.sorted.extend(occ.iter().enumerate().map(|(i, o)| (response_key(o.response), i as u64)));
        self.sorted.sort_unstable();
    }
}

impl<F> LearnedFeature<F> {
    /// A fresh feature without history: KSD 0, no model.
    pub fn new(id: u64, feature: F, created: u64) -> Self {
        Self {
            id,
            feature,
            created,
            times_chosen: 0,
            times_present: 0,
            threshold: Threshold { alpha: 1.0, ksd: 0.0, n_correct: 0, n_false: 0 },
            mixture: None,
            expected_mu0: None,
            quality: Threshold::default(),
            quality_mu0: None,
            n_at_selection: 0.0,
            occurrences: VecDeque::new(),
            fold: 1,
            order: ResponseOrder::default(),
            memo: None,
        }
    }

    /// The same feature for an `n`-fold symmetric grasp (see [`LearnedFeature::fold`]).
    pub fn with_fold(mut self, n: u32) -> Self {
        self.fold = n.max(1);
        self
    }

    /// The most concentrated component modelling ≥ `min_points` points, (μ_k*, κ_k*) on the
    /// n-fold circle (see [`LearnedFeature::fold`]).
    pub fn offset(&self, min_points: f64) -> Option<(f64, f64)> {
        self.mixture.as_ref()?.most_concentrated(min_points).map(|c| (c.mu, c.kappa))
    }

    /// The hand offset μ_k*/n (radians, in (−π/n, π/n]) the feature recommends from.
    pub fn hand_offset(&self, min_points: f64) -> Option<f64> {
        self.offset(min_points).map(|(mu, _)| mu / self.fold as f64)
    }

    /// θ_h(f) = θ_f + μ_k*/n for a feature measured at orientation `orientation`.
    pub fn predict(&self, orientation: f64, min_points: f64) -> Option<f64> {
        self.hand_offset(min_points).map(|mu| wrap(orientation + mu))
    }

    /// The selection score: KSD_f's lower confidence bound (see [`Threshold::lower_bound`]).
    pub fn score(&self, confidence: f64) -> f64 {
        self.threshold.lower_bound(confidence)
    }

    /// Present and usable: f_f > α_f, a positive selection score and a component to predict from.
    pub fn usable(&self, response: f64, min_points: f64, confidence: f64) -> bool {
        self.score(confidence) > 0.0 && response > self.threshold.alpha && self.offset(min_points).is_some()
    }

    /// Algorithm 6.1: (1) α_f, KSD_f from the occurrences labelled correct when Δθ_f < t_Δθ
    /// and μ0 < `mu0_good` (the quality term is a deviation, see [`LearnerParams::mu0_good`]);
    /// (2) the mixture of offsets over occurrences with f_f > α_f; (3) Ê(μ0) (Eq. 6.8, or the
    /// plain mean over present instances, see [`super::expected::mean_mu0`]).
    ///
    /// Occurrences without a recorded prediction (the feature had no model yet) carry no label;
    /// while *no* occurrence is labelled the model is provisional: α below every response, KSD 0
    /// (never chosen) but a mixture over all occurrences, so that the feature starts recording
    /// predictions. Cost control (a documented simplification): a feature whose KSD lower bound
    /// is not positive — it cannot be chosen — gets the O(N) [`mode_model`] (its offset mode over a
    /// uniform background: enough to keep recording predictions); a usable feature gets full K = 1..K_max ICL selection when
    /// N_f is small, new, or has changed by the factor `reselect_growth` since the last
    /// selection, and otherwise `warm_iterations` of EM warm-started from its current mixture.
    pub fn refit(&mut self, t_delta_theta: f64, p: &LearnerParams, rng: &mut PreshapeRng) {
        // Modes of the current model that predict at the t_Δθ resolution (real-angle spread
        // 1/(n√κ) ≤ t_Δθ) and model ≥ min_component_points points.
        let n_fold = self.fold as f64;
        let modes: Vec<f64> = match (&self.mixture, p.angle_label) {
            (Some(m), AngleLabel::AnyMode) => m
                .components
                .iter()
                .filter(|c| m.n * c.weight >= p.min_component_points - 1e-9)
                .filter(|c| c.kappa * (n_fold * t_delta_theta).powi(2) >= 1.0)
                .map(|c| c.mu)
                .collect(),
            _ => Vec::new(),
        };
        let label = |o: &Occurrence| {
            let e = o.error?;
            let any_mode = o
                .offset
                .map_or(PI, |off| modes.iter().map(|&mu| folded_distance(off, mu, 1) / n_fold).fold(PI, f64::min));
            Some((
                o.response,
                e.min(any_mode) < t_delta_theta && (p.correct_when == CorrectWhen::Angle || o.mu0 < p.mu0_good),
            ))
        };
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
        // One pass over the record: angle labels (bits 0–1: false, correct, unlabelled), quality
        // labels (bit 2) and both tallies, and the lowest response.
        let mut tally = Tally::default();
        let mut q_tally = Tally::default();
        let mut low = f64::INFINITY;
        order.labels.clear();
        for o in &self.occurrences {
            let l = match label(o) {
                Some((v, c)) => {
                    tally.add(v, c);
                    c as u8
                }
                None => 2,
            };
            let good = o.mu0 < p.mu0_good;
            q_tally.add(o.response, good);
            low = low.min(o.response);
            order.labels.push(l | (good as u8) << 2);
        }
        order.keys.clear();
        if tally.needs_keys() {
            let (labels, base) = (&order.labels, order.base);
            order.keys.extend(order.sorted.iter().filter_map(|&(k, pos)| {
                let l = labels[(pos - base) as usize] & 3;
                (l != 2).then_some(k | l as u64)
            }));
        }
        self.threshold = if !tally.is_empty() {
            threshold_presorted(&tally, &order.keys)
        } else {
            Threshold { alpha: if low.is_finite() { low - 1e-9 } else { 1.0 }, ksd: 0.0, n_correct: 0, n_false: 0 }
        };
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
        if p.class_choice.by_quality() {
            order.keys.clear();
            if q_tally.needs_keys() {
                let (labels, base) = (&order.labels, order.base);
                order.keys.extend(order.sorted.iter().map(|&(k, pos)| k | (labels[(pos - base) as usize] >> 2) as u64));
            }
            self.quality = threshold_presorted(&q_tally, &order.keys);
            let qa = self.quality.alpha;
            // Without a single poor grasp on record the threshold separates nothing (α would sit
            // below every response): the feature cannot yet say where its class does well.
            self.quality_mu0 = if self.quality.n_false > 0 && self.quality.lower_bound(p.ksd_confidence) > 0.0 {
                mean_mu0(self.occurrences.iter().filter(|o| o.response > qa).map(|o| o.mu0))
            } else {
                None
            };
        }
        // Ê(μ0) matters only for a feature that can be chosen (None otherwise: saves time).
        let alpha = self.threshold.alpha;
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

    /// Records this feature's measurement of a finished grasp (Algorithm 6.2 step 5).
    pub fn record(&mut self, seq: u64, measured: (f64, f64), prediction: Option<f64>, outcome: (Option<f64>, f64)) {
        let n = self.fold;
        self.memo = None;
        self.order.sync(&self.occurrences);
        let key = (response_key(measured.0), self.order.base + self.occurrences.len() as u64);
        let at = self.order.sorted.partition_point(|e| *e < key);
        self.order.sorted.insert(at, key);
        self.occurrences.push_back(Occurrence::new(seq, measured, prediction, outcome, n));
    }

    /// Drops occurrences older than instance `oldest_seq` (instance-list cap).
    pub fn forget_before(&mut self, oldest_seq: u64) {
        self.expire(oldest_seq, usize::MAX);
    }

    /// Drops, oldest first, every occurrence older than instance `oldest_seq` (the instance
    /// list's cap) and then as many more as exceed `cap` (the occurrence cap,
    /// [`LearnerParams::occurrence_cap`]): the record becomes the feature's latest `cap`
    /// occurrences of listed instances. Returns how many were dropped.
    pub fn expire(&mut self, oldest_seq: u64, cap: usize) -> usize {
        self.order.sync(&self.occurrences);
        let mut dropped = 0;
        while self.occurrences.front().is_some_and(|o| o.seq < oldest_seq || self.occurrences.len() > cap) {
            let o = self.occurrences.pop_front().expect("front exists");
            // A few expiries (the steady state: one per episode) are found by binary search;
            // many at once by one pass.
            if dropped < 8 {
                let key = (response_key(o.response), self.order.base + dropped as u64);
                match self.order.sorted.binary_search(&key) {
                    Ok(i) => {
                        self.order.sorted.remove(i);
                    }
                    Err(_) => debug_assert!(false, "response order out of step"),
                }
            }
            dropped += 1;
        }
        if dropped > 0 {
            self.memo = None;
            let base = self.order.base + dropped as u64;
            if dropped > 8 {
                self.order.sorted.retain(|&(_, pos)| pos >= base);
            }
            self.order.base = base;
        }
        dropped
    }

    /// Calls `visit` with the seq of every occurrence whose response exceeds `alpha`, in no
    /// particular order. Reads the sorted response order, so it costs the number of such
    /// occurrences (plus a binary search), not the size of the record.
    pub fn for_each_seq_above(&mut self, alpha: f64, mut visit: impl FnMut(u64)) {
        self.order.sync(&self.occurrences);
        // response > α ⇒ response_key(response) ≥ response_key(α); keys equal to α's (responses
        // within an ulp of it) are checked exactly.
        let from = self.order.sorted.partition_point(|&(k, _)| k < response_key(alpha));
        let base = self.order.base;
        for &(_, pos) in &self.order.sorted[from..] {
            let o = &self.occurrences[(pos - base) as usize];
            if o.response > alpha {
                visit(o.seq);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::von_mises::sample;
    use crate::rng::{stream, Stage};
    use rand::RngExt;

    /// A three-finger feature whose hand offset is 0.4 rad modulo 2π/3: θ_H is drawn at any
    /// of the three equivalent azimuths, yet one component models it and predictions land
    /// within a few degrees of an equivalent.
    #[test]
    fn folded_offsets_need_one_component() {
        let p = LearnerParams::default();
        let mut rng = stream(3, 0, Stage::Learn);
        let mut f = LearnedFeature::new(0, (), 0).with_fold(3);
        for seq in 0..90u64 {
            let theta_f: f64 = rng.random::<f64>() * std::f64::consts::TAU;
            let k = (seq % 3) as f64;
            let theta_h = wrap(theta_f + 0.4 + k * std::f64::consts::TAU / 3.0 + sample(0.0, 400.0, &mut rng));
            let pred = f.predict(theta_f, p.min_component_points);
            f.record(seq, (0.9, theta_f), pred, (Some(theta_h), 0.1));
            f.refit(p.t_delta_theta(0), &p, &mut rng);
        }
        assert!(f.threshold.ksd > 0.5, "{:?}", f.threshold);
        let off = f.hand_offset(p.min_component_points).unwrap();
        assert!(folded_distance(off, 0.4, 3) < 3f64.to_radians(), "{off}");
        let correct = f.occurrences.iter().filter(|o| o.error.is_some_and(|e| e < 10f64.to_radians())).count();
        assert!(correct >= 75, "{correct}");
    }

    /// Quality threshold: responses above 0.8 come with good grasps (μ0 0.1), below with poor
    /// ones (1.0); α lands between and the quality mean is that of the good grasps. Without a
    /// single poor grasp the feature says nothing.
    #[test]
    fn quality_threshold_separates_good_from_poor() {
        let p = LearnerParams::default();
        let mut rng = stream(4, 0, Stage::Learn);
        let mut f = LearnedFeature::new(0, (), 0).with_fold(2);
        let mut only_good = LearnedFeature::new(1, (), 0).with_fold(2);
        for seq in 0..60u64 {
            let good = seq % 2 == 0;
            let r = if good { 0.85 + 0.1 * rng.random::<f64>() } else { 0.5 + 0.25 * rng.random::<f64>() };
            let mu0 = if good { 0.1 } else { 1.0 };
            f.record(seq, (r, 0.0), None, (Some(0.3), mu0));
            only_good.record(seq, (0.9, 0.0), None, (Some(0.3), 0.1));
        }
        f.refit(p.t_delta_theta(0), &p, &mut rng);
        only_good.refit(p.t_delta_theta(0), &p, &mut rng);
        assert!(f.quality.alpha > 0.75 && f.quality.alpha < 0.85, "{:?}", f.quality);
        assert!((f.quality.ksd - 1.0).abs() < 1e-12);
        assert!((f.quality_mu0.unwrap() - 0.1).abs() < 1e-12);
        assert!(only_good.quality_mu0.is_none());
    }

    /// The incrementally kept response order and the refit memo change nothing: a feature
    /// refitted after every record/expiry equals one rebuilt from its serialized occurrences
    /// (no cache) and refitted with the same random stream, and a repeated refit is a no-op.
    #[test]
    fn cached_order_and_memo_match_a_fresh_refit() {
        let p = LearnerParams::default();
        let mut rng = stream(7, 0, Stage::Learn);
        let mut f = LearnedFeature::new(0, (), 0).with_fold(2);
        for seq in 0..200u64 {
            let r: f64 = (rng.random::<f64>() * 20.0).floor() / 20.0; // ties in the responses
            let theta_f: f64 = rng.random::<f64>() * std::f64::consts::TAU;
            let theta_h = if r > 0.6 { wrap(theta_f + 0.3 + sample(0.0, 200.0, &mut rng)) } else { theta_f + 2.0 * r };
            let pred = f.predict(theta_f, p.min_component_points);
            f.record(seq, (r, theta_f), pred, (Some(theta_h), if r > 0.6 { 0.1 } else { 0.8 }));
            f.forget_before(seq.saturating_sub(120));
            let mut fresh: LearnedFeature<()> = serde_json::from_str(&serde_json::to_string(&f).unwrap()).unwrap();
            let (mut r1, mut r2) = (rng.clone(), rng.clone());
            f.refit(p.t_delta_theta(0), &p, &mut r1);
            fresh.refit(p.t_delta_theta(0), &p, &mut r2);
            assert_eq!(serde_json::to_string(&f).unwrap(), serde_json::to_string(&fresh).unwrap(), "seq {seq}");
            assert_eq!(r1, r2, "random streams diverged at seq {seq}");
            let before = serde_json::to_string(&f).unwrap();
            let mut r3 = r1.clone();
            f.refit(p.t_delta_theta(0), &p, &mut r1);
            fresh.refit(p.t_delta_theta(0), &p, &mut r3);
            assert_eq!(serde_json::to_string(&f).unwrap(), serde_json::to_string(&fresh).unwrap(), "seq {seq}");
            assert!(f.memo.is_none() || serde_json::to_string(&f).unwrap() == before);
            rng = r1;
        }
        assert!(f.threshold.ksd > 0.0 && f.quality.ksd > 0.0);
    }
}
