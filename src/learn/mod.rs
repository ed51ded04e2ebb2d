//! The online visual learner (Piater ch. 6): von Mises mixtures, KSD thresholds, expected μ0,
//! Algorithms 6.1/6.2, generic over a [`FeatureSpace`].
//!
//! Design choices beyond the dissertation (each documented where it lives): EM with an exact
//! κ step instead of gradient ascent ([`mixture`]); features ranked by a lower confidence
//! bound of KSD_f ([`ksd::Threshold::lower_bound`]); a cheap mode model for features that
//! cannot be chosen yet and warm-started EM between full ICL selections
//! ([`LearnedFeature::refit`]); hand azimuths modulo the grasp's symmetry
//! ([`LearnedFeature::fold`]); KSD labels that also require a good μ0 and accept any
//! concentrated mode ([`CorrectWhen`], [`AngleLabel`]); Ê(μ0)
//! as a plain mean ([`expected::mean_mu0`]); the class chosen by quality thresholds with a
//! local poor-rate estimate (per feature, or over the grasps nearest the image in all the
//! class's readable features: [`QualityNeighbourhood`]; once frozen, read among the occurrences
//! above each feature's threshold: [`QualityPool`]), a silent class scored by the grasps its features did not cover
//! on images the other class recognised as it does this one ([`AbsentScore`]), and a
//! decaying ε ([`VisualLearner::recommend`]); features added only after good grasps
//! ([`Generate`]); failed grasps and μ0 = ∞ as `mu0_poor`
//! ([`VisualLearner::learn`]); a KSD-based pruning rule; and caps on the features per class
//! (with trial slots for young features), the occurrences per feature and the primitives per
//! compound that bound a long run's cost and state (`docs/learner.md`).
pub mod class_choice;
pub mod codec;
pub mod expected;
pub mod feature;
mod growth;
pub mod ksd;
pub mod learner;
pub mod mixture;
pub mod mode_model;
pub mod modes;
pub mod neighbourhood;
pub mod params;
pub mod pruning;
pub mod space;
pub mod state;
pub mod summary;
pub mod von_mises;

pub use feature::{LearnedFeature, Occurrence};
pub use learner::VisualLearner;
pub use mixture::{CircularData, Component, FitOptions, Mixture};
pub use modes::{
    AbsentScore, AngleLabel, AzimuthFold, ClassChoice, CorrectWhen, ExpectedMu0, FeatureAge, Generate,
    QualityNeighbourhood, QualityPool, QualityReading, Unrecognised,
};
pub use params::LearnerParams;
pub use space::{FeatureSpace, FingerClass};
pub use state::{ClassState, GraspRecord, Instance, LearnReport, Measurement, Recommendation};
pub use summary::FeatureSummary;
