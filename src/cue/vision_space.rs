//! Piater's feature space (`vision`) as the learner's [`FeatureSpace`], with
//! image orientations turned into world azimuths through the camera.

use crate::learn::FeatureSpace;
use crate::params::Checked;
use crate::render::Camera;
use crate::rng::PreshapeRng;
use crate::vision::{expand_feature, sample_feature, Feature, Measurements, VisionParams};

/// The vision feature space seen through one overhead camera.
#[derive(Debug, Clone)]
pub struct VisionSpace {
    /// Feature-space parameters, checked once (every image is measured with them).
    pub params: Checked<VisionParams>,
    /// The camera the images come from (image angle → world azimuth).
    pub camera: Camera,
}

impl FeatureSpace for VisionSpace {
    type Feature = Feature;
    type Image = Measurements;

    fn evaluate(&self, f: &Feature, image: &Measurements) -> Option<(f64, f64)> {
        f.evaluate(image).map(|m| (m.value, self.camera.image_angle_to_azimuth(m.orientation)))
    }

    fn evaluate_above(&self, f: &Feature, image: &Measurements, floor: f64) -> Option<(f64, f64)> {
        f.evaluate_above(image, floor).map(|m| (m.value, self.camera.image_angle_to_azimuth(m.orientation)))
    }

    fn sample(&self, image: &Measurements, rng: &mut PreshapeRng) -> Option<Feature> {
        sample_feature(image, &self.params, rng)
    }

    fn expand(&self, f: &Feature, image: &Measurements, rng: &mut PreshapeRng) -> Option<Feature> {
        expand_feature(f, image, &self.params, rng)
    }
}
