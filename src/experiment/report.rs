//! The files every experiment ends with: `summary.json`, `histograms.csv/.png`,
//! `learning_curve.csv/.png` (docs/design.md, Outputs).

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use super::curve::{curve_csv, curve_panels, learning_curve};
use super::histogram::histograms_csv;
use super::metrics::{summarize, Figures};
use super::output::{write_atomic, write_json_atomic, write_png_atomic, OutputError};
use super::plot::{histograms_png, learning_curve_png};
use super::record::EpisodeRecord;
use crate::grading::MetricsParams;

/// Per-episode median stage times, the run's throughput and its mean world steps per grasp.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct TimingSummary {
    /// Grasp episodes this process ran (after `--resume`, not those it loaded).
    pub episodes: usize,
    /// Wall-clock time of the whole run (s).
    pub wall_s: f64,
    /// Grasp episodes (over all conditions) per second of wall time.
    pub episodes_per_s: f64,
    /// Median rendering time per episode (ms).
    pub render_ms: f64,
    /// Median vision time per episode (ms).
    pub vision_ms: f64,
    /// Median learner time per episode (ms).
    pub learn_ms: f64,
    /// Median physics and controller time per grasp (ms).
    pub physics_ms: f64,
    /// Mean world steps per simulated grasp, by motion: where the physics time goes.
    #[serde(default)]
    pub world_steps: StepsPerGrasp,
}

/// Mean world steps per simulated grasp, in all and by motion (`world::MotionSteps`). An
/// `exhaustive` record (`compare --ceiling`) counts only its winning grasp, as its physics
/// time does, not the search grasps that chose it.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct StepsPerGrasp {
    /// All steps of a grasp and its lift.
    pub total: f64,
    /// The pre-shape's.
    pub preshape: f64,
    /// The guarded approaches'.
    pub approach: f64,
    /// The probes' retracts and tangential moves.
    pub probe: f64,
    /// The lift test's.
    pub lift: f64,
    /// Physics and controller time per world step over those grasps (µs): the cost of a step
    /// as the runs met it, independent of how many steps a grasp takes.
    #[serde(default)]
    pub physics_us_per_step: f64,
}

impl StepsPerGrasp {
    /// The means over the records that simulated a grasp (zeros when none did).
    pub fn of(records: &[EpisodeRecord]) -> Self {
        let simulated: Vec<&EpisodeRecord> = records.iter().filter(|r| r.world_steps.total() > 0).collect();
        let n = simulated.len().max(1) as f64;
        let mean = |f: fn(&EpisodeRecord) -> u64| simulated.iter().map(|r| f(r) as f64).sum::<f64>() / n;
        Self {
            total: mean(|r| r.world_steps.total()),
            preshape: mean(|r| r.world_steps.preshape),
            approach: mean(|r| r.world_steps.approach),
            probe: mean(|r| r.world_steps.probe),
            lift: mean(|r| r.world_steps.lift),
            physics_us_per_step: 1e3 * simulated.iter().map(|r| r.timing_ms.physics).sum::<f64>()
                / simulated.iter().map(|r| r.world_steps.total() as f64).sum::<f64>().max(1.0),
        }
    }
}

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Figures per condition.
    pub conditions: BTreeMap<String, Figures>,
    /// Timing of the run.
    pub timing: TimingSummary,
    /// The learner's size, where a learner ran.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub learner: Option<serde_json::Value>,
    /// Each condition's good rate divided by that of `exhaustive` (`compare --ceiling`): the
    /// fraction of the reachable ceiling it attains (`None` when there is no ceiling, or its
    /// good rate is 0).
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub good_rate_vs_exhaustive: Option<BTreeMap<String, f64>>,
    /// What a reader must know to read the figures (e.g. conditions that do not apply to
    /// every object category).
    #[serde(skip_serializing_if = "Vec::is_empty", default)]
    pub notes: Vec<String>,
    /// The grasp-point classifier's training and held-out figures, where one was trained.
    #[serde(skip_serializing_if = "Option::is_none", default)]
    pub reach: Option<serde_json::Value>,
}

/// The median, 0 when there is nothing.
fn median(mut v: Vec<f64>) -> f64 {
    crate::angles::median(&mut v).unwrap_or(0.0)
}

/// Median stage times over `records` (each stage over the episodes that ran it:
/// blind and oracle grasps spend nothing on vision) and throughput over `wall_s`;
/// `records` are the episodes this process ran.
pub fn timing_summary(records: &[EpisodeRecord], wall_s: f64) -> TimingSummary {
    let col = |f: fn(&EpisodeRecord) -> f64| median(records.iter().map(f).filter(|&t| t > 0.0).collect());
    TimingSummary {
        episodes: records.len(),
        wall_s,
        episodes_per_s: if wall_s > 0.0 { records.len() as f64 / wall_s } else { 0.0 },
        render_ms: col(|r| r.timing_ms.render),
        vision_ms: col(|r| r.timing_ms.vision),
        learn_ms: col(|r| r.timing_ms.learn),
        physics_ms: col(|r| r.timing_ms.physics),
        world_steps: StepsPerGrasp::of(records),
    }
}

/// A named group of records that is summarised as one condition.
pub struct ConditionGroup<'a> {
    /// The condition name in `summary.json`.
    pub name: String,
    /// Its episodes, in order.
    pub records: Vec<&'a EpisodeRecord>,
}

/// What `summary.json` holds beside the figures and the timing.
#[derive(Debug, Clone, Default)]
pub struct ReportExtras {
    /// The learner's size, where a learner ran.
    pub learner: Option<serde_json::Value>,
    /// Notes for the reader ([`Summary::notes`]).
    pub notes: Vec<String>,
    /// The classifier's report ([`Summary::reach`]).
    pub reach: Option<serde_json::Value>,
}

/// Writes `summary.json` with the figures of `groups` (and `extras`), `histograms.csv` and
/// `histograms.png` for `hist_groups` (in column order), and the learning
/// curves of `curve_groups` when non-empty.
pub fn write_reports(
    out: &Path,
    groups: &[ConditionGroup<'_>],
    hist_groups: &[ConditionGroup<'_>],
    curve_groups: &[ConditionGroup<'_>],
    metrics: &MetricsParams,
    timing: TimingSummary,
    extras: ReportExtras,
) -> Result<Summary, OutputError> {
    let ReportExtras { learner, notes, reach } = extras;
    let conditions: BTreeMap<String, Figures> =
        groups.iter().map(|g| (g.name.clone(), summarize(&g.records, metrics))).collect();
    let good_rate_vs_exhaustive = conditions
        .get(super::ceiling::EXHAUSTIVE)
        .map(|e| e.good_rate)
        .filter(|&g| g > 0.0)
        .map(|ceiling| conditions.iter().map(|(n, f)| (n.clone(), f.good_rate / ceiling)).collect());
    let summary = Summary { conditions, timing, learner, good_rate_vs_exhaustive, notes, reach };
    write_json_atomic(&out.join("summary.json"), &summary)?;
    let hist_groups: Vec<(String, Vec<&EpisodeRecord>)> =
        hist_groups.iter().map(|g| (g.name.clone(), g.records.clone())).collect();
    write_atomic(&out.join("histograms.csv"), histograms_csv(&hist_groups).as_bytes())?;
    let path = out.join("histograms.png");
    let png =
        histograms_png(&hist_groups).map_err(|e| OutputError::Encode { path: path.clone(), reason: e.to_string() })?;
    write_png_atomic(&path, &png)?;
    if !curve_groups.is_empty() {
        let curves: Vec<_> =
            curve_groups.iter().map(|g| (g.name.clone(), learning_curve(&g.records, metrics))).collect();
        write_atomic(&out.join("learning_curve.csv"), curve_csv(&curves).as_bytes())?;
        let path = out.join("learning_curve.png");
        let png = learning_curve_png(&curve_panels(&curves, metrics.curve_window))
            .map_err(|e| OutputError::Encode { path: path.clone(), reason: e.to_string() })?;
        write_png_atomic(&path, &png)?;
    }
    Ok(summary)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::metrics::tests::record;
    use crate::object::Category;
    use crate::world::MotionSteps;

    /// Means over the simulated grasps only, and the physics time per step over all their steps.
    #[test]
    fn steps_per_grasp_average_the_simulated_grasps() {
        let mut a = record("haptic2", Category::Cube, Some(0.1), 3);
        a.world_steps = MotionSteps { preshape: 100, approach: 300, probe: 200, lift: 0 };
        a.timing_ms.physics = 30.0;
        let mut b = record("haptic3", Category::Triangle, Some(0.2), 5);
        b.world_steps = MotionSteps { preshape: 200, approach: 500, probe: 0, lift: 100 };
        b.timing_ms.physics = 50.0;
        let geometric = record("haptic2", Category::Cube, Some(0.1), 3);
        let s = StepsPerGrasp::of(&[a, b, geometric]);
        assert_eq!((s.total, s.preshape, s.approach, s.probe, s.lift), (700.0, 150.0, 400.0, 100.0, 50.0));
        assert!((s.physics_us_per_step - 80e3 / 1400.0).abs() < 1e-9, "{}", s.physics_us_per_step);
        assert_eq!(StepsPerGrasp::of(&[]), StepsPerGrasp::default());
    }
}
