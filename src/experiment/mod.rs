//! Experiments: episodes, conditions, metrics and reports (the only module that touches files).
pub mod params;

pub use params::MetricsParams;
