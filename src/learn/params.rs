//! Online learner parameters (`[learner]` in a scene).

use serde::{Deserialize, Serialize};

pub use super::modes::{
    AbsentScore, AngleLabel, AzimuthFold, ClassChoice, CorrectWhen, ExpectedMu0, FeatureAge, Generate,
    QualityNeighbourhood, QualityPool, QualityReading, Unrecognised,
};
use crate::params::{check_int_range, check_range, ParamError, Validate};

/// Online learner settings (docs/algorithms.md §7 defaults).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LearnerParams {
    /// Initial correctness threshold t_Δθ (degrees).
    pub t_delta_theta_start_deg: f64,
    /// Asymptotic t_Δθ (degrees).
    pub t_delta_theta_end_deg: f64,
    /// Time constant of the t_Δθ decay in learning episodes:
    /// t(n) = end + (start − end) · exp(−n / tau).
    pub t_delta_theta_tau: f64,
    /// Largest number of von Mises components K_max.
    pub k_max: usize,
    /// EM restarts per K ≥ 2.
    pub restarts: usize,
    /// Cap on κ for degenerate data.
    pub kappa_max: f64,
    /// A component must model at least this many points to give a prediction (Alg. 6.2 step 3).
    pub min_component_points: f64,
    /// Features are ranked by KSD_f − c·√((n₁+n₂)/(n₁n₂)); this is c (0 = the plain KSD).
    pub ksd_confidence: f64,
    /// Instances kept per finger class (oldest dropped).
    pub instance_cap: usize,
    /// Occurrences kept per feature (its latest ones; the oldest is dropped when a new one
    /// would exceed the cap). Bounds the cost of every pass over a feature's record — the
    /// refit of Algorithm 6.1, the class choice's neighbour estimate, the checkpoint — at
    /// `feature_cap` × `occurrence_cap` per class. A feature's statistics then describe its
    /// recent record; the predictions recorded in older occurrences were made by older
    /// models anyway.
    pub occurrence_cap: usize,
    /// Features kept per finger class (hard bound). Beyond it a feature goes: the weakest of
    /// those younger than `prune_min_age` while they fill more than a quarter of the cap (trial
    /// slots), else the weakest older one; weakest = lowest max(KSD_f, quality KSD), then fewest
    /// uses, then lowest id (see `enforce_cap` in `learner.rs`). Measuring the features in each
    /// image (Algorithm 6.2 step 1) is most of the learner's per-episode cost, so this (with
    /// `vision.max_primitives`) bounds it.
    pub feature_cap: usize,
    /// Pruning runs every this many learning episodes.
    pub prune_period: u64,
    /// Features younger than this (episodes, or their class's grasps: [`FeatureAge`]) are never
    /// pruned for weakness.
    pub prune_min_age: u64,
    /// How `prune_min_age` is counted (see [`FeatureAge`]).
    pub feature_age: FeatureAge,
    /// Features older than `prune_min_age` with KSD below this are pruned.
    pub prune_min_ksd: f64,
    /// μ0 used for a grasp without force closure (μ0 = ∞) and for failed grasps, in Eq. 6.8
    /// and in the class exploration score; larger measured μ0 are capped at it.
    pub mu0_poor: f64,
    /// A grasp is good when μ0 is below this, poor otherwise (at most `mu0_poor`): the quality
    /// labels of the quality thresholds, the poor rate of `local_poor_rate`, and, with
    /// `correct_when = "angle_and_quality"`, part of what makes a recommendation correct.
    pub mu0_good: f64,
    /// What makes a recommendation correct (see [`CorrectWhen`]).
    pub correct_when: CorrectWhen,
    /// Which predictions a final azimuth is compared with when labelling (see [`AngleLabel`]).
    pub angle_label: AngleLabel,
    /// The class-choice rule (see [`ClassChoice`]).
    pub class_choice: ClassChoice,
    /// How Ê(μ0) is estimated (see [`ExpectedMu0`]; read by the Ê-based class choices only).
    pub expected_mu0: ExpectedMu0,
    /// When a still-wrong grasp adds features (see [`Generate`]).
    pub generate: Generate,
    /// Which hand azimuths offsets are modelled over (see [`AzimuthFold`] and
    /// [`super::LearnedFeature::fold`]).
    pub azimuth_fold: AzimuthFold,
    /// The class of an image no usable feature recognises (see [`Unrecognised`]).
    pub unrecognised: Unrecognised,
    /// What a class none of whose features speaks is scored by (see [`AbsentScore`]).
    pub absent_score: AbsentScore,
    /// Grasps (nearest in response) averaged for the local quality estimate of the
    /// quality-based class choices.
    pub quality_neighbours: usize,
    /// Which grasps that estimate looks among (see [`QualityNeighbourhood`]).
    pub quality_neighbourhood: QualityNeighbourhood,
    /// Which of a feature's occurrences its per-feature estimate reads (see [`QualityPool`]).
    pub quality_pool: QualityPool,
    /// Pseudo-grasps by which `absent_score = "by_other_class"` shrinks each split's mean
    /// toward its pool's (0: the split's own mean whenever it has a grasp; an experiment,
    /// docs/learner.md step 4).
    pub absent_prior_grasps: usize,
    /// Probability of trying the other finger class at episode 0 (ε-exploration, decays).
    pub explore_start: f64,
    /// Asymptotic exploration probability.
    pub explore_end: f64,
    /// Time constant of the exploration decay (learning episodes).
    pub explore_tau: f64,
    /// A warm-started refit does full model selection again once N_f grows by this factor.
    pub reselect_growth: f64,
    /// Half width (degrees) of the arc the cheap mode model of a not-yet-usable feature averages.
    pub mode_half_window_deg: f64,
    /// EM iterations of a warm-started refit (EM resumes from the last fit at every refit, so
    /// its iterations are spread over successive updates).
    pub warm_iterations: usize,
    /// Below this N_f every refit does full model selection.
    pub reselect_below: usize,
}

impl Default for LearnerParams {
    fn default() -> Self {
        Self {
            t_delta_theta_start_deg: 20.0,
            t_delta_theta_end_deg: 10.0,
            t_delta_theta_tau: 300.0,
            k_max: 6,
            restarts: 3,
            kappa_max: 1000.0,
            min_component_points: 3.0,
            ksd_confidence: 1.36,
            instance_cap: 1000,
            occurrence_cap: 400,
            feature_cap: 24,
            prune_period: 25,
            prune_min_age: 60,
            feature_age: FeatureAge::Episodes,
            prune_min_ksd: 0.2,
            mu0_poor: 1.0,
            mu0_good: 0.35,
            correct_when: CorrectWhen::AngleAndQuality,
            angle_label: AngleLabel::AnyMode,
            class_choice: ClassChoice::LocalPoorRate,
            expected_mu0: ExpectedMu0::InstanceMean,
            generate: Generate::UnlessPoor,
            azimuth_fold: AzimuthFold::HandSymmetry,
            unrecognised: Unrecognised::ByScore,
            absent_score: AbsentScore::ByOtherClass,
            quality_neighbours: 15,
            quality_neighbourhood: QualityNeighbourhood::PerFeature,
            quality_pool: QualityPool::AboveThresholdAtTest,
            absent_prior_grasps: 0,
            explore_start: 0.3,
            explore_end: 0.02,
            explore_tau: 300.0,
            reselect_growth: 1.25,
            reselect_below: 60,
            warm_iterations: 5,
            mode_half_window_deg: 20.0,
        }
    }
}

impl LearnerParams {
    /// The dissertation's rules wherever the learner has an alternative (Algorithm 6.2 as
    /// written: Ê(μ0(f*_c)) by Eq. 6.8, full-circle offsets, labels by the recorded prediction's
    /// angle alone, features after every still-wrong grasp, the plain KSD, no ε-exploration);
    /// `quality_pool = "all_occurrences"`, since Ê(μ0) reads no quality estimate; every other
    /// key at its default. `scenes/dissertation_literal.toml` states the same.
    pub fn dissertation_literal() -> Self {
        Self {
            class_choice: ClassChoice::ExpectedMu0OfBest,
            expected_mu0: ExpectedMu0::ErrorWeighted,
            quality_pool: QualityPool::AllOccurrences,
            azimuth_fold: AzimuthFold::FullCircle,
            angle_label: AngleLabel::RecordedPrediction,
            correct_when: CorrectWhen::Angle,
            generate: Generate::Always,
            unrecognised: Unrecognised::ByScore,
            ksd_confidence: 0.0,
            explore_start: 0.0,
            explore_end: 0.0,
            ..Self::default()
        }
    }

    /// Rejects combinations in which a rule has no effect.
    fn check_modes(&self) -> Result<(), ParamError> {
        if self.expected_mu0 == ExpectedMu0::ErrorWeighted && !self.class_choice.by_expected() {
            return Err(ParamError::new(
                "expected_mu0",
                "\"error_weighted\" has no effect unless class_choice is \"lowest_expected_mu0\" or \"expected_mu0_of_best\"",
            ));
        }
        if self.quality_neighbourhood == QualityNeighbourhood::AllFeatures && !self.class_choice.by_quality() {
            return Err(ParamError::new(
                "quality_neighbourhood",
                "\"all_features\" has no effect unless class_choice is \"local_poor_rate\" or \"local_mean_mu0\"",
            ));
        }
        // Any pool but all occurrences changes only the per-feature quality estimate, so it
        // needs a class choice that reads that estimate; the default pool is one of them, so
        // those rules ask for `all_occurrences` (as `correct_when = "angle"` asks for
        // `generate = "always"`).
        if self.quality_pool != QualityPool::AllOccurrences && !self.class_choice.by_quality() {
            return Err(ParamError::new(
                "quality_pool",
                "has no effect unless class_choice is \"local_poor_rate\" or \"local_mean_mu0\": set quality_pool = \"all_occurrences\"",
            ));
        }
        if self.quality_pool != QualityPool::AllOccurrences
            && self.quality_neighbourhood == QualityNeighbourhood::AllFeatures
        {
            return Err(ParamError::new(
                "quality_pool",
                "has no effect on the estimate with quality_neighbourhood = \"all_features\", which reads every feature's grasps instead: set quality_pool = \"all_occurrences\"",
            ));
        }
        if self.absent_prior_grasps > 0 && self.absent_score != AbsentScore::ByOtherClass {
            return Err(ParamError::new(
                "absent_prior_grasps",
                "has no effect unless absent_score is \"by_other_class\" (the only rule with splits to shrink)",
            ));
        }
        if self.correct_when == CorrectWhen::Angle && self.generate == Generate::UnlessPoor {
            return Err(ParamError::new(
                "generate",
                "\"unless_poor\" has no effect with correct_when = \"angle\" (no grasp is poor then): set generate = \"always\"",
            ));
        }
        Ok(())
    }

    /// The cost the class choice minimises for a grasp of effective μ0 `mu0`: poor (1) or good
    /// (0) for [`ClassChoice::LocalPoorRate`], μ0 itself for the other rules.
    pub fn grasp_cost(&self, mu0: f64) -> f64 {
        if self.class_choice == ClassChoice::LocalPoorRate {
            (mu0 >= self.mu0_good) as u8 as f64
        } else {
            mu0
        }
    }

    /// Whether a grasp of effective μ0 `mu0` is poor, which makes it a wrong recommendation
    /// (never with `correct_when = "angle"`).
    pub fn is_poor(&self, mu0: f64) -> bool {
        self.correct_when == CorrectWhen::AngleAndQuality && mu0 >= self.mu0_good
    }

    /// ε, the probability of exploring the other finger class after `episodes` episodes.
    pub fn explore_probability(&self, episodes: u64) -> f64 {
        self.explore_end + (self.explore_start - self.explore_end) * (-(episodes as f64) / self.explore_tau).exp()
    }

    /// t_Δθ (radians) after `episodes` learning episodes.
    pub fn t_delta_theta(&self, episodes: u64) -> f64 {
        let (s, e) = (self.t_delta_theta_start_deg, self.t_delta_theta_end_deg);
        (e + (s - e) * (-(episodes as f64) / self.t_delta_theta_tau).exp()).to_radians()
    }
}

impl Validate for LearnerParams {
    /// Checks every range; keys are relative to `learner`.
    fn validate(&self) -> Result<(), ParamError> {
        check_range("t_delta_theta_start_deg", self.t_delta_theta_start_deg, 0.1, 180.0)?;
        check_range("t_delta_theta_end_deg", self.t_delta_theta_end_deg, 0.1, self.t_delta_theta_start_deg)?;
        check_range("t_delta_theta_tau", self.t_delta_theta_tau, 1e-3, 1e7)?;
        check_int_range("k_max", self.k_max as u64, 1, 20)?;
        check_int_range("restarts", self.restarts as u64, 1, 100)?;
        check_range("kappa_max", self.kappa_max, 1.0, 1e5)?;
        check_range("min_component_points", self.min_component_points, 0.0, 1e4)?;
        check_range("ksd_confidence", self.ksd_confidence, 0.0, 10.0)?;
        check_int_range("instance_cap", self.instance_cap as u64, 10, 1_000_000)?;
        check_int_range("occurrence_cap", self.occurrence_cap as u64, 10, 1_000_000)?;
        check_int_range("feature_cap", self.feature_cap as u64, 2, 100_000)?;
        check_int_range("prune_period", self.prune_period, 1, 1_000_000_000)?;
        check_int_range("prune_min_age", self.prune_min_age, 0, 1_000_000_000)?;
        check_range("prune_min_ksd", self.prune_min_ksd, 0.0, 1.0)?;
        // μ0 is a friction coefficient: values beyond 100 mean nothing physically.
        check_range("mu0_poor", self.mu0_poor, 0.0, 100.0)?;
        // A threshold above mu0_poor would call every grasp good (μ0 is capped at mu0_poor) and
        // silently switch the quality rules off; the angle-only label is `correct_when`.
        check_range("mu0_good", self.mu0_good, 0.0, self.mu0_poor).map_err(|e| {
            ParamError::new(e.key, format!("{} (for labels by angle alone, set correct_when = \"angle\")", e.problem))
        })?;
        self.check_modes()?;
        check_int_range("quality_neighbours", self.quality_neighbours as u64, 1, 1_000_000)?;
        check_int_range("absent_prior_grasps", self.absent_prior_grasps as u64, 0, 1_000_000)?;
        check_range("explore_start", self.explore_start, 0.0, 1.0)?;
        check_range("explore_end", self.explore_end, 0.0, self.explore_start)?;
        check_range("explore_tau", self.explore_tau, 1e-3, 1e7)?;
        check_range("reselect_growth", self.reselect_growth, 1.0, 100.0)?;
        check_range("mode_half_window_deg", self.mode_half_window_deg, 1.0, 180.0)?;
        check_int_range("warm_iterations", self.warm_iterations as u64, 1, 10_000)?;
        check_int_range("reselect_below", self.reselect_below as u64, 0, 1_000_000)?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_schedule_shrinks() {
        let p = LearnerParams::default();
        p.validate().unwrap();
        assert!((p.t_delta_theta(0) - 20f64.to_radians()).abs() < 1e-12);
        assert!(p.t_delta_theta(10_000) < 10.01f64.to_radians());
        let bad = LearnerParams { t_delta_theta_end_deg: 30.0, ..p.clone() };
        assert_eq!(bad.validate().unwrap_err().key, "t_delta_theta_end_deg");
        let bad = LearnerParams { k_max: 0, ..p.clone() };
        assert_eq!(bad.validate().unwrap_err().key, "k_max");
        let bad = LearnerParams { mu0_poor: 1e308, ..p.clone() };
        assert_eq!(bad.validate().unwrap_err().key, "mu0_poor");
        let bad = LearnerParams { occurrence_cap: 5, ..p.clone() };
        assert_eq!(bad.validate().unwrap_err().key, "occurrence_cap");
        let bad = LearnerParams { reselect_below: usize::MAX, ..p.clone() };
        assert_eq!(bad.validate().unwrap_err().key, "reselect_below");
        let bad = LearnerParams { mu0_good: 2.0, ..p.clone() };
        assert!(bad.validate().unwrap_err().problem.contains("correct_when"));
        let bad = LearnerParams { expected_mu0: ExpectedMu0::ErrorWeighted, ..p.clone() };
        assert_eq!(bad.validate().unwrap_err().key, "expected_mu0");
        let bad = LearnerParams {
            quality_neighbourhood: QualityNeighbourhood::AllFeatures,
            class_choice: ClassChoice::ExpectedMu0OfBest,
            ..p.clone()
        };
        assert_eq!(bad.validate().unwrap_err().key, "quality_neighbourhood");
        for pool in [QualityPool::AboveThreshold, QualityPool::AboveThresholdAtTest] {
            let bad = LearnerParams { quality_pool: pool, class_choice: ClassChoice::LowestExpectedMu0, ..p.clone() };
            let err = bad.validate().unwrap_err();
            assert_eq!(err.key, "quality_pool");
            assert!(err.problem.contains("set quality_pool = \"all_occurrences\""), "{}", err.problem);
            let bad = LearnerParams {
                quality_pool: pool,
                quality_neighbourhood: QualityNeighbourhood::AllFeatures,
                ..p.clone()
            };
            assert_eq!(bad.validate().unwrap_err().key, "quality_pool");
        }
        // An Ê(μ0) class choice, or the all-features estimate, with the pool they read.
        for ok in [
            LearnerParams {
                quality_pool: QualityPool::AllOccurrences,
                class_choice: ClassChoice::LowestExpectedMu0,
                ..p.clone()
            },
            LearnerParams {
                quality_pool: QualityPool::AllOccurrences,
                quality_neighbourhood: QualityNeighbourhood::AllFeatures,
                ..p.clone()
            },
        ] {
            ok.validate().unwrap();
        }
        let bad = LearnerParams { correct_when: CorrectWhen::Angle, ..p.clone() };
        assert_eq!(bad.validate().unwrap_err().key, "generate");
        let ok = LearnerParams { correct_when: CorrectWhen::Angle, generate: Generate::Always, ..p };
        ok.validate().unwrap();
        LearnerParams::dissertation_literal().validate().unwrap();
        assert!(!ok.is_poor(1.0));
    }
}
