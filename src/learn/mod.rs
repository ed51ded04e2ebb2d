//! The online visual learner (Piater ch. 6): von Mises mixtures, KSD thresholds, expected μ0,
//! Algorithms 6.1/6.2, generic over a [`FeatureSpace`].
pub mod expected;
pub mod feature;
pub mod ksd;
pub mod learner;
pub mod mixture;
pub mod params;
pub mod space;
pub mod summary;
pub mod von_mises;

pub use feature::{LearnedFeature, Occurrence};
pub use learner::{ClassState, GraspRecord, Instance, LearnReport, Measurement, Recommendation, VisualLearner};
pub use mixture::{Component, FitOptions, Mixture};
pub use params::LearnerParams;
pub use space::{FeatureSpace, FingerClass};
pub use summary::FeatureSummary;
