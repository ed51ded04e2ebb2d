//! The visual learner as a pre-shape source (Algorithm 6.2 around the image).

use std::f64::consts::TAU;
use std::time::Instant;

use rand::RngExt;

use super::preshape::{Decision, GraspObservation, Preshape, View};
use super::vision_space::VisionSpace;
use super::Cue;
use crate::learn::{FingerClass, GraspRecord, LearnReport, Recommendation, VisualLearner};
use crate::rng::PreshapeRng;
use crate::vision::{Feature, Measurements};

/// What the visual cue keeps between recommending and learning.
#[derive(Debug)]
pub struct VisualContext {
    /// The image's measurements (computed once, used again for learning).
    pub measurements: Option<Measurements>,
    /// The learner's recommendation, with every feature's measurement.
    pub recommendation: Option<Recommendation>,
}

/// The online visual learner behind the [`Cue`] trait.
#[derive(Debug, Clone)]
pub struct VisualCue {
    /// The feature space (vision parameters and camera).
    pub space: VisionSpace,
    /// The learner's complete state.
    pub learner: VisualLearner<Feature>,
    /// The last learning step's report (for introspection).
    pub last_report: Option<LearnReport>,
}

impl VisualCue {
    /// A cue around `learner` measuring images in `space`.
    pub fn new(space: VisionSpace, learner: VisualLearner<Feature>) -> Self {
        Self { space, learner, last_report: None }
    }
}

fn ms_since(t: Instant) -> f64 {
    t.elapsed().as_secs_f64() * 1e3
}

impl Cue for VisualCue {
    type Context = VisualContext;

    fn recommend(&self, view: &View<'_>, rng: &mut PreshapeRng) -> Decision<VisualContext> {
        let t0 = Instant::now();
        // An image the feature space cannot measure (e.g. too small) is a blind grasp.
        let measurements = Measurements::new(view.image, &self.space.params).ok();
        let vision_ms = ms_since(t0);
        let t1 = Instant::now();
        // Always drawn, so the stream stays aligned whatever the learner does.
        let blind_azimuth = rng.random::<f64>() * TAU;
        let blind_class = if rng.random::<bool>() { FingerClass::Two } else { FingerClass::Three };
        let recommendation = measurements.as_ref().map(|m| self.learner.recommend(&self.space, m, rng));
        let preshape = match &recommendation {
            Some(r) => Preshape {
                class: r.class,
                azimuth: r.azimuth.map_or(blind_azimuth, crate::angles::wrap_0_2pi),
                cued: r.azimuth.is_some(),
                feature_id: r.feature,
            },
            None => Preshape { class: blind_class, azimuth: blind_azimuth, cued: false, feature_id: None },
        };
        Decision {
            preshape,
            context: VisualContext { measurements, recommendation },
            vision_ms,
            learn_ms: ms_since(t1),
        }
    }

    fn observe(
        &mut self,
        _view: &View<'_>,
        decision: &Decision<VisualContext>,
        outcome: &GraspObservation,
        rng: &mut PreshapeRng,
    ) -> f64 {
        let t0 = Instant::now();
        let (Some(m), Some(rec)) = (&decision.context.measurements, &decision.context.recommendation) else {
            return 0.0;
        };
        let grasp = GraspRecord {
            class: decision.preshape.class,
            azimuth: decision.preshape.azimuth,
            final_azimuth: outcome.final_azimuth,
            mu0: outcome.mu0,
            probes: outcome.probes,
        };
        self.last_report = Some(self.learner.learn(&self.space, m, rec, &grasp, rng));
        ms_since(t0)
    }
}
