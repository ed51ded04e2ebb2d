//! The comparison: on-line training, then every test object grasped under
//! `haptic2`, `haptic3`, `cued` (learning frozen) and `oracle`, paired on the
//! same objects, images and sensor noise.

use std::path::Path;
use std::time::Instant;

use super::episode::{Phase, Pipeline, Trial};
use super::error::ExperimentError;
use super::figures::write_features_png;
use super::haptic::BLIND;
use super::online::{learner_summary, run_online, Checkpoints, OnlineRun, EXAMPLES, ONLINE};
use super::parallel::ordered_par_map;
use super::progress::Progress;
use super::record::EpisodeRecord;
use super::report::{timing_summary, write_reports, ConditionGroup, Summary};
use crate::cue::{Blind, Cue, Oracle, VisualCue};
use crate::rng::Stage;

/// The test conditions, in the order of the histogram columns.
pub const TEST_CONDITIONS: [&str; 4] = ["haptic2", "haptic3", "cued", "oracle"];

/// One test object under every condition.
fn test_records(
    p: &Pipeline<'_>,
    cue: &VisualCue,
    episode: u64,
) -> Result<(Vec<EpisodeRecord>, Trial), ExperimentError> {
    let trial = p.trial(Phase::Test.key(episode), None);
    let view = trial.view();
    let mut out = Vec::with_capacity(4);
    for (name, class) in BLIND {
        let d = Blind { class }.recommend(&view, &mut p.rng(trial.key, Stage::Cue));
        let g = p.grasp(&trial, &d.preshape).map_err(ExperimentError::Grasp)?;
        out.push(p.record(name, episode, &trial, &d, &g, 0.0));
    }
    let d = cue.recommend(&view, &mut p.rng(trial.key, Stage::Cue));
    let g = p.grasp(&trial, &d.preshape).map_err(ExperimentError::Grasp)?;
    out.push(p.record("cued", episode, &trial, &d, &g, 0.0));
    let d = Oracle.recommend(&view, &mut p.rng(trial.key, Stage::Cue));
    let g = p.grasp(&trial, &d.preshape).map_err(ExperimentError::Grasp)?;
    out.push(p.record("oracle", episode, &trial, &d, &g, 0.0));
    Ok((out, trial))
}

/// Trains on `train` on-line episodes, tests on `test` objects, writes every output file.
pub fn run_compare(
    p: &Pipeline<'_>,
    progress: &dyn Progress,
    train: u64,
    test: u64,
    out: &Path,
) -> Result<Summary, ExperimentError> {
    let t0 = Instant::now();
    let OnlineRun { mut cue, records: train_records, examples, mut log, .. } =
        run_online(p, progress, train, out, false, Checkpoints::Auto)?;
    cue.learner.set_frozen(true);
    // The on-line log already holds the training episodes; the test phase is appended to it.
    progress.start("test", test, 0);
    let mut test_recs: Vec<EpisodeRecord> = Vec::with_capacity(4 * test.min(1 << 16) as usize);
    let mut test_images = Vec::new();
    ordered_par_map(
        0..test,
        |i| test_records(p, &cue, i),
        |_, (recs, trial)| {
            for r in recs {
                log.append(&r)?;
                test_recs.push(r);
            }
            if test_images.len() < EXAMPLES {
                test_images.push(trial.image);
            }
            progress.step();
            Ok(())
        },
    )?;
    progress.finish();
    let tests: Vec<ConditionGroup<'_>> = TEST_CONDITIONS.iter().map(|n| group(n, &test_recs)).collect();
    let mut groups: Vec<ConditionGroup<'_>> = TEST_CONDITIONS.iter().map(|n| group(n, &test_recs)).collect();
    groups.push(group(ONLINE, &train_records));
    let curves = [group(ONLINE, &train_records)];
    let all: Vec<EpisodeRecord> = train_records.iter().chain(&test_recs).cloned().collect();
    let timing = timing_summary(&all, t0.elapsed().as_secs_f64());
    let summary = write_reports(out, &groups, &tests, &curves, &p.scene.metrics, timing, Some(learner_summary(&cue)))?;
    let mut shown = test_images;
    shown.extend(examples);
    write_features_png(p, &cue, &shown, out)?;
    Ok(summary)
}

fn group<'a>(name: &str, recs: &'a [EpisodeRecord]) -> ConditionGroup<'a> {
    ConditionGroup { name: name.to_string(), records: recs.iter().filter(|r| r.condition == name).collect() }
}
