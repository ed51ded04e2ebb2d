//! Experiments: episodes, conditions, metrics and reports (the only module that touches files).
pub mod commands;
pub mod curve;
pub mod histogram;
pub mod metrics;
pub mod output;
pub mod params;
pub mod plot;
pub mod progress;
pub mod record;
pub mod report;

pub use commands::{CommandError, RunOptions};
pub use metrics::{summarize, summarize_conditions, Figures};
pub use params::MetricsParams;
pub use record::{EpisodeRecord, StageTiming};
