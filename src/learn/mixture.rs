//! Von Mises mixtures p_mix(θ) = Σ_k P(k) p_vM(θ | μ_k, κ_k) (Piater Eq. 6.4), fitted by
//! maximum likelihood (Eq. 6.5) with EM and the number of components chosen by ICL.
//!
//! Why EM rather than the dissertation's gradient ascent (Eqs. 6.6–6.7): both maximise the
//! same likelihood, but EM needs no step size, keeps P(k) on the simplex and κ ≥ 0 by
//! construction, increases the likelihood monotonically, and its κ M-step is exact —
//! the weighted ML condition A(κ_k) = R̄_k is solved by the Newton inverse
//! [`a_inverse`] — so it converges in a few dozen cheap iterations.

use std::f64::consts::TAU;

use rand::RngExt;
use serde::{Deserialize, Serialize};

use super::von_mises::{a_inverse, circular_mean, wrap};

/// One component of a von Mises mixture.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Component {
    /// Mixing weight P(k).
    pub weight: f64,
    /// Mean direction μ_k (rad, in (−π, π]).
    pub mu: f64,
    /// Concentration κ_k ≥ 0 (capped).
    pub kappa: f64,
}

/// A fitted mixture: its components and the (weighted) number of points N_f it models.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mixture {
    /// The components, sorted by mean direction.
    pub components: Vec<Component>,
    /// Total weight of the data the mixture was fitted to (N_f).
    pub n: f64,
    /// Log-likelihood of that data (0 for a [`super::mode_model::mode_model`]).
    pub log_likelihood: f64,
    /// The ICL criterion value of this fit, lower is better (0 for a [`super::mode_model::mode_model`]).
    pub icl: f64,
}

/// Settings of one mixture fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitOptions {
    /// Largest number of components tried (K_max).
    pub k_max: usize,
    /// Random restarts per K ≥ 2 (K = 1 is closed form).
    pub restarts: usize,
    /// Cap on every κ (degenerate data: identical angles).
    pub kappa_max: f64,
    /// EM iteration limit per run.
    pub max_iter: usize,
    /// Stop when the log-likelihood improves by less than `tol · N`.
    pub tol: f64,
    /// Every component must model at least this many points on average (limits K ≤ N / this).
    pub min_points_per_component: f64,
}

impl Default for FitOptions {
    fn default() -> Self {
        Self { k_max: 6, restarts: 4, kappa_max: 1000.0, max_iter: 100, tol: 1e-5, min_points_per_component: 3.0 }
    }
}

impl Mixture {
    /// The mixture density p_mix(θ).
    pub fn density(&self, theta: f64) -> f64 {
        self.components.iter().map(|c| c.weight * super::von_mises::density(theta, c.mu, c.kappa)).sum()
    }

    /// k* = argmax κ_k over components modelling at least `min_points` points (N P(k) ≥ 3 in
    /// Algorithm 6.2 step 3); None when no component qualifies.
    pub fn most_concentrated(&self, min_points: f64) -> Option<&Component> {
        self.components
            .iter()
            .filter(|c| self.n * c.weight >= min_points - 1e-9)
            .max_by(|a, b| a.kappa.total_cmp(&b.kappa).then(b.mu.total_cmp(&a.mu)))
    }
}

/// Angles with their cos/sin and weights, shared by every EM run of a fit.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct CircularData {
    pub(super) angles: Vec<f64>,
    pub(super) cos: Vec<f64>,
    pub(super) sin: Vec<f64>,
    pub(super) w: Vec<f64>,
    pub(super) total: f64,
}

impl CircularData {
    /// Data from angles (rad) and optional non-negative weights (None: unit weights).
    pub fn new(angles: &[f64], weights: Option<&[f64]>) -> Self {
        let (sin, cos) = angles.iter().map(|a| a.sin_cos()).unzip();
        let w: Vec<f64> = weights.map_or_else(|| vec![1.0; angles.len()], |w| w.to_vec());
        let total = w.iter().sum();
        Self { angles: angles.to_vec(), cos, sin, w, total }
    }

    /// An empty unit-weight data set with room for `n` points.
    pub fn with_capacity(n: usize) -> Self {
        Self {
            angles: Vec::with_capacity(n),
            cos: Vec::with_capacity(n),
            sin: Vec::with_capacity(n),
            w: Vec::with_capacity(n),
            total: 0.0,
        }
    }

    /// Appends a unit-weight point whose cos/sin the caller already has.
    pub fn push(&mut self, angle: f64, cos: f64, sin: f64) {
        self.angles.push(angle);
        self.cos.push(cos);
        self.sin.push(sin);
        self.w.push(1.0);
        self.total += 1.0;
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.angles.len()
    }

    /// No points.
    pub fn is_empty(&self) -> bool {
        self.angles.is_empty()
    }

    /// Total weight N.
    pub fn total(&self) -> f64 {
        self.total
    }
}

use CircularData as Data;

/// Per-component log normaliser and the cartesian mean direction.
#[derive(Clone, Copy)]
struct Prepared {
    ln_w: f64,
    kc: f64,
    ks: f64,
    kappa: f64,
    ln_norm: f64,
}

fn prepare(c: &[Component]) -> Vec<Prepared> {
    c.iter()
        .map(|c| Prepared {
            ln_w: c.weight.max(1e-300).ln(),
            kc: c.kappa * c.mu.cos(),
            ks: c.kappa * c.mu.sin(),
            kappa: c.kappa,
            ln_norm: TAU.ln() + pxfm::f_i0e(c.kappa).ln(),
        })
        .collect()
}

/// E-step for one point: fills `resp` with responsibilities, returns (ln p_mix, entropy of
/// the responsibilities). The entropy uses ln r_k = l_k − ln p_mix, so it costs no logarithm.
fn e_point(p: &[Prepared], cos: f64, sin: f64, resp: &mut [f64]) -> (f64, f64) {
    let mut max = f64::NEG_INFINITY;
    for (k, c) in p.iter().enumerate() {
        // κ cos(θ−μ) − κ − ln(2π I0e(κ)) + ln P(k)
        let l = c.kc * cos + c.ks * sin - c.kappa - c.ln_norm + c.ln_w;
        resp[k] = l;
        max = max.max(l);
    }
    let mut sum = 0.0;
    let mut weighted = 0.0;
    for r in resp.iter_mut() {
        let l = *r;
        *r = (l - max).exp();
        sum += *r;
        weighted += *r * (l - max);
    }
    let mut entropy = 0.0;
    if sum > 0.0 {
        let ln_sum = sum.ln();
        for r in resp.iter_mut() {
            *r /= sum;
        }
        // H = −Σ r_k ln r_k = ln Σ − Σ r_k (l_k − max)
        entropy = (ln_sum - weighted / sum).max(0.0);
        return (max + ln_sum, entropy);
    }
    (max, entropy)
}

/// Runs EM from `init`; returns (components, log-likelihood, soft-assignment entropy).
fn em(data: &Data, mut comps: Vec<Component>, opt: &FitOptions) -> (Vec<Component>, f64, f64) {
    let k = comps.len();
    let n = data.cos.len();
    let mut resp = vec![0.0; k];
    let mut prev = f64::NEG_INFINITY;
    let mut acc = vec![(0.0, 0.0, 0.0); k];
    for _ in 0..opt.max_iter {
        let p = prepare(&comps);
        acc.iter_mut().for_each(|a| *a = (0.0, 0.0, 0.0));
        let mut ll = 0.0;
        for i in 0..n {
            ll += data.w[i] * e_point(&p, data.cos[i], data.sin[i], &mut resp).0;
            for (a, &r) in acc.iter_mut().zip(&resp) {
                let wr = data.w[i] * r;
                a.0 += wr;
                a.1 += wr * data.cos[i];
                a.2 += wr * data.sin[i];
            }
        }
        for (c, a) in comps.iter_mut().zip(&acc) {
            if a.0 <= 1e-12 * data.total {
                // An empty component keeps its direction, becomes broad and negligible.
                c.weight = 1e-12;
                c.kappa = 0.0;
                continue;
            }
            c.weight = a.0 / data.total;
            c.mu = a.2.atan2(a.1);
            let r = ((a.1 * a.1 + a.2 * a.2).sqrt() / a.0).min(1.0);
            c.kappa = a_inverse(r).min(opt.kappa_max);
        }
        if ll - prev < opt.tol * data.total.max(1.0) {
            prev = ll;
            break;
        }
        prev = ll;
    }
    // Final likelihood and entropy with the final parameters.
    let p = prepare(&comps);
    let (mut ll, mut ent) = (0.0, 0.0);
    for i in 0..n {
        let (l, h) = e_point(&p, data.cos[i], data.sin[i], &mut resp);
        ll += data.w[i] * l;
        ent += data.w[i] * h;
    }
    let _ = prev;
    (comps, ll, ent)
}

/// k-means++-style seeding on the circle: means drawn among the data, κ from the seed partition.
fn seed(angles: &[f64], k: usize, opt: &FitOptions, rng: &mut impl RngExt) -> Vec<Component> {
    let n = angles.len();
    let mut mus = vec![angles[rng.random_range(0..n)]];
    while mus.len() < k {
        let d: Vec<f64> =
            angles.iter().map(|&a| mus.iter().map(|&m| 1.0 - (a - m).cos()).fold(f64::INFINITY, f64::min)).collect();
        let total: f64 = d.iter().sum();
        let pick = if total <= 0.0 {
            rng.random_range(0..n)
        } else {
            let mut u = rng.random::<f64>() * total;
            let mut j = n - 1;
            for (i, &di) in d.iter().enumerate() {
                if u < di {
                    j = i;
                    break;
                }
                u -= di;
            }
            j
        };
        mus.push(angles[pick]);
    }
    // Hard partition → initial κ per component.
    let mut groups: Vec<Vec<f64>> = vec![Vec::new(); k];
    for &a in angles {
        let j = (0..k).min_by(|&x, &y| (1.0 - (a - mus[x]).cos()).total_cmp(&(1.0 - (a - mus[y]).cos()))).unwrap_or(0);
        groups[j].push(a);
    }
    mus.iter()
        .zip(&groups)
        .map(|(&mu, g)| {
            let (_, r) = circular_mean(g, None);
            let kappa = if g.len() < 2 { 1.0 } else { a_inverse(r).min(opt.kappa_max) };
            Component { weight: 1.0 / k as f64, mu, kappa }
        })
        .collect()
}

/// ICL = −2 ln L + (3K − 1) ln N + 2 · entropy of the soft assignments.
fn icl(ll: f64, entropy: f64, k: usize, n: f64) -> f64 {
    -2.0 * ll + (3 * k - 1) as f64 * n.max(1.0).ln() + 2.0 * entropy
}

pub(super) fn finish(mut comps: Vec<Component>, ll: f64, entropy: f64, total: f64) -> Mixture {
    for c in comps.iter_mut() {
        c.mu = wrap(c.mu);
    }
    comps.sort_by(|a, b| a.mu.total_cmp(&b.mu));
    let k = comps.len();
    Mixture { components: comps, n: total, log_likelihood: ll, icl: icl(ll, entropy, k, total) }
}

/// Fits K = `k` components to prepared data by EM with `restarts` seeded restarts (best
/// likelihood kept).
pub fn fit_k_data(data: &Data, k: usize, opt: &FitOptions, rng: &mut impl RngExt) -> Mixture {
    let k = k.max(1);
    if k == 1 || data.len() < 2 {
        // Closed form: μ = mean direction, κ = A⁻¹(R̄), ln L = N(κ(R̄ − 1) − ln(2π I0e(κ))).
        let (mut c, mut s) = (0.0, 0.0);
        for i in 0..data.len() {
            c += data.w[i] * data.cos[i];
            s += data.w[i] * data.sin[i];
        }
        let r = if data.total > 0.0 { ((c * c + s * s).sqrt() / data.total).min(1.0) } else { 0.0 };
        let kappa = a_inverse(r).min(opt.kappa_max);
        let ll = data.total * (kappa * (r - 1.0) - TAU.ln() - pxfm::f_i0e(kappa).ln());
        return finish(vec![Component { weight: 1.0, mu: s.atan2(c), kappa }], ll, 0.0, data.total);
    }
    let mut best: Option<(Vec<Component>, f64, f64)> = None;
    for _ in 0..opt.restarts.max(1) {
        let init = seed(&data.angles, k, opt, rng);
        let run = em(data, init, opt);
        if best.as_ref().is_none_or(|b| run.1 > b.1) {
            best = Some(run);
        }
    }
    let (comps, ll, ent) = best.expect("at least one restart");
    finish(comps, ll, ent, data.total)
}

/// Refines an existing mixture by EM on prepared data (warm start, same K, no model selection).
pub fn refine_data(data: &Data, start: &Mixture, opt: &FitOptions) -> Mixture {
    let (comps, ll, ent) = em(data, start.components.clone(), opt);
    finish(comps, ll, ent, data.total)
}

/// Fits K = 1..K_max and returns the fit with the lowest ICL; None for empty data.
///
/// K is limited to N / `min_points_per_component` (at least 1), so tiny data (N < 3) and
/// degenerate data (all angles equal: R̄ = 1, κ capped at `kappa_max`) give one defined
/// component, never NaN.
pub fn fit(angles: &[f64], weights: Option<&[f64]>, opt: &FitOptions, rng: &mut impl RngExt) -> Option<Mixture> {
    fit_data(&Data::new(angles, weights), opt, rng)
}

/// [`fit`] on prepared data.
pub fn fit_data(data: &Data, opt: &FitOptions, rng: &mut impl RngExt) -> Option<Mixture> {
    if data.is_empty() || data.total <= 0.0 {
        return None;
    }
    let k_cap = ((data.total / opt.min_points_per_component).floor() as usize).clamp(1, opt.k_max.max(1));
    let mut best: Option<Mixture> = None;
    for k in 1..=k_cap {
        let m = fit_k_data(data, k, opt, rng);
        if best.as_ref().is_none_or(|b| m.icl < b.icl) {
            best = Some(m);
        }
    }
    best
}

#[cfg(test)]
#[path = "mixture_tests.rs"]
mod tests;
