//! The online visual learner (Piater ch. 6): von Mises mixtures, KSD, Algorithms 6.1/6.2.
pub mod params;

pub use params::LearnerParams;
