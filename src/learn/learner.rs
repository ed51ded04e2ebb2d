//! The on-line visual learner (Piater Algorithm 6.2) over any [`FeatureSpace`].
//!
//! State: per finger class a feature set F_c, a capped instance list, and the running mean μ0
//! of the class's grasps (for exploration). Everything serialises, and the learner draws no
//! randomness of its own (all from the `PreshapeRng` passed in), so a restored learner makes
//! exactly the same decisions as the original.

use std::collections::VecDeque;

use rand::RngExt;
use serde::{Deserialize, Serialize};

use super::feature::LearnedFeature;
use super::params::LearnerParams;
use super::space::{FeatureSpace, FingerClass};
use super::von_mises::folded_distance;
use crate::params::ParamError;
use crate::rng::PreshapeRng;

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
    /// under the current models, and their number (see [`VisualLearner::recommend`]).
    #[serde(default)]
    pub absent_mu0: (f64, u64),
    /// Sum of the class-choice cost ([`LearnerParams::grasp_cost`]) over every grasp of this class.
    #[serde(default)]
    pub cost_sum: f64,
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
            cost_sum: 0.0,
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
    /// Score per class (index by [`FingerClass::index`]): Ê(μ0(f*_c)) or, with no feature
    /// present, the class's mean μ0 (0 before any grasp).
    pub scores: [f64; 2],
    /// Measurements of the features of each class in this image, in feature order: every
    /// feature of the recommended class, and of the other class those that could have changed
    /// the recommendation (see [`VisualLearner::recommend`]).
    pub measurements: [Vec<Measurement>; 2],
    /// Ids of the features of each class not measured (they could not change the
    /// recommendation); [`VisualLearner::learn`] measures those of the executed class.
    pub unmeasured: [Vec<u64>; 2],
    /// The class was switched by ε-exploration (not the argmin).
    pub explored: bool,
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

/// The learner's complete state (serialises to `learner.json`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct VisualLearner<F> {
    /// Settings.
    pub params: LearnerParams,
    /// F_2 and F_3 with their instance lists.
    pub classes: [ClassState<F>; 2],
    /// Next feature id.
    pub next_id: u64,
    /// Learning episodes so far (drives the t_Δθ schedule and pruning).
    pub episodes: u64,
    /// When frozen, `learn` changes nothing (test phases).
    pub frozen: bool,
}

/// The measurement of `f` in `image` when its response exceeds `floor` (exactly what a full
/// measurement gives), else None; non-finite measurements are treated as absent (they would
/// poison the fits).
fn measure<S: FeatureSpace>(
    space: &S,
    f: &LearnedFeature<S::Feature>,
    image: &S::Image,
    floor: f64,
    min_points: f64,
) -> Option<Measurement> {
    let (response, orientation) =
        space.evaluate_above(&f.feature, image, floor).filter(|(r, o)| r.is_finite() && o.is_finite())?;
    Some(Measurement { id: f.id, response, orientation, prediction: f.predict(orientation, min_points) })
}

/// f*_c = argmax KSD over usable measured features (ranked by the KSD lower confidence bound,
/// see [`LearnedFeature::score`]); returns (index in F_c, θ_h).
fn select<F>(features: &[LearnedFeature<F>], meas: &[Measurement], p: &LearnerParams) -> Option<(usize, f64)> {
    let min_points = p.min_component_points;
    let mut best: Option<(usize, f64, f64)> = None;
    for m in meas {
        let Some(i) = features.iter().position(|f| f.id == m.id) else { continue };
        let f = &features[i];
        if !f.usable(m.response, min_points, p.ksd_confidence) {
            continue;
        }
        let Some(h) = f.predict(m.orientation, min_points) else { continue };
        let score = f.score(p.ksd_confidence);
        if best.is_none_or(|b| score > b.2) {
            best = Some((i, h, score));
        }
    }
    best.map(|b| (b.0, b.1))
}

/// The class's quality score in this image: over the features whose quality threshold the
/// image passes, the lowest local estimate of the grasp cost (μ0, or poor = 1 / good = 0 with
/// `class_score_good_rate`) given f_f = r — the mean cost of the
/// `quality_neighbours` occurrences whose responses are nearest the measured r (a
/// nearest-neighbour regression: an image that only just passes α_f is judged by the grasps
/// that looked like it, not by the feature's best cases), with the quality-KSD lower bound of
/// that feature (equal costs: the more characteristic feature wins). None when no feature is
/// present.
fn quality_score<F>(features: &[LearnedFeature<F>], meas: &[Measurement], p: &LearnerParams) -> Option<(f64, f64)> {
    let k = p.quality_neighbours.max(1);
    let mut d: Vec<(f64, f64)> = Vec::new();
    meas.iter()
        .filter_map(|m| {
            let f = features.iter().find(|f| f.id == m.id)?;
            f.quality_mu0?;
            if m.response <= f.quality.alpha {
                return None;
            }
            d.clear();
            d.extend(f.occurrences.iter().map(|o| ((o.response - m.response).abs(), p.grasp_cost(o.mu0))));
            let k = k.min(d.len());
            if k < d.len() {
                d.select_nth_unstable_by(k - 1, |a, b| a.0.total_cmp(&b.0));
            }
            let cost = d[..k].iter().map(|x| x.1).sum::<f64>() / k as f64;
            Some((cost, f.quality.lower_bound(p.ksd_confidence)))
        })
        .min_by(|a, b| a.0.total_cmp(&b.0).then(b.1.total_cmp(&a.1)))
}

/// The lowest Ê(μ0) over the usable features present in the image (None when none is).
fn lowest_expected<F>(features: &[LearnedFeature<F>], meas: &[Measurement], p: &LearnerParams) -> Option<f64> {
    meas.iter()
        .filter_map(|m| {
            let f = features.iter().find(|f| f.id == m.id)?;
            f.usable(m.response, p.min_component_points, p.ksd_confidence).then_some(f.expected_mu0?)
        })
        .min_by(f64::total_cmp)
}

impl<F: Clone + PartialEq + std::fmt::Debug> VisualLearner<F> {
    /// An empty learner (F_2 = F_3 = ∅).
    pub fn new(params: LearnerParams) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self { params, classes: Default::default(), next_id: 0, episodes: 0, frozen: false })
    }

    /// Freezes or unfreezes learning.
    pub fn set_frozen(&mut self, frozen: bool) {
        self.frozen = frozen;
    }

    /// The feature set F_c.
    pub fn features(&self, class: FingerClass) -> &[LearnedFeature<F>] {
        &self.classes[class.index()].features
    }

    /// The rotational symmetry n of a class's grasp the learner models (1 without
    /// `hand_symmetry`; see [`LearnedFeature::fold`]).
    pub fn fold(&self, class: FingerClass) -> u32 {
        if self.params.hand_symmetry {
            class.fingers() as u32
        } else {
            1
        }
    }

    /// t_Δθ in force now (rad).
    pub fn t_delta_theta(&self) -> f64 {
        self.params.t_delta_theta(self.episodes)
    }

    /// Mean effective μ0 of the class's grasps, 0 before any (optimistic exploration score).
    pub fn class_mean_mu0(&self, class: FingerClass) -> f64 {
        let s = &self.classes[class.index()];
        if s.grasps == 0 {
            0.0
        } else {
            s.mu0_sum / s.grasps as f64
        }
    }

    /// The score of a class none of whose features is present: the mean grasp cost
    /// ([`LearnerParams::grasp_cost`]) of its listed grasps on which none was present either
    /// (Ê[cost | c, F_c silent]), or, while every listed grasp had one, the class mean (0
    /// before any grasp: optimistic, so an untried class is tried).
    pub fn absent_score(&self, class: FingerClass) -> f64 {
        let s = &self.classes[class.index()];
        match s.absent_mu0 {
            (m, n) if n > 0 => m,
            _ if s.grasps == 0 => 0.0,
            _ => s.cost_sum / s.grasps as f64,
        }
    }

    /// Algorithm 6.2 step 7: refit every feature of `class` (Algorithm 6.1) at the current t_Δθ.
    pub fn refit_class(&mut self, class: FingerClass, rng: &mut PreshapeRng) {
        let t = self.t_delta_theta();
        let p = &self.params;
        for f in self.classes[class.index()].features.iter_mut() {
            f.refit(t, p, rng);
        }
    }

    /// Algorithm 6.2 steps 1–4: measure F_2 and F_3, take f*_c = argmax KSD among present
    /// features (it gives θ_h = θ_f* + μ_k*/n), and choose the class c with the lowest score.
    ///
    /// Class scores (deviations, each a [`LearnerParams`] switch): with `class_by_quality` (the
    /// default) a class scores the lowest local poor-rate estimate among its features whose
    /// *quality* threshold the image passes (see `quality_score`), ties going to the more
    /// characteristic feature; otherwise Ê(μ0(f*_c)) as in the dissertation (or the lowest Ê
    /// over present features with `class_by_lowest_expected`). A class with no present
    /// feature is scored by its listed grasps on which none of its features was present
    /// either ([`VisualLearner::absent_score`], 0 before any grasp), so an untried class is
    /// tried blind and a class is judged on the images its features do not recognise. Exact
    /// ties are broken by a coin from `rng`. In addition, while learning is not frozen, the
    /// other class is taken with the decaying probability ε (`explore_*`), so a class that
    /// looks worse keeps a trickle of grasps that can prove it wrong.
    /// Two uniforms are always drawn, so the stream stays aligned.
    pub fn recommend<S>(&self, space: &S, image: &S::Image, rng: &mut PreshapeRng) -> Recommendation
    where
        S: FeatureSpace<Feature = F>,
    {
        let min_points = self.params.min_component_points;
        let mut measurements: [Vec<Measurement>; 2] = [Vec::new(), Vec::new()];
        let mut picks = [None, None];
        let mut scores = [0.0; 2];
        // Tie-break between equal scores: the quality-KSD lower bound of the deciding feature
        // (−1 for a class scored without one).
        let mut strength = [-1.0; 2];
        let mut unmeasured: [Vec<u64>; 2] = [Vec::new(), Vec::new()];
        for c in FingerClass::ALL {
            let feats = &self.classes[c.index()].features;
            let mut meas = Vec::with_capacity(feats.len());
            for f in feats {
                // Only what a response above the feature's decision floor can change is read.
                match self.decision_floor(f).and_then(|floor| measure(space, f, image, floor, min_points)) {
                    Some(m) => meas.push(m),
                    None => unmeasured[c.index()].push(f.id),
                }
            }
            picks[c.index()] = select(feats, &meas, &self.params);
            let quality = if self.params.class_by_quality { quality_score(feats, &meas, &self.params) } else { None };
            if let Some((_, lcb)) = quality {
                strength[c.index()] = lcb;
            }
            let quality = quality.map(|q| q.0);
            scores[c.index()] = match picks[c.index()] {
                _ if self.params.class_by_quality => quality.unwrap_or_else(|| self.absent_score(c)),
                Some(_) if self.params.class_by_lowest_expected => {
                    lowest_expected(feats, &meas, &self.params).unwrap_or(self.params.mu0_poor)
                }
                Some((i, _)) => feats[i].expected_mu0.unwrap_or(self.params.mu0_poor),
                None => self.absent_score(c),
            };
            measurements[c.index()] = meas;
        }
        let coin: bool = rng.random();
        let u: f64 = rng.random();
        // An image on which no usable feature of either class is present is unrecognised: while
        // learning, its class is a fair coin (both classes keep being sampled where the features
        // say nothing, instead of the globally better class starving the other's feature set).
        let unrecognised = picks.iter().all(|p| p.is_none());
        let mut class = if (unrecognised && self.params.explore_unrecognised && !self.frozen && coin)
            || (!(unrecognised && self.params.explore_unrecognised && !self.frozen)
                && (scores[0] < scores[1]
                    || (scores[0] == scores[1] && (strength[0] > strength[1] || (strength[0] == strength[1] && coin)))))
        {
            FingerClass::Two
        } else {
            FingerClass::Three
        };
        let explored = !self.frozen && u < self.params.explore_probability(self.episodes);
        if explored {
            class = FingerClass::ALL[1 - class.index()];
        }
        let ci = class.index();
        let feats = &self.classes[ci].features;
        measurements[ci] = self.complete(space, image, feats, &measurements[ci], &unmeasured[ci]);
        unmeasured[ci].clear();
        let pick = select(feats, &measurements[ci], &self.params);
        Recommendation {
            class,
            azimuth: pick.map(|p| p.1),
            feature: pick.map(|p| self.classes[class.index()].features[p.0].id),
            scores,
            measurements,
            unmeasured,
            explored,
        }
    }

    /// The response above which a measurement of `f` can change a recommendation, None when
    /// none can: α_f while `f` can be usable (positive score and a component to predict from,
    /// [`select`]), the quality threshold's α while `f` has a quality mean (`quality_score`),
    /// the lower of the two when both hold. Below it a measurement is read by neither.
    fn decision_floor(&self, f: &LearnedFeature<F>) -> Option<f64> {
        let p = &self.params;
        let usable = (f.score(p.ksd_confidence) > 0.0 && f.offset(p.min_component_points).is_some())
            .then_some(f.threshold.alpha);
        let quality = (p.class_by_quality && f.quality_mu0.is_some()).then_some(f.quality.alpha);
        let floor = match (usable, quality) {
            (Some(a), Some(b)) => Some(a.min(b)),
            (a, b) => a.or(b),
        }?;
        // A threshold that is not a number would compare unlike a floor: measure in full.
        Some(if floor.is_finite() { floor } else { f64::NEG_INFINITY })
    }

    /// `meas` (measurements of some of `feats`, in feature order) completed by measuring the
    /// features listed in `missing`, in feature order.
    fn complete<S>(
        &self,
        space: &S,
        image: &S::Image,
        feats: &[LearnedFeature<F>],
        meas: &[Measurement],
        missing: &[u64],
    ) -> Vec<Measurement>
    where
        S: FeatureSpace<Feature = F>,
    {
        if missing.is_empty() {
            return meas.to_vec();
        }
        let min_points = self.params.min_component_points;
        let mut out = Vec::with_capacity(feats.len());
        let mut known = meas.iter().peekable();
        for f in feats {
            if known.peek().is_some_and(|m| m.id == f.id) {
                out.extend(known.next().copied());
            } else if missing.contains(&f.id) {
                out.extend(measure(space, f, image, f64::NEG_INFINITY, min_points));
            }
        }
        out
    }

    /// Algorithm 6.2 steps 5–10 for the executed grasp `grasp` following `rec`.
    ///
    /// A failed grasp (θ_H = None) is recorded with error π and μ0 = `mu0_poor`: it counts as a
    /// false prediction for every feature's KSD, lowers Ê(μ0) of features that recommended it,
    /// contributes no offset to any mixture, and always triggers the refit (step 7) and, lacking
    /// θ_H to check a renewed prediction against, the addition of new features (step 10).
    pub fn learn<S>(
        &mut self,
        space: &S,
        image: &S::Image,
        rec: &Recommendation,
        grasp: &GraspRecord,
        rng: &mut PreshapeRng,
    ) -> LearnReport
    where
        S: FeatureSpace<Feature = F>,
    {
        let t = self.t_delta_theta();
        let mut report = LearnReport { frozen: self.frozen, t_delta_theta: t, ..Default::default() };
        if self.frozen {
            return report;
        }
        let p = self.params.clone();
        let ci = grasp.class.index();
        let mu0 = effective_mu0(grasp.final_azimuth, grasp.mu0, p.mu0_poor);
        // A non-finite θ_H (or executed azimuth) is treated as a failed grasp.
        let theta_h = grasp.final_azimuth.filter(|t| t.is_finite() && grasp.azimuth.is_finite());
        let episode = self.episodes;
        // The executed class's measurements, completed if the recommendation left some out
        // (when the executed class is not the recommended one).
        let meas = self.complete(space, image, &self.classes[ci].features, &rec.measurements[ci], &rec.unmeasured[ci]);
        // Step 5: append the instance.
        let fold = self.fold(grasp.class);
        let cls = &mut self.classes[ci];
        let seq = cls.next_seq;
        cls.next_seq += 1;
        cls.instances.push_back(Instance {
            seq,
            episode,
            azimuth: if grasp.azimuth.is_finite() { grasp.azimuth } else { 0.0 },
            final_azimuth: theta_h,
            mu0: grasp.mu0.filter(|m| m.is_finite()),
            probes: grasp.probes,
        });
        cls.mu0_sum += mu0;
        cls.cost_sum += p.grasp_cost(mu0);
        cls.grasps += 1;
        for m in &meas {
            if let Some(f) = cls.features.iter_mut().find(|f| f.id == m.id) {
                if f.usable(m.response, p.min_component_points, p.ksd_confidence) {
                    f.times_present += 1;
                }
                if rec.class == grasp.class && rec.feature == Some(f.id) {
                    f.times_chosen += 1;
                }
                f.record(seq, (m.response, m.orientation), m.prediction, (theta_h, mu0));
            }
        }
        while cls.instances.len() > p.instance_cap {
            cls.instances.pop_front();
        }
        // Occurrences of dropped instances go, and each feature keeps at most its latest
        // `occurrence_cap` (the occurrence cap's replacement rule: oldest first).
        if let Some(oldest) = cls.instances.front().map(|i| i.seq) {
            cls.features.iter_mut().for_each(|f| {
                f.expire(oldest, p.occurrence_cap);
            });
        }
        // Step 6: was the executed recommendation right? Wrong = the azimuth erred by ≥ t_Δθ, or
        // the grasp was poor (μ0 ≥ mu0_good: the class did not suit this object).
        let err = |h: f64| theta_h.map_or(std::f64::consts::PI, |t| folded_distance(t, h, fold));
        let poor = mu0 >= p.mu0_good;
        report.error = err(grasp.azimuth);
        if report.error >= t || poor {
            // Step 7: refit every feature of the class (Algorithm 6.1).
            for f in cls.features.iter_mut() {
                f.refit(t, &p, rng);
            }
            report.refitted = true;
            // Step 8: predict again with c fixed (a poor grasp stays wrong whatever the angle).
            let again = select(&cls.features, &meas, &p);
            report.repredicted_error = again.map(|(_, h)| err(h));
            let still_wrong = poor || report.repredicted_error.is_none_or(|e| e >= t);
            // Step 9/10: still wrong → a sampled and an expanded feature (from a poor grasp only
            // if `generate_on_poor`).
            if still_wrong && (!poor || p.generate_on_poor) {
                let parent = if cls.features.is_empty() { None } else { Some(rng.random_range(0..cls.features.len())) };
                let mut new = Vec::new();
                if let Some(f) = space.sample(image, rng) {
                    new.push(f);
                }
                if let Some(f) = parent.and_then(|i| space.expand(&cls.features[i].feature, image, rng)) {
                    new.push(f);
                }
                for f in new {
                    if cls.features.iter().any(|g| g.feature == f) {
                        continue;
                    }
                    let mut lf = LearnedFeature::new(self.next_id, f, episode).with_fold(fold);
                    self.next_id += 1;
                    if let Some(m) = space.evaluate(&lf.feature, image).filter(|(r, o)| r.is_finite() && o.is_finite())
                    {
                        lf.record(seq, m, None, (theta_h, mu0));
                    }
                    report.added.push(lf.id);
                    cls.features.push(lf);
                }
                report.pruned += enforce_cap(&mut cls.features, &p, episode);
            }
        }
        update_absent(cls, &p);
        self.episodes += 1;
        if self.episodes.is_multiple_of(p.prune_period) {
            for c in self.classes.iter_mut() {
                report.pruned += prune(&mut c.features, &p, self.episodes);
                update_absent(c, &p);
            }
        }
        report
    }
}

/// The μ0 the learner scores a grasp by: μ0 = ∞, a non-finite value or a failed grasp count
/// as `poor`, larger values are capped at it.
fn effective_mu0(final_azimuth: Option<f64>, mu0: Option<f64>, poor: f64) -> f64 {
    match final_azimuth {
        Some(t) if t.is_finite() => mu0.filter(|m| m.is_finite()).unwrap_or(poor).clamp(0.0, poor),
        _ => poor,
    }
}

/// Recomputes [`ClassState::absent_mu0`]: an instance is covered when some feature that could
/// be chosen now (positive score, a component to predict from) responded above its α_f on it.
fn update_absent<F>(cls: &mut ClassState<F>, p: &LearnerParams) {
    let Some(first) = cls.instances.front().map(|i| i.seq) else {
        cls.absent_mu0 = (0.0, 0);
        return;
    };
    let mut covered = vec![false; cls.instances.len()];
    for f in cls.features.iter_mut() {
        let alpha = if p.class_by_quality {
            if f.quality_mu0.is_none() {
                continue;
            }
            f.quality.alpha
        } else {
            if f.score(p.ksd_confidence) <= 0.0 || f.offset(p.min_component_points).is_none() {
                continue;
            }
            f.threshold.alpha
        };
        // Only the occurrences above α are visited (a suffix of the feature's response order).
        f.for_each_seq_above(alpha, |seq| {
            if let Some(c) = seq.checked_sub(first).and_then(|k| covered.get_mut(k as usize)) {
                *c = true;
            }
        });
    }
    let (mut sum, mut n) = (0.0, 0u64);
    for (inst, c) in cls.instances.iter().zip(&covered) {
        if !c {
            sum += p.grasp_cost(effective_mu0(inst.final_azimuth, inst.mu0, p.mu0_poor));
            n += 1;
        }
    }
    cls.absent_mu0 = (if n > 0 { sum / n as f64 } else { 0.0 }, n);
}

/// What a feature is worth when the feature cap makes room: its KSD_f (how well it predicts
/// the hand angle, Algorithm 6.2 step 2b) or, with `class_by_quality`, the larger of that and
/// its quality threshold's KSD (how well it tells where its class does well, which the class
/// choice reads; such a feature can predict angles poorly and still decide the class).
fn worth<F>(f: &LearnedFeature<F>, p: &LearnerParams) -> f64 {
    if p.class_by_quality {
        f.threshold.ksd.max(f.quality.ksd)
    } else {
        f.threshold.ksd
    }
}

/// Weakest first: lower [`worth`], then fewer uses, then lower id (older).
fn weakness_order<F>(a: &LearnedFeature<F>, b: &LearnedFeature<F>, p: &LearnerParams) -> std::cmp::Ordering {
    worth(a, p).total_cmp(&worth(b, p)).then(a.times_chosen.cmp(&b.times_chosen)).then(a.id.cmp(&b.id))
}

/// Removes features until at most `feature_cap` remain (the feature cap's replacement rule).
/// A feature created in this episode is never removed. A quarter of the cap is kept for trial
/// features — younger than `prune_min_age`, still building a record: while more of them exist,
/// the weakest ([`weakness_order`]) young feature goes, otherwise the weakest established one
/// (the weakest young one when there is none). So the set keeps taking in new features at the
/// cap: each gets `prune_min_age` episodes to build a record, then competes by worth.
fn enforce_cap<F>(features: &mut Vec<LearnedFeature<F>>, p: &LearnerParams, episode: u64) -> usize {
    let mut removed = 0;
    let trial_slots = p.feature_cap / 4;
    while features.len() > p.feature_cap {
        let young = |f: &LearnedFeature<F>| episode - f.created < p.prune_min_age;
        let candidates = || features.iter().enumerate().filter(|(_, f)| f.created < episode);
        let n_young = candidates().filter(|(_, f)| young(f)).count();
        let n_old = candidates().count() - n_young;
        let from_young = n_young > trial_slots || n_old == 0;
        let victim = candidates()
            .filter(|(_, f)| young(f) == from_young)
            .min_by(|a, b| weakness_order(a.1, b.1, p))
            .map(|(i, _)| i);
        match victim {
            Some(i) => {
                features.remove(i);
                removed += 1;
            }
            None => break,
        }
    }
    removed
}

/// Pruning rule (every `prune_period` episodes): drop every feature at least `prune_min_age`
/// episodes old whose KSD_f is below `prune_min_ksd` (weak features are never chosen, Alg. 6.2
/// step 2b, so they only cost time); then bound the set to `feature_cap`, weakest first.
fn prune<F>(features: &mut Vec<LearnedFeature<F>>, p: &LearnerParams, now: u64) -> usize {
    let before = features.len();
    features.retain(|f| now.saturating_sub(f.created) < p.prune_min_age || f.threshold.ksd >= p.prune_min_ksd);
    before - features.len() + enforce_cap(features, p, now)
}
