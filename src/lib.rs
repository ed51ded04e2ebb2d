//! preshape: a closed-loop grasping simulator with an online visual learner
//! that pre-shapes each grasp (Piater 2001, ch. 3 and 6; Piater & Grupen).
//!
//! Data flows one way: `scene → world/render → vision → cue → haptics → experiment`.
pub mod angles;
pub mod cue;
pub mod draw;
pub mod experiment;
pub mod geometry;
pub mod grading;
pub mod hand;
pub mod haptics;
pub mod learn;
pub mod params;
pub mod render;
pub mod rng;
pub mod scene;
pub mod vision;
pub mod world;
