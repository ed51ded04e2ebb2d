//! A learned feature: its structure, its record of occurrences, and its model
//! (α_f, KSD_f, the von Mises mixture of offsets, Ê(μ0)) refitted by Algorithm 6.1.

use std::collections::VecDeque;
use std::f64::consts::PI;

use serde::{Deserialize, Serialize};

use super::ksd::{response_key, Threshold};
use super::mixture::Mixture;
use super::von_mises::{folded_distance, wrap};

#[path = "feature_refit.rs"]
mod refit;
#[path = "feature_serde.rs"]
mod serde_form;

use refit::{RefitMemo, ResponseOrder};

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
    /// Grasps its class had made when it was created (the class's next instance `seq`; 0 in
    /// a checkpoint older than the field), for `feature_age = "class_grasps"`.
    pub created_grasp: u64,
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
    /// occurrence (angle ignored), for the class choice (see [`LearnerParams::class_choice`](crate::learn::LearnerParams::class_choice)).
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

impl<F: PartialEq> PartialEq for LearnedFeature<F> {
    /// Equal state: every field but the caches `order` and `memo`, which a restored feature
    /// rebuilds.
    fn eq(&self, o: &Self) -> bool {
        self.id == o.id
            && self.feature == o.feature
            && self.created == o.created
            && self.created_grasp == o.created_grasp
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

impl<F> LearnedFeature<F> {
    /// A fresh feature without history: KSD 0, no model.
    pub fn new(id: u64, feature: F, created: u64) -> Self {
        Self {
            id,
            feature,
            created,
            created_grasp: 0,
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
    /// [`LearnerParams::occurrence_cap`](crate::learn::LearnerParams::occurrence_cap)): the record becomes the feature's latest `cap`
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
#[path = "feature_tests.rs"]
mod tests;
