//! Experiments: episodes, conditions, metrics and reports (the only module that touches files).
pub mod commands;
pub mod compare;
pub mod curve;
pub mod episode;
pub mod figures;
pub mod haptic;
pub mod histogram;
pub mod inputs;
pub mod metrics;
pub mod online;
pub mod output;
pub mod parallel;
pub mod params;
pub mod plot;
pub mod progress;
pub mod record;
pub mod report;

pub use commands::{CommandError, RunOptions};
pub use metrics::{summarize, Figures};
pub use params::{ArmParams, MetricsParams};
pub use record::{EpisodeRecord, StageTiming};
