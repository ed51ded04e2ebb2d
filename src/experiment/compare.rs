//! The comparison: on-line training (and the grasp-point classifier's), then every test
//! object grasped under `haptic2`, `haptic3`, `cued` (learning frozen, true reach),
//! `cued_vision_reach` (the same pre-shape, reach from vision) and `oracle` — and with
//! `--ceiling` the exhaustive search `exhaustive` — paired on the same objects, images and
//! sensor noise.
//! Training and test may use different scenes (`--train-scene`, `--test-set`): the learner
//! trained under one is tested under the other, for studies of novel objects and shifts.

use std::path::Path;
use std::time::Instant;

use super::ceiling::{best_grasp, EXHAUSTIVE};
use super::episode::{Phase, Pipeline, Trial};
use super::error::ExperimentError;
use super::figures::write_features_png;
use super::haptic::BLIND;
use super::online::{learner_summary, run_online, Checkpoints, OnlineRun, EXAMPLES, ONLINE};
use super::output::write_json_atomic;
use super::parallel::ordered_par_map;
use super::progress::{Progress, Silent};
use super::reach::{train_reach, vision_reach_record, ReachReport, VISION_REACH};
use super::reach_run::{load_classifier, save_classifier, REPORT_FILE};
use super::record::EpisodeRecord;
use super::report::{timing_summary, write_reports, ConditionGroup, ReportExtras, Summary};
use crate::cue::{Blind, Cue, Oracle, VisualCue};
use crate::object::Category;
use crate::reach::VisionReach;
use crate::rng::Stage;

/// The test conditions, in the order of the histogram columns (`exhaustive` follows with
/// `--ceiling`).
pub const TEST_CONDITIONS: [&str; 5] = ["haptic2", "haptic3", "cued", VISION_REACH, "oracle"];

/// What one comparison runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CompareRun<'a> {
    /// On-line training episodes.
    pub train: u64,
    /// Test objects, each grasped under every condition.
    pub test: u64,
    /// Also grasp every test object exhaustively (condition `exhaustive`).
    pub ceiling: bool,
    /// A saved grasp-point classifier (`train-reach`); trained afresh under the training
    /// scene when `None`.
    pub reach_model: Option<&'a Path>,
}

/// The reach cue for the test phase: the saved classifier, or one trained under the training
/// scene (then saved into `out` with its report), with the test scene's cameras.
fn reach_cue(
    train_p: &Pipeline<'_>,
    test_p: &Pipeline<'_>,
    model: Option<&Path>,
    out: &Path,
) -> Result<(VisionReach, Option<ReachReport>), ExperimentError> {
    if let Some(path) = model {
        return Ok((load_classifier(test_p, path)?, None));
    }
    let (trained, report) = train_reach(train_p, &Silent)?;
    save_classifier(train_p, &trained, out)?;
    write_json_atomic(&out.join(REPORT_FILE), &report)?;
    let reach = VisionReach::new(trained.classifier, super::reach::camera_rig(test_p), &test_p.scene.reach);
    Ok((reach, Some(report)))
}

/// The conditions that do not depend on the learner (the blind controllers, the oracle and
/// the ceiling) for test object `episode`: computed while the learner trains.
fn fixed_records(p: &Pipeline<'_>, episode: u64, ceiling: bool) -> Result<Vec<EpisodeRecord>, ExperimentError> {
    let trial = p.trial(Phase::Test.key(episode), None);
    let view = trial.view();
    let mut out = Vec::with_capacity(4);
    for (name, class) in BLIND {
        let d = Blind { class }.recommend(&view, &mut p.rng(trial.key, Stage::Cue));
        let g = p.grasp(&trial, &d.preshape).map_err(ExperimentError::Grasp)?;
        out.push(p.record(name, episode, &trial, &d, &g, 0.0));
    }
    let d = Oracle.recommend(&view, &mut p.rng(trial.key, Stage::Cue));
    let g = p.grasp(&trial, &d.preshape).map_err(ExperimentError::Grasp)?;
    out.push(p.record("oracle", episode, &trial, &d, &g, 0.0));
    if ceiling {
        let (d, g) = best_grasp(p, &trial)?;
        out.push(p.record(EXHAUSTIVE, episode, &trial, &d, &g, 0.0));
    }
    Ok(out)
}

/// Test object `episode` under the trained cue with the true reach and with the reach from
/// vision, with its image.
fn cued_records(
    p: &Pipeline<'_>,
    cue: &VisualCue,
    reach: &VisionReach,
    episode: u64,
) -> Result<([EpisodeRecord; 2], Trial), ExperimentError> {
    let trial = p.trial(Phase::Test.key(episode), None);
    let d = cue.recommend(&trial.view(), &mut p.rng(trial.key, Stage::Cue));
    let g = p.grasp(&trial, &d.preshape).map_err(ExperimentError::Grasp)?;
    let cued = p.record("cued", episode, &trial, &d, &g, 0.0);
    let vision = vision_reach_record(p, cue, reach, episode, &trial)?;
    Ok(([cued, vision], trial))
}

/// Trains on `run.train` on-line episodes under `train_p`, tests on `run.test` objects under
/// `test_p` (the same pipeline for a plain comparison), writes every output file.
pub fn run_compare(
    train_p: &Pipeline<'_>,
    test_p: &Pipeline<'_>,
    progress: &dyn Progress,
    run: CompareRun,
    out: &Path,
) -> Result<Summary, ExperimentError> {
    let t0 = Instant::now();
    // On-line training is serial; the test conditions that do not need the learner run beside
    // it on the pool's other workers (the same records whatever the number of threads).
    // So does the grasp-point classifier's training.
    let mut fixed: Option<Result<Vec<Vec<EpisodeRecord>>, ExperimentError>> = None;
    let mut reach = None;
    let online = rayon::in_place_scope(|s| {
        s.spawn(|_| {
            use rayon::prelude::*;
            fixed = Some((0..run.test).into_par_iter().map(|i| fixed_records(test_p, i, run.ceiling)).collect());
        });
        s.spawn(|_| reach = Some(reach_cue(train_p, test_p, run.reach_model, out)));
        run_online(train_p, progress, run.train, out, false, Checkpoints::Auto)
    });
    let OnlineRun { mut cue, records: train_records, examples, mut log, .. } = online?;
    let mut fixed = fixed.unwrap_or_else(|| Ok(Vec::new()))?.into_iter();
    let (reach, reach_report) = reach.ok_or_else(|| ExperimentError::Argument("no reach cue".into()))??;
    cue.learner.set_frozen(true);
    // The on-line log already holds the training episodes; the test phase is appended to it,
    // each object's conditions in the order of TEST_CONDITIONS (then `exhaustive`).
    progress.start("test", run.test, 0);
    let mut test_recs: Vec<EpisodeRecord> = Vec::with_capacity(5 * run.test.min(1 << 16) as usize);
    let mut test_images = Vec::new();
    ordered_par_map(
        0..run.test,
        |i| cued_records(test_p, &cue, &reach, i),
        |_, ([cued, vision], trial)| {
            let mut recs = fixed.next().unwrap_or_default();
            let at = recs.len().min(2);
            recs.insert(at, vision);
            recs.insert(at, cued);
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
    let mut names: Vec<&str> = TEST_CONDITIONS.to_vec();
    if run.ceiling {
        names.push(EXHAUSTIVE);
    }
    let tests: Vec<ConditionGroup<'_>> = names.iter().map(|n| group(n, &test_recs)).collect();
    let mut groups: Vec<ConditionGroup<'_>> = names.iter().map(|n| group(n, &test_recs)).collect();
    groups.push(group(ONLINE, &train_records));
    let curves = [group(ONLINE, &train_records)];
    let all: Vec<EpisodeRecord> = train_records.iter().chain(&test_recs).cloned().collect();
    let timing = timing_summary(&all, t0.elapsed().as_secs_f64());
    let mut notes = oracle_notes(&test_recs);
    let as_json = |p: &Pipeline<'_>| p.scene.identity_text().unwrap_or_default();
    if as_json(train_p) != as_json(test_p) {
        notes.push(format!(
            "trained under scene \"{}\", tested under scene \"{}\" with other settings (--train-scene or --test-set); \
             learner.json and the on-line rows are the training scene's",
            train_p.scene.name, test_p.scene.name
        ));
    }
    let reach_json = reach_report.as_ref().and_then(|r| serde_json::to_value(r).ok());
    let extras = ReportExtras { learner: Some(learner_summary(&cue)), notes, reach: reach_json };
    let summary = write_reports(out, &groups, &tests, &curves, &test_p.scene.metrics, timing, extras)?;
    let mut shown = test_images;
    shown.extend(examples);
    write_features_png(test_p, &cue, &shown, out)?;
    Ok(summary)
}

/// The oracle's category rule covers the papers' categories only: say so when others were tested.
fn oracle_notes(test_recs: &[EpisodeRecord]) -> Vec<String> {
    let mut novel: Vec<&str> = test_recs
        .iter()
        .filter(|r| r.condition == "oracle" && !Category::PAPERS.contains(&r.object))
        .map(|r| r.object.name())
        .collect();
    novel.sort_unstable();
    novel.dedup();
    if novel.is_empty() {
        return Vec::new();
    }
    vec![format!(
        "oracle: its category rule is defined for cube, triangle and cylinder only; on {} it grasps \
         with two fingers at a random azimuth (compare --ceiling measures the reachable ceiling instead)",
        novel.join(", ")
    )]
}

fn group<'a>(name: &str, recs: &'a [EpisodeRecord]) -> ConditionGroup<'a> {
    ConditionGroup { name: name.to_string(), records: recs.iter().filter(|r| r.condition == name).collect() }
}
