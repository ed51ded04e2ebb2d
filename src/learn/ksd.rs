//! The Kolmogorov–Smirnov threshold of a feature (Piater §6.4.2, Algorithm 6.1 step 1).
//!
//! Given the responses f_f of a feature's occurrences, each labelled correct (its prediction
//! erred by less than t_Δθ) or false, α_f is the cut that maximises the KS distance between
//! the two conditional response distributions, signed so that correct cases lie *above* it:
//! KSD_f = max_α [F_false(α) − F_correct(α)]. When no cut puts more correct than false mass
//! above it the feature is not characteristic and KSD_f = 0.

use serde::{Deserialize, Serialize};

/// A threshold α_f and its KS distance KSD_f ∈ [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Threshold {
    /// Cut point: the feature counts as present when f_f > α_f.
    pub alpha: f64,
    /// The KS distance at α_f (0 for a non-characteristic feature).
    pub ksd: f64,
    /// Number of correct cases in the history.
    pub n_correct: usize,
    /// Number of false cases in the history.
    pub n_false: usize,
}

impl Default for Threshold {
    /// No history: α above every response, KSD 0.
    fn default() -> Self {
        Self { alpha: 1.0, ksd: 0.0, n_correct: 0, n_false: 0 }
    }
}

impl Threshold {
    /// KSD_f minus `c` times the two-sample KS scale √((n₁+n₂)/(n₁n₂)) (c = 1.36 is the 5 %
    /// critical value): a lower confidence bound that keeps features with a handful of lucky
    /// cases from out-ranking well-supported ones. With no false case, √(1/n₁).
    pub fn lower_bound(&self, c: f64) -> f64 {
        if self.ksd <= 0.0 || self.n_correct == 0 {
            return self.ksd.min(0.0);
        }
        let (n1, n2) = (self.n_correct as f64, self.n_false as f64);
        let scale = if self.n_false == 0 { (1.0 / n1).sqrt() } else { ((n1 + n2) / (n1 * n2)).sqrt() };
        self.ksd - c * scale
    }
}

/// Order-preserving map of f64 to u64 (total order).
fn order_bits(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | (1 << 63)
    }
}

/// Inverse of [`order_bits`].
fn from_order_bits(k: u64) -> f64 {
    f64::from_bits(if k >> 63 == 1 { k & !(1 << 63) } else { !k })
}

/// The sort key of a response: its order-preserving bits with the lowest bit cleared (the
/// label goes there; responses are thus compared to within one ulp).
pub(crate) fn response_key(v: f64) -> u64 {
    order_bits(v) & !1
}

/// Counts and extremes of a labelled history, folded in history order (so that a caller
/// that scans presorted keys gets exactly what [`threshold`] computes).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Tally {
    n_correct: usize,
    n_false: usize,
    top: f64,
    low: f64,
}

impl Default for Tally {
    fn default() -> Self {
        Self { n_correct: 0, n_false: 0, top: f64::NEG_INFINITY, low: f64::INFINITY }
    }
}

impl Tally {
    /// Adds one `(response, correct)` case.
    #[inline]
    pub(crate) fn add(&mut self, v: f64, correct: bool) {
        if correct {
            self.n_correct += 1;
        } else {
            self.n_false += 1;
        }
        self.top = self.top.max(v);
        self.low = self.low.min(v);
    }

    /// No case at all.
    pub(crate) fn is_empty(&self) -> bool {
        self.n_correct + self.n_false == 0
    }

    /// Whether [`threshold_presorted`] needs the sorted keys (both labels present).
    pub(crate) fn needs_keys(&self) -> bool {
        self.n_correct > 0 && self.n_false > 0
    }
}

/// Computes (α_f, KSD_f) from `(response, correct)` pairs.
///
/// α_f is placed midway between the two distinct responses that the best cut separates.
/// Conventions for degenerate histories (documented choices): no pairs or no correct case →
/// KSD 0 with α above every response (never present); correct cases but no false case → KSD 1
/// with α just below the smallest response (every prediction so far was right). A
/// non-characteristic feature keeps α at the top response so it is never "present".
pub fn threshold(pairs: &[(f64, bool)]) -> Threshold {
    let mut tally = Tally::default();
    pairs.iter().for_each(|&(v, c)| tally.add(v, c));
    let mut keys = Vec::new();
    if tally.needs_keys() {
        // Sort u64 keys: the order-preserving bits of f_f with the label in the lowest bit
        // (much faster than sorting pairs).
        keys = pairs.iter().map(|&(v, c)| response_key(v) | c as u64).collect();
        keys.sort_unstable();
    }
    threshold_presorted(&tally, &keys)
}

/// [`threshold`] from the tally of the pairs and their keys (`response_key(v) | correct`)
/// ordered by `key >> 1` (the order of the labels among equal responses does not matter: each
/// group of equal responses is counted whole before a cut is tried). `keys` is read only
/// when [`Tally::needs_keys`].
pub(crate) fn threshold_presorted(tally: &Tally, keys: &[u64]) -> Threshold {
    let Tally { n_correct, n_false, top, low } = *tally;
    if n_correct + n_false == 0 {
        return Threshold { alpha: 1.0, ksd: 0.0, n_correct, n_false };
    }
    if n_correct == 0 {
        return Threshold { alpha: top, ksd: 0.0, n_correct, n_false };
    }
    if n_false == 0 {
        return Threshold { alpha: low - 1e-9 * (1.0 + low.abs()), ksd: 1.0, n_correct, n_false };
    }
    debug_assert_eq!(keys.len(), n_correct + n_false);
    let (fc, ff) = (1.0 / n_correct as f64, 1.0 / n_false as f64);
    let (mut cdf_c, mut cdf_f) = (0.0, 0.0);
    let mut best = Threshold { alpha: top, ksd: 0.0, n_correct, n_false };
    let mut i = 0;
    while i < keys.len() {
        let v = keys[i] >> 1;
        while i < keys.len() && keys[i] >> 1 == v {
            if keys[i] & 1 == 1 {
                cdf_c += fc;
            } else {
                cdf_f += ff;
            }
            i += 1;
        }
        if i == keys.len() {
            break;
        }
        let d = cdf_f - cdf_c;
        if d > best.ksd + 1e-12 {
            let (lo, hi) = (from_order_bits(v << 1), from_order_bits(keys[i] & !1));
            best = Threshold { alpha: 0.5 * (lo + hi), ksd: d, n_correct, n_false };
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{stream, Stage};
    use rand::RngExt;

    #[test]
    fn finds_a_planted_cut() {
        let mut rng = stream(5, 0, Stage::Learn);
        // Correct cases have responses in (0.62, 1], false ones in [0, 0.6).
        let pairs: Vec<(f64, bool)> = (0..400)
            .map(|i| {
                let correct = i % 2 == 0;
                let u: f64 = rng.random();
                (if correct { 0.62 + 0.38 * u } else { 0.6 * u }, correct)
            })
            .collect();
        let t = threshold(&pairs);
        assert!((t.ksd - 1.0).abs() < 1e-12, "{t:?}");
        assert!(t.alpha > 0.58 && t.alpha < 0.64, "{t:?}");
        // With overlap the cut still lands near the planted value.
        let noisy: Vec<(f64, bool)> = (0..2000)
            .map(|_| {
                let r: f64 = rng.random();
                let correct = if r > 0.7 { rng.random::<f64>() < 0.9 } else { rng.random::<f64>() < 0.1 };
                (r, correct)
            })
            .collect();
        let t = threshold(&noisy);
        assert!((t.alpha - 0.7).abs() < 0.03 && t.ksd > 0.6, "{t:?}");
    }

    #[test]
    fn independent_responses_give_near_zero() {
        let mut rng = stream(6, 0, Stage::Learn);
        let pairs: Vec<(f64, bool)> = (0..4000).map(|_| (rng.random::<f64>(), rng.random::<f64>() < 0.5)).collect();
        assert!(threshold(&pairs).ksd < 0.05);
        // Correct cases *below* the cut: not characteristic.
        let inverted: Vec<(f64, bool)> = (0..100).map(|i| (i as f64 / 100.0, i < 50)).collect();
        assert_eq!(threshold(&inverted).ksd, 0.0);
    }

    #[test]
    fn degenerate_histories() {
        assert_eq!(threshold(&[]).ksd, 0.0);
        assert_eq!(threshold(&[(0.5, false)]).ksd, 0.0);
        let t = threshold(&[(0.5, true), (0.7, true)]);
        assert_eq!(t.ksd, 1.0);
        assert!(t.alpha < 0.5);
    }
}
