//! On-line learning (Algorithm 6.2 run truly on-line from empty feature sets): every grasp
//! executed with the learner's recommendation, blind when it has none, and learned from.
//! Checkpointed ([`super::checkpoint`]) so an interrupted run can resume and end exactly as an
//! uninterrupted one.

use std::path::Path;
use std::time::Instant;

use image::GrayImage;

use super::checkpoint::{load_state, save, CheckpointPolicy, RunIdentity};
use super::episode::{Phase, Pipeline};
use super::error::ExperimentError;
use super::figures::write_features_png;
use super::output::{ensure_dir, JsonlWriter, LogHash, LogPrefix};
use super::progress::Progress;
use super::record::EpisodeRecord;
use super::report::{timing_summary, write_reports, ConditionGroup, ReportExtras, Summary};
use crate::cue::{Cue, VisionSpace, VisualCue};
use crate::learn::VisualLearner;
use crate::rng::Stage;

pub use super::record::ONLINE;

/// How many trailing images are kept as examples for `features.png`.
pub const EXAMPLES: usize = 24;

/// The result of an on-line run.
pub struct OnlineRun {
    /// The trained cue.
    pub cue: VisualCue,
    /// All on-line episodes, in order (including resumed ones).
    pub records: Vec<EpisodeRecord>,
    /// How many of `records` were loaded from an earlier run (not run by this process).
    pub resumed: usize,
    /// The last few overhead images, for drawing learned features.
    pub examples: Vec<GrayImage>,
    /// The episode log, open for appending.
    pub log: JsonlWriter,
}

/// How often an on-line run checkpoints its learner.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Checkpoints {
    /// Every this many episodes (at least 1).
    Every(u64),
    /// By the default policy ([`CheckpointPolicy`]: by wall time and state size).
    Auto,
}

/// A new visual cue for the pipeline's (checked) scene and camera.
pub fn new_cue(p: &Pipeline<'_>) -> Result<VisualCue, ExperimentError> {
    let learner = VisualLearner::new(p.scene.learner.clone()).map_err(|e| ExperimentError::params("learner", e))?;
    let space = VisionSpace { params: p.scene.checked_vision().clone(), camera: p.renderer.camera().clone() };
    Ok(VisualCue::new(space, learner))
}

/// The cue, the records and the open log a run starts from: the state in `out` when
/// resuming, else empty (the checkpoint of nothing written first, so an old state can never
/// be paired with the new log).
fn start(
    p: &Pipeline<'_>,
    id: &RunIdentity,
    episodes: u64,
    out: &Path,
    resume: bool,
) -> Result<(VisualCue, Vec<EpisodeRecord>, JsonlWriter), ExperimentError> {
    let log_path = out.join("episodes.jsonl");
    let mut cue = new_cue(p)?;
    if resume && out.join("learner.json").exists() {
        let (cp, records, prefix) = load_state(out, id, &p.scene.learner, episodes)?;
        let log = if prefix.lines == 0 && !log_path.exists() {
            JsonlWriter::create(&log_path)?
        } else {
            JsonlWriter::resume(&log_path, &prefix)?
        };
        cue.learner = cp.learner;
        return Ok((cue, records, log));
    }
    // A fresh run (or a resume killed before its first checkpoint).
    save(out, id, &cue.learner, 0, &LogPrefix { lines: 0, bytes: 0, hash: LogHash::new() })?;
    Ok((cue, Vec::new(), JsonlWriter::create(&log_path)?))
}

/// Runs episodes `0..episodes` of on-line learning, logging to `out/episodes.jsonl` and
/// checkpointing to `out/learner.json` (by `checkpoints`, and at the end); with `resume`,
/// continues from them. The caller holds the folder's lock.
pub fn run_online(
    p: &Pipeline<'_>,
    progress: &dyn Progress,
    episodes: u64,
    out: &Path,
    resume: bool,
    checkpoints: Checkpoints,
) -> Result<OnlineRun, ExperimentError> {
    ensure_dir(out)?;
    let id = RunIdentity::of(p)?;
    let (mut cue, mut records, mut log) = start(p, &id, episodes, out, resume)?;
    let first = records.len() as u64;
    // What the last checkpoint cost (for a resumed run: the size of the one it resumed from).
    let size = std::fs::metadata(out.join("learner.json")).map_or(0, |m| m.len());
    let mut policy = CheckpointPolicy { episodes: first, bytes: size, at: Instant::now(), took: 0.0 };
    progress.start("learn", episodes, first);
    for i in first..episodes {
        let trial = p.trial(Phase::Train.key(i), None);
        let view = trial.view();
        let decision = cue.recommend(&view, &mut p.rng(trial.key, Stage::Cue));
        let grasp = p.grasp(&trial, &decision.preshape).map_err(ExperimentError::Grasp)?;
        let learn_ms = cue.observe(&view, &decision, &grasp.observation(), &mut p.rng(trial.key, Stage::Learn));
        let record = p.record(ONLINE, i, &trial, &decision, &grasp, learn_ms);
        log.append(&record)?;
        records.push(record);
        let due = match checkpoints {
            Checkpoints::Every(n) => (i + 1) % n.max(1) == 0,
            Checkpoints::Auto => policy.due(i + 1),
        };
        if i + 1 == episodes || due {
            let t = Instant::now();
            let bytes = save(out, &id, &cue.learner, i + 1, &log.prefix())?;
            policy = CheckpointPolicy { episodes: i + 1, bytes, at: Instant::now(), took: t.elapsed().as_secs_f64() };
        }
        progress.step();
    }
    progress.finish();
    if first == episodes {
        save(out, &id, &cue.learner, episodes, &log.prefix())?;
    }
    // Re-rendered (deterministically) so a resumed run shows the same examples.
    let examples = (episodes.saturating_sub(EXAMPLES as u64)..episodes)
        .map(|i| p.trial(Phase::Train.key(i), None).image)
        .collect();
    Ok(OnlineRun { cue, records, resumed: first as usize, examples, log })
}

/// `summary.json`'s `learner` entry: the size of both feature sets.
pub fn learner_summary(cue: &VisualCue) -> serde_json::Value {
    use crate::learn::FingerClass;
    serde_json::json!({
        "features2": cue.learner.features(FingerClass::Two).len(),
        "features3": cue.learner.features(FingerClass::Three).len(),
        "episodes": cue.learner.episodes,
    })
}

/// The `learn` protocol: `episodes` on-line episodes into `out` (see [`run_online`]), then
/// every report and `features.png`. Timing covers the episodes this process ran.
pub fn run_learn(
    p: &Pipeline<'_>,
    progress: &dyn Progress,
    episodes: u64,
    out: &Path,
    resume: bool,
    checkpoints: Checkpoints,
) -> Result<Summary, ExperimentError> {
    let t0 = Instant::now();
    let run = run_online(p, progress, episodes, out, resume, checkpoints)?;
    let recs = &run.records;
    let all = || ConditionGroup { name: ONLINE.into(), records: recs.iter().collect() };
    let n = recs.len();
    let first = ConditionGroup { name: format!("{ONLINE}_first100"), records: recs.iter().take(100).collect() };
    let last = ConditionGroup {
        name: format!("{ONLINE}_last100"),
        records: recs.iter().skip(n.saturating_sub(100)).collect(),
    };
    let timing = timing_summary(&recs[run.resumed..], t0.elapsed().as_secs_f64());
    let learner = Some(learner_summary(&run.cue));
    let summary = write_reports(
        out,
        &[all(), first, last],
        &[all()],
        &[all()],
        &p.scene.metrics,
        timing,
        ReportExtras { learner, ..ReportExtras::default() },
    )?;
    write_features_png(p, &run.cue, &run.examples, out)?;
    Ok(summary)
}
