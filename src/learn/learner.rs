//! The on-line visual learner (Piater Algorithm 6.2) over any [`FeatureSpace`].
//!
//! State: per finger class a feature set F_c, a capped instance list, and the running mean μ0
//! of the class's grasps (for exploration). Everything serialises, and the learner draws no
//! randomness of its own (all from the `PreshapeRng` passed in), so a restored learner makes
//! exactly the same decisions as the original. The class choice is [`super::class_choice`],
//! bounding and pruning the feature sets [`super::pruning`], recording a grasp and generating
//! features (steps 5 and 10) `growth.rs`.

use rand::RngExt;
use serde::{Deserialize, Serialize};

use super::class_choice::{
    choose, effective_mu0, lowest_expected, quality_score, rule_score, select, update_absent, Evidence,
};
use super::feature::LearnedFeature;
use super::neighbourhood::{nearest_by_other, neighbourhood_cost, Reading};
use super::params::{
    AbsentScore, AzimuthFold, ClassChoice, Generate, LearnerParams, QualityNeighbourhood, Unrecognised,
};
use super::pruning::{prune, Clock};
use super::space::{FeatureSpace, FingerClass};
use super::state::{ClassState, GraspRecord, LearnReport, Measurement, Recommendation};
use super::von_mises::folded_distance;
use crate::params::{ParamError, Validate};
use crate::rng::PreshapeRng;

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

/// What [`VisualLearner::recommend`] reads of one class in an image (steps 1–2).
struct ClassReading {
    /// Its features measured above their decision floors.
    meas: Vec<Measurement>,
    /// The ids of its features not measured (no floor, or at or below it).
    unmeasured: Vec<u64>,
    /// What its rule reads (the absent score still 0).
    evidence: Evidence,
    /// The quality-KSD lower bound of its deciding feature (−1 for none).
    strength: f64,
    /// Its readable features: id, decision floor, response clamped at the floor.
    readings: Vec<Reading>,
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

    /// The rotational symmetry n of a class's grasp the learner models (1 with
    /// `azimuth_fold = "full_circle"`; see [`LearnedFeature::fold`]).
    pub fn fold(&self, class: FingerClass) -> u32 {
        match self.params.azimuth_fold {
            AzimuthFold::HandSymmetry => class.fingers() as u32,
            AzimuthFold::FullCircle => 1,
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
    /// (Ê[cost | c, F_c silent]) and, with `absent_score = "by_other_class"`, on which the
    /// other class's features were as `other_recognised` says when the grasp was chosen
    /// (Ê[cost | c, F_c silent, F_c' speaks or not]; [`super::AbsentScore`]). With
    /// `absent_prior_grasps` = k > 0 that split's mean is shrunk toward the pool's (the grasps
    /// on which F_c was silent) by k pseudo-grasps, so that a split of a few grasps does not
    /// decide (an experiment, docs/learner.md step 4); with k = 0 an empty split falls back to
    /// the pool. The pool is the class mean while every listed grasp had a feature of F_c (0
    /// before any grasp: optimistic, so an untried class is tried). `"nearest_by_other"` is computed in `recommend` (it needs the image's
    /// readings) and falls back to this with the `"own_features"` rule.
    pub fn absent_score(&self, class: FingerClass, other_recognised: bool) -> f64 {
        let s = &self.classes[class.index()];
        let pool = match s.absent_mu0 {
            (m, n) if n > 0 => m,
            _ if s.grasps == 0 => 0.0,
            _ => s.cost_sum / s.grasps as f64,
        };
        if self.params.absent_score != AbsentScore::ByOtherClass {
            return pool;
        }
        // The split's mean, shrunk toward the pool's by k = `absent_prior_grasps` pseudo-grasps
        // (k = 0: the split's own mean, or the pool's while the split is empty).
        let (m, n) = s.absent_by_other[other_recognised as usize];
        match self.params.absent_prior_grasps {
            0 if n == 0 => pool,
            0 => m,
            k => (m * n as f64 + k as f64 * pool) / (n as f64 + k as f64),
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
    /// Class scores follow `class_choice` (`class_choice::rule_score`): by default a class
    /// scores the lowest local poor-rate estimate among its features whose *quality* threshold
    /// the image passes (once frozen read among the occurrences above the threshold,
    /// [`super::QualityPool`]), ties going to the more characteristic feature; the dissertation's
    /// Ê(μ0(f*_c)) is `expected_mu0_of_best`. A class with nothing to read is scored by its
    /// listed grasps on which none of its features was present either and the other class's
    /// features spoke, or not, as they do in this image ([`VisualLearner::absent_score`], 0
    /// before any grasp), so an untried class is tried blind and a class is judged on images
    /// like this one. Exact ties are
    /// broken by a coin from `rng` (`class_choice::choose`). In addition, while learning is
    /// not frozen, the other class is taken with the decaying probability ε (`explore_*`), so a
    /// class that looks worse keeps a trickle of grasps that can prove it wrong. Two uniforms
    /// are always drawn, so the stream stays aligned.
    pub fn recommend<S>(&self, space: &S, image: &S::Image, rng: &mut PreshapeRng) -> Recommendation
    where
        S: FeatureSpace<Feature = F>,
    {
        let p = &self.params;
        let mut measurements: [Vec<Measurement>; 2] = [Vec::new(), Vec::new()];
        let mut unmeasured: [Vec<u64>; 2] = [Vec::new(), Vec::new()];
        let mut evidence = [Evidence::default(); 2];
        // Tie-break between equal scores: the quality-KSD lower bound of the deciding feature
        // (−1 for a class scored without one).
        let mut strength = [-1.0; 2];
        let mut readings: [Vec<Reading>; 2] = [Vec::new(), Vec::new()];
        for c in FingerClass::ALL {
            let ci = c.index();
            let r = self.read_class(space, image, c);
            (measurements[ci], unmeasured[ci], evidence[ci], strength[ci], readings[ci]) =
                (r.meas, r.unmeasured, r.evidence, r.strength, r.readings);
        }
        // A class with nothing to read is judged by its grasps of images like this one: where
        // the other class's features spoke, or did not, as they do here.
        let recognised = evidence.map(|e| e.recognised(p.class_choice));
        let mut scores = [0.0; 2];
        for c in FingerClass::ALL {
            let ci = c.index();
            evidence[ci].absent = match p.absent_score {
                AbsentScore::NearestByOther => nearest_by_other(&self.classes[ci], &readings[1 - ci], p),
                _ => None,
            }
            .unwrap_or_else(|| self.absent_score(c, recognised[1 - ci]));
            scores[ci] = rule_score(p.class_choice, &evidence[ci], p.mu0_poor);
        }
        let coin: bool = rng.random();
        let u: f64 = rng.random();
        // An image on which neither class's rule reads a feature of its own is unrecognised.
        let unrecognised = !recognised[0] && !recognised[1];
        let coin_decides = unrecognised && p.unrecognised == Unrecognised::Coin && !self.frozen;
        let mut class = choose(scores, strength, coin, coin_decides);
        let explored = !self.frozen && u < p.explore_probability(self.episodes);
        if explored {
            class = FingerClass::ALL[1 - class.index()];
        }
        let ci = class.index();
        let feats = &self.classes[ci].features;
        measurements[ci] = self.complete(space, image, feats, &measurements[ci], &unmeasured[ci]);
        unmeasured[ci].clear();
        let pick = select(feats, &measurements[ci], p);
        Recommendation {
            class,
            azimuth: pick.map(|p| p.1),
            feature: pick.map(|p| feats[p.0].id),
            scores,
            recognised,
            measurements,
            unmeasured,
            explored,
            // Stored with the grasp only for the rule that reads them again.
            readings: if p.absent_score == AbsentScore::NearestByOther {
                readings.map(|r| r.into_iter().map(|r| (r.id, r.value)).collect())
            } else {
                Default::default()
            },
        }
    }

    /// Steps 1–2 for one class: its features measured above their decision floors (the
    /// measurements, and the ids left unmeasured), what its rule reads ([`Evidence`], the
    /// absent score still 0) and the quality-KSD lower bound of its deciding feature (−1 for
    /// none). With `quality_neighbourhood = "all_features"` the quality estimate is that of the
    /// grasps nearest the image in every readable feature ([`neighbourhood_cost`]); which
    /// features are present and which decides the tie-break stay the per-feature rule's.
    fn read_class<S>(&self, space: &S, image: &S::Image, c: FingerClass) -> ClassReading
    where
        S: FeatureSpace<Feature = F>,
    {
        let p = &self.params;
        let cls = &self.classes[c.index()];
        let feats = &cls.features;
        let mut meas = Vec::with_capacity(feats.len());
        let mut unmeasured = Vec::new();
        let mut readings = Vec::new();
        for f in feats {
            // Only what a response above the feature's decision floor can change is read.
            let Some(floor) = self.decision_floor(f) else {
                unmeasured.push(f.id);
                continue;
            };
            let m = measure(space, f, image, floor, p.min_component_points);
            let value = m.map_or(floor, |m| m.response.max(floor));
            readings.push(Reading { id: f.id, floor, value });
            match m {
                Some(m) => meas.push(m),
                None => unmeasured.push(f.id),
            }
        }
        let pick = select(feats, &meas, p);
        let reading = p.quality_pool.reading(self.frozen);
        let mut quality = if p.class_choice.by_quality() { quality_score(feats, &meas, p, reading) } else { None };
        if let (Some(q), QualityNeighbourhood::AllFeatures) = (quality.as_mut(), p.quality_neighbourhood) {
            q.0 = neighbourhood_cost(cls, &readings, p).unwrap_or(q.0);
        }
        let evidence = Evidence {
            quality: quality.map(|q| q.0),
            best_expected: pick.map(|(i, _)| feats[i].expected_mu0),
            lowest_expected: match (p.class_choice, pick) {
                (ClassChoice::LowestExpectedMu0, Some(_)) => lowest_expected(feats, &meas, p),
                _ => None,
            },
            absent: 0.0,
        };
        ClassReading { meas, unmeasured, evidence, strength: quality.map_or(-1.0, |q| q.1), readings }
    }

    /// The response above which a measurement of `f` can change a recommendation, None when
    /// none can: α_f while `f` can be usable (positive score and a component to predict from,
    /// [`select`]), the quality threshold's α while `f` has a quality mean (`quality_score`),
    /// the lower of the two when both hold. Below it a measurement is read by neither.
    fn decision_floor(&self, f: &LearnedFeature<F>) -> Option<f64> {
        let p = &self.params;
        let usable = (f.score(p.ksd_confidence) > 0.0 && f.offset(p.min_component_points).is_some())
            .then_some(f.threshold.alpha);
        let quality = (p.class_choice.by_quality() && f.quality_mu0.is_some()).then_some(f.quality.alpha);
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
        // The executed class's measurements, completed if the recommendation left some out
        // (when the executed class is not the recommended one).
        let meas = self.complete(space, image, &self.classes[ci].features, &rec.measurements[ci], &rec.unmeasured[ci]);
        let seq = self.append(rec, grasp, &meas, theta_h, mu0);
        // Step 6: was the executed recommendation right? Wrong = the azimuth erred by ≥ t_Δθ, or
        // the grasp was poor (see `correct_when`: the class did not suit this object).
        let fold = self.fold(grasp.class);
        let err = |h: f64| theta_h.map_or(std::f64::consts::PI, |t| folded_distance(t, h, fold));
        let poor = p.is_poor(mu0);
        report.error = err(grasp.azimuth);
        if report.error >= t || poor {
            // Step 7: refit every feature of the class (Algorithm 6.1).
            let cls = &mut self.classes[ci];
            for f in cls.features.iter_mut() {
                f.refit(t, &p, rng);
            }
            report.refitted = true;
            // Step 8: predict again with c fixed (a poor grasp stays wrong whatever the angle).
            let again = select(&cls.features, &meas, &p);
            report.repredicted_error = again.map(|(_, h)| err(h));
            let still_wrong = poor || report.repredicted_error.is_none_or(|e| e >= t);
            // Steps 9–10: still wrong → a sampled and an expanded feature (after a poor grasp
            // only with `generate = "always"`).
            if still_wrong && (!poor || p.generate == Generate::Always) {
                self.generate(space, image, grasp.class, (seq, theta_h, mu0), rng, &mut report);
            }
        }
        update_absent(&mut self.classes[ci], &p);
        self.episodes += 1;
        if self.episodes.is_multiple_of(p.prune_period) {
            for c in self.classes.iter_mut() {
                report.pruned += prune(&mut c.features, &p, Clock { episode: self.episodes, class_grasps: c.next_seq });
                update_absent(c, &p);
            }
        }
        report
    }
}
