//! The haptic experiment: blind two- and three-finger grasps of the same objects
//! from the same random azimuth (conditions `haptic2`, `haptic3`).

use std::path::Path;
use std::time::Instant;

use super::episode::{Phase, Pipeline};
use super::error::ExperimentError;
use super::output::{ensure_dir, JsonlWriter};
use super::parallel::ordered_par_map;
use super::progress::Progress;
use super::record::EpisodeRecord;
use super::report::{timing_summary, write_reports, ConditionGroup, ReportExtras, Summary};
use crate::cue::{Blind, Cue};
use crate::learn::FingerClass;
use crate::rng::Stage;

/// The blind conditions, in the papers' order.
pub const BLIND: [(&str, FingerClass); 2] = [("haptic2", FingerClass::Two), ("haptic3", FingerClass::Three)];

/// Grasps the trial of `key` blind with both finger classes (same azimuth, same noise).
pub fn blind_records(p: &Pipeline<'_>, phase: Phase, episode: u64) -> Result<Vec<EpisodeRecord>, ExperimentError> {
    let trial = p.trial(phase.key(episode), None);
    BLIND
        .iter()
        .map(|(name, class)| {
            let decision = Blind { class: *class }.recommend(&trial.view(), &mut p.rng(trial.key, Stage::Cue));
            let grasp = p.grasp(&trial, &decision.preshape).map_err(ExperimentError::Grasp)?;
            Ok(p.record(name, episode, &trial, &decision, &grasp, 0.0))
        })
        .collect()
}

/// Runs `episodes` blind episodes and writes every output file into `out`.
pub fn run_haptic(
    p: &Pipeline<'_>,
    progress: &dyn Progress,
    episodes: u64,
    out: &Path,
) -> Result<Summary, ExperimentError> {
    let t0 = Instant::now();
    ensure_dir(out)?;
    let mut log = JsonlWriter::create(&out.join("episodes.jsonl"))?;
    progress.start("haptic", episodes, 0);
    let mut records: Vec<EpisodeRecord> = Vec::with_capacity(2 * episodes.min(1 << 16) as usize);
    ordered_par_map(
        0..episodes,
        |i| blind_records(p, Phase::Train, i),
        |_, recs| {
            for r in recs {
                log.append(&r)?;
                records.push(r);
            }
            progress.step();
            Ok(())
        },
    )?;
    progress.finish();
    let groups: Vec<ConditionGroup<'_>> = BLIND
        .iter()
        .map(|(name, _)| ConditionGroup {
            name: name.to_string(),
            records: records.iter().filter(|r| r.condition == *name).collect(),
        })
        .collect();
    let timing = timing_summary(&records, t0.elapsed().as_secs_f64());
    Ok(write_reports(out, &groups, &groups, &[], &p.scene.metrics, timing, ReportExtras::default())?)
}
