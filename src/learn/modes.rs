//! The learner's rules that have alternatives, each an enum naming the rule (`[learner]` keys
//! `class_choice`, `expected_mu0`, `azimuth_fold`, `angle_label`, `correct_when`, `generate`,
//! `unrecognised`, `absent_score`, `quality_neighbourhood`, `feature_age`, `quality_pool`). The first variant of each is the default; the dissertation's rule is named
//! in each doc comment, and `scenes/dissertation_literal.toml` selects all of them.
//!
//! These replace eight booleans whose effects depended on one another; the old keys are
//! rejected with the new key to use ([`replaced_key`]).

use serde::{Deserialize, Serialize};

/// How the finger class is chosen from the class scores (Algorithm 6.2 step 2c and beyond).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ClassChoice {
    /// A class scores the lowest local rate of poor grasps (μ0 ≥ `mu0_good`) among its
    /// features whose *quality* threshold the image passes (the default): it asks only whether
    /// the class suits the object, not how well the angle was aimed.
    #[default]
    LocalPoorRate,
    /// As [`ClassChoice::LocalPoorRate`], scoring the local mean μ0 instead of the poor rate.
    LocalMeanMu0,
    /// A class scores the lowest Ê(μ0) among its usable features present in the image.
    LowestExpectedMu0,
    /// A class scores Ê(μ0(f*_c)) of its argmax-KSD feature: the dissertation's rule.
    ExpectedMu0OfBest,
}

impl ClassChoice {
    /// Whether the rule reads the features' quality thresholds (then the learner fits them).
    pub fn by_quality(self) -> bool {
        matches!(self, Self::LocalPoorRate | Self::LocalMeanMu0)
    }

    /// Whether the rule reads Ê(μ0) (then [`ExpectedMu0`] matters).
    pub fn by_expected(self) -> bool {
        !self.by_quality()
    }
}

/// How a feature's Ê(μ0) is estimated (read by the Ê-based class choices only).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ExpectedMu0 {
    /// The plain mean μ0 over the instances the feature is present in (the default; see
    /// `learn::expected` for why).
    #[default]
    InstanceMean,
    /// Weighted by the error density, Eq. 6.8 (the dissertation).
    ErrorWeighted,
}

/// Which hand azimuths a feature's offsets are modelled over.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AzimuthFold {
    /// Modulo the grasp's rotational symmetry: π for two fingers, 2π/3 for three (the default).
    #[default]
    HandSymmetry,
    /// The full circle (the dissertation).
    FullCircle,
}

/// Which predictions an occurrence's final azimuth is compared with when it is labelled
/// (Algorithm 6.1 step 1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AngleLabel {
    /// The recorded prediction or any concentrated mode of the feature's current mixture (the
    /// default): an object symmetry gives a feature several valid offsets.
    #[default]
    AnyMode,
    /// The recorded prediction only (the dissertation).
    RecordedPrediction,
}

/// What makes a grasp a correct recommendation (KSD labels of Algorithm 6.1 step 1 and the
/// error test of Algorithm 6.2 step 6).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CorrectWhen {
    /// The angle erred by less than t_Δθ *and* μ0 < `mu0_good` (the default): on-line, a
    /// class's instance list also holds the objects it does not suit.
    #[default]
    AngleAndQuality,
    /// The angle erred by less than t_Δθ (the dissertation, which trained each class off-line
    /// on the objects it suits). No grasp is then poor.
    Angle,
}

/// When a still-wrong grasp adds features to its class (Algorithm 6.2 step 10).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Generate {
    /// Unless the grasp was poor (the default): features sampled from an image on which the
    /// class did poorly describe objects it does not suit.
    #[default]
    UnlessPoor,
    /// After every still-wrong grasp (the dissertation).
    Always,
}

/// How the class of an image is chosen when neither class's rule reads a feature of its own
/// there (no quality feature above its threshold for the quality rules, no usable feature
/// for the Ê rules).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Unrecognised {
    /// By the class scores, as any image (the default).
    #[default]
    ByScore,
    /// By a fair coin while learning (both classes keep being sampled where the features say
    /// nothing).
    Coin,
}

/// What a class none of whose features speaks in an image is scored by (its *absent score*, a
/// rule of this implementation: the dissertation does not say how such a class is scored).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AbsentScore {
    /// The mean cost of its listed grasps on which its features were silent too *and* the
    /// other class was in the state it is in now: its features spoke when that grasp was
    /// chosen, or not (the default). The images one class does not recognise are a
    /// population of their own (on the novel scene, those no two-finger feature recognises
    /// are mostly triangles), and the class must be judged on that population, not on its
    /// grasps of every object: a three-finger class whose explored grasps of cubes were poor
    /// would otherwise lose the triangles the two-finger class cannot handle.
    #[default]
    ByOtherClass,
    /// The mean cost of its listed grasps on which its features were silent, whatever the
    /// other class saw.
    OwnFeatures,
    /// The mean cost of the `quality_neighbours` grasps among those on which its features
    /// were silent whose images were nearest this one *as the other class's readable
    /// features saw them* (`learn::neighbourhood::nearest_by_other`): `by_other_class` with
    /// the one bit "the other class recognised it" replaced by the other class's readings.
    /// Where the other class reads nothing now, or no silent grasp shares half its readings,
    /// the `own_features` score. An experiment, not the default: better on the synthetic
    /// world of `tests/learn_synthetic.rs`, level or worse on `scenes/novel.toml` (README,
    /// "Novel objects").
    NearestByOther,
}

/// Which grasps a quality rule's local estimate averages (`class_choice` = `local_poor_rate`
/// or `local_mean_mu0`; a rule of this implementation, as those class choices are).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum QualityNeighbourhood {
    /// Each quality feature present on its own, by the occurrences nearest in its response,
    /// the lowest estimate winning (the default).
    #[default]
    PerFeature,
    /// The class's grasps nearest the image in the responses of all its features the rule
    /// reads at once (`learn::neighbourhood`): a feature that fires alike on two kinds of
    /// object no longer mixes their grasps when another feature tells them apart. An
    /// experiment, not the default: on `scenes/novel.toml` it did not beat the per-feature
    /// estimate over five seeds, and on the synthetic world of `tests/learn_synthetic.rs`
    /// its distance, which weighs every readable feature alike, is swamped by features that
    /// respond to clutter (README, "Novel objects").
    AllFeatures,
}

/// Which of a quality feature's occurrences its local estimate reads (`class_choice` =
/// `local_poor_rate` or `local_mean_mu0`; a rule of this implementation, as those are).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum QualityPool {
    /// All occurrences while learning, only those above α once the learner is frozen (a test
    /// phase; the default), equal estimates then going to the feature with the larger product
    /// of its quality-KSD bound and the image's margin (r − α)/(1 − α): learning, and with it
    /// what is learned, is the same as with `all_occurrences`. Read among the images it
    /// passed, most features estimate a poor rate of exactly 0, so the classes tie on about a
    /// sixth of the test objects; the bound alone hands them to young features with clean
    /// records even where they barely fire, the margin alone to features that fire clearly on
    /// everything (docs/learner.md, "Read that way at test only"). Over novel seeds 1–8 `cued`
    /// averages 0.902 against 0.878 with `all_occurrences`; piater2001, the default scene and
    /// the light shifts stay level (README, "Novel objects").
    #[default]
    AboveThresholdAtTest,
    /// The `quality_neighbours` occurrences nearest in response wherever they lie, in learning
    /// and test alike (the earlier default). A feature with only a few
    /// occurrences above α then reads an image it passes partly by the grasps below α it was
    /// cut to reject: on `scenes/novel.toml` seed 2 three-finger features that passed 6 of 6
    /// triangles, every one a good grasp, read 0.40–0.43 on test triangles (docs/learner.md,
    /// "Which occurrences"). The class choices by Ê(μ0) read no quality estimate, so they take
    /// this value.
    AllOccurrences,
    /// Only the occurrences above the feature's quality threshold α, in learning and test
    /// alike: the estimate answers "how did this class do on images this feature passed", the
    /// question the threshold was cut for. A feature with fewer than `quality_neighbours`
    /// occurrences above α is read by those alone, not filled up with grasps it rejected. An
    /// experiment: it changes which grasps the learner makes, and piater2001 seed 3 fell to
    /// `cued` 0.740.
    AboveThreshold,
}

/// How a quality feature is read in one phase ([`QualityPool::reading`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct QualityReading {
    /// Only the occurrences above the feature's α.
    pub above_alpha: bool,
    /// Equal estimates go to the larger product of the quality-KSD bound and the image's
    /// margin (r − α)/(1 − α) (how characteristic the feature is, times how clearly the image
    /// passes it), instead of to the larger bound alone.
    pub margin_weighted: bool,
}

impl QualityPool {
    /// How a learner that is `frozen` (or not) reads its quality features.
    pub fn reading(self, frozen: bool) -> QualityReading {
        match self {
            QualityPool::AllOccurrences => QualityReading::default(),
            QualityPool::AboveThreshold => QualityReading { above_alpha: true, margin_weighted: false },
            QualityPool::AboveThresholdAtTest => QualityReading { above_alpha: frozen, margin_weighted: frozen },
        }
    }
}

/// How a feature's age is counted where the feature cap and pruning spare the young
/// (`learn::pruning`; `prune_min_age` is in these units).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FeatureAge {
    /// Learning episodes since the feature was made (the default).
    #[default]
    Episodes,
    /// Grasps of the feature's own class since it was made: a feature builds its record only
    /// from those grasps, so in a class that gets a quarter of the grasps a feature 60 episodes
    /// old has about 15 occurrences. An experiment, not the default: over novel seeds 1–8 it
    /// raised `cued` on average (0.902 against 0.878) but cost piater2001 seed 3 (0.915 against
    /// 0.970), the kept features firing where their class is poor (docs/learner.md, "Counting
    /// a feature's age").
    ClassGrasps,
}

/// The key that replaced an old `[learner]` key, with how to translate it; `None` for a key
/// that was never a learner key.
pub fn replaced_key(old: &str) -> Option<&'static str> {
    Some(match old {
        "class_by_quality" | "class_score_good_rate" | "class_by_lowest_expected" => {
            "replaced by `class_choice`: \"local_poor_rate\" (class_by_quality and class_score_good_rate), \
             \"local_mean_mu0\" (class_by_quality alone), \"lowest_expected_mu0\" (class_by_lowest_expected \
             alone), \"expected_mu0_of_best\" (none of them, the dissertation); the last two with \
             quality_pool = \"all_occurrences\""
        }
        "expected_mu0_weighted" => "replaced by `expected_mu0`: \"error_weighted\" (true) or \"instance_mean\" (false)",
        "hand_symmetry" => "replaced by `azimuth_fold`: \"hand_symmetry\" (true) or \"full_circle\" (false)",
        "label_any_mode" => "replaced by `angle_label`: \"any_mode\" (true) or \"recorded_prediction\" (false)",
        "generate_on_poor" => "replaced by `generate`: \"always\" (true) or \"unless_poor\" (false)",
        "explore_unrecognised" => "replaced by `unrecognised`: \"coin\" (true) or \"by_score\" (false)",
        _ => return None,
    })
}

/// The values each mode key of `[learner]` takes, default first (for the printed scene).
pub const CHOICES: &[(&str, &[&str])] = &[
    ("class_choice", &["local_poor_rate", "local_mean_mu0", "lowest_expected_mu0", "expected_mu0_of_best"]),
    ("expected_mu0", &["instance_mean", "error_weighted"]),
    ("azimuth_fold", &["hand_symmetry", "full_circle"]),
    ("angle_label", &["any_mode", "recorded_prediction"]),
    ("correct_when", &["angle_and_quality", "angle"]),
    ("generate", &["unless_poor", "always"]),
    ("unrecognised", &["by_score", "coin"]),
    ("absent_score", &["by_other_class", "own_features", "nearest_by_other"]),
    ("quality_neighbourhood", &["per_feature", "all_features"]),
    ("feature_age", &["episodes", "class_grasps"]),
    ("quality_pool", &["above_threshold_at_test", "all_occurrences", "above_threshold"]),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::LearnerParams;

    /// Every listed value parses, the first is the default, and every mode key is listed.
    #[test]
    fn the_choices_are_the_serialised_names() {
        let defaults = toml::Value::try_from(LearnerParams::default()).unwrap();
        for (key, values) in CHOICES {
            assert_eq!(defaults[*key].as_str(), Some(values[0]), "{key}");
            for v in *values {
                let text = format!("{key} = \"{v}\"");
                let parsed: Result<LearnerParams, _> = toml::from_str(&text);
                assert!(parsed.is_ok(), "{text}: {parsed:?}");
            }
        }
        let strings = defaults.as_table().unwrap().values().filter(|v| v.is_str()).count();
        assert_eq!(strings, CHOICES.len());
    }
}
