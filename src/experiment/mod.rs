//! Experiments: the protocols (haptic, learn, compare and the single-shot tools) on a checked
//! scene, their episodes, metrics and reports. They return data and typed errors; the binary
//! prints, shows progress and chooses exit codes. This is the only module that touches files.
pub mod ceiling;
pub mod checkpoint;
pub mod compare;
pub mod curve;
pub mod episode;
pub mod error;
pub mod figures;
pub mod haptic;
pub mod histogram;
pub mod inputs;
pub mod metrics;
pub mod online;
pub mod output;
pub mod parallel;
pub mod plot;
pub mod progress;
pub mod reach;
pub mod reach_run;
pub mod record;
pub mod report;
pub mod setup;
pub mod sweep;
pub mod tools;

pub use error::ExperimentError;
pub use metrics::{summarize, Figures};
pub use progress::{Progress, Silent};
pub use record::{EpisodeRecord, StageTiming};
