//! The interface between the learner and a feature space, and the finger classes.

use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

use crate::rng::PreshapeRng;

/// The two grasp configurations the learner chooses between (Piater §6.3: c ∈ {2, 3}).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum FingerClass {
    /// Two-fingered grasp.
    Two,
    /// Three-fingered grasp.
    Three,
}

impl FingerClass {
    /// Both classes, in index order.
    pub const ALL: [FingerClass; 2] = [FingerClass::Two, FingerClass::Three];

    /// Index 0 (Two) or 1 (Three).
    pub fn index(self) -> usize {
        match self {
            FingerClass::Two => 0,
            FingerClass::Three => 1,
        }
    }

    /// Number of fingers (2 or 3).
    pub fn fingers(self) -> u8 {
        match self {
            FingerClass::Two => 2,
            FingerClass::Three => 3,
        }
    }
}

/// A space of visual features the learner can evaluate, sample and expand (Piater ch. 3;
/// `vision` provides the real one). Generic so the learner is tested on toy spaces.
pub trait FeatureSpace {
    /// A feature's structure (primitives and geometric links); serialised with the learner.
    type Feature: Clone + PartialEq + std::fmt::Debug + Serialize + DeserializeOwned;
    /// What features are measured on (e.g. `vision::Measurements` of an overhead image).
    type Image: ?Sized;
    /// Response in [0, 1] and orientation as a world azimuth (rad) of `f` at its strongest
    /// occurrence in `image`, or None when it cannot be found at all.
    fn evaluate(&self, f: &Self::Feature, image: &Self::Image) -> Option<(f64, f64)>;
    /// [`Self::evaluate`] when its response exceeds `floor`, else None. The learner asks this
    /// where only a response above `floor` can change its recommendation; an implementation
    /// may answer faster than a full evaluation (a search can stop once no occurrence can
    /// exceed the floor) but must return exactly what `evaluate` does above it.
    fn evaluate_above(&self, f: &Self::Feature, image: &Self::Image, floor: f64) -> Option<(f64, f64)> {
        self.evaluate(f, image).filter(|(r, _)| *r > floor)
    }
    /// A new primitive feature sampled at random from the image's salient points
    /// (Algorithm 6.2 step 10a); None when the image has none.
    fn sample(&self, image: &Self::Image, rng: &mut PreshapeRng) -> Option<Self::Feature>;
    /// `f` found at its strongest occurrence and extended by a random nearby salient point
    /// (Algorithm 6.2 step 10b); None when it cannot be expanded in this image.
    fn expand(&self, f: &Self::Feature, image: &Self::Image, rng: &mut PreshapeRng) -> Option<Self::Feature>;
}
