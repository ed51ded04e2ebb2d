//! On-line learning (Algorithm 6.2 run truly on-line from empty feature sets):
//! every grasp executed with the learner's recommendation, blind when it has
//! none, and learned from. Checkpointed so an interrupted run can resume and
//! end exactly as an uninterrupted one.

use std::path::Path;

use image::GrayImage;
use serde::{Deserialize, Serialize};

use super::commands::{bad_input, run_err, CommandError, RunOptions};
use super::episode::{Phase, Pipeline};
use super::output::{read_jsonl, write_json_atomic, JsonlWriter};
use super::progress::bar;
use super::record::EpisodeRecord;
use crate::cue::{Cue, VisionSpace, VisualCue};
use crate::learn::VisualLearner;
use crate::rng::Stage;
use crate::vision::Feature;

/// The condition name of on-line learning episodes.
pub const ONLINE: &str = "online";

/// Least wall time between two checkpoints of the learner (s). Checkpoint
/// timing does not affect results: a resumed run repeats, deterministically,
/// every episode after the last checkpoint.
const CHECKPOINT_SECONDS: f64 = 2.0;

/// How many trailing images are kept as examples for `features.png`.
pub const EXAMPLES: usize = 24;

/// `learner.json`: the learner's complete state after `episodes_done` episodes.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The run seed the state belongs to.
    pub seed: u64,
    /// The scene's name.
    pub scene: String,
    /// Episodes already learned from (and logged).
    pub episodes_done: u64,
    /// The learner.
    pub learner: VisualLearner<Feature>,
}

/// The result of an on-line run.
pub struct OnlineRun {
    /// The trained cue.
    pub cue: VisualCue,
    /// All on-line episodes, in order (including resumed ones).
    pub records: Vec<EpisodeRecord>,
    /// The last few overhead images, for drawing learned features.
    pub examples: Vec<GrayImage>,
}

/// A new visual cue for the pipeline's scene and camera.
pub fn new_cue(p: &Pipeline<'_>) -> Result<VisualCue, CommandError> {
    let learner = VisualLearner::new(p.scene.learner.clone()).map_err(|e| bad_input(e.within("learner")))?;
    let space = VisionSpace { params: p.scene.vision.clone(), camera: p.renderer.camera().clone() };
    Ok(VisualCue::new(space, learner))
}

fn save(p: &Pipeline<'_>, out: &Path, cue: &VisualCue, done: u64) -> Result<(), CommandError> {
    let cp =
        Checkpoint { seed: p.seed, scene: p.scene.name.clone(), episodes_done: done, learner: cue.learner.clone() };
    write_json_atomic(&out.join("learner.json"), &cp).map_err(run_err)
}

/// Runs episodes `0..episodes` of on-line learning, logging to `out/episodes.jsonl`
/// and checkpointing to `out/learner.json`; with `resume`, continues from them.
pub fn run_online(
    p: &Pipeline<'_>,
    opts: &RunOptions,
    episodes: u64,
    out: &Path,
    resume: bool,
) -> Result<OnlineRun, CommandError> {
    std::fs::create_dir_all(out).map_err(|e| run_err(format!("{}: {e}", out.display())))?;
    let log_path = out.join("episodes.jsonl");
    let learner_path = out.join("learner.json");
    let (mut cue, mut records, mut log) = if resume && !learner_path.exists() {
        // Killed before the first checkpoint: nothing to keep.
        (new_cue(p)?, Vec::new(), JsonlWriter::create(&log_path).map_err(run_err)?)
    } else if resume {
        let text = std::fs::read_to_string(&learner_path)
            .map_err(|e| bad_input(format!("--resume: {}: {e}", learner_path.display())))?;
        let cp: Checkpoint =
            serde_json::from_str(&text).map_err(|e| bad_input(format!("--resume: {}: {e}", learner_path.display())))?;
        if cp.seed != p.seed {
            return Err(bad_input(format!(
                "--resume: {} was made with --seed {}, not {}",
                out.display(),
                cp.seed,
                p.seed
            )));
        }
        let (mut logged, _) = read_jsonl::<EpisodeRecord>(&log_path).unwrap_or_default();
        logged.retain(|r| r.condition == ONLINE);
        if (logged.len() as u64) < cp.episodes_done {
            return Err(bad_input(format!("--resume: {} holds fewer episodes than learner.json", log_path.display())));
        }
        // Episodes logged after the last checkpoint are run again (deterministically).
        logged.truncate(cp.episodes_done as usize);
        let mut log = JsonlWriter::create(&log_path).map_err(run_err)?;
        for r in &logged {
            log.append(r).map_err(run_err)?;
        }
        let mut cue = new_cue(p)?;
        cue.learner = cp.learner;
        (cue, logged, log)
    } else {
        (new_cue(p)?, Vec::new(), JsonlWriter::create(&log_path).map_err(run_err)?)
    };
    let start = records.len() as u64;
    let mut last_save = std::time::Instant::now();
    let pb = bar(episodes, "learn", opts.quiet);
    pb.set_position(start);
    for i in start..episodes {
        let trial = p.trial(Phase::Train.key(i), None);
        let view = trial.view();
        let decision = cue.recommend(&view, &mut p.rng(trial.key, Stage::Cue));
        let grasp = p.grasp(&trial, &decision.preshape).map_err(run_err)?;
        let learn_ms = cue.observe(&view, &decision, &grasp.observation(), &mut p.rng(trial.key, Stage::Learn));
        let record = p.record(ONLINE, i, &trial, &decision, &grasp, learn_ms);
        log.append(&record).map_err(run_err)?;
        records.push(record);
        if i + 1 == episodes || last_save.elapsed().as_secs_f64() >= CHECKPOINT_SECONDS {
            save(p, out, &cue, i + 1)?;
            last_save = std::time::Instant::now();
        }
        pb.inc(1);
    }
    pb.finish_and_clear();
    if start == episodes {
        save(p, out, &cue, episodes)?;
    }
    // Re-rendered (deterministically) so a resumed run shows the same examples.
    let examples = (episodes.saturating_sub(EXAMPLES as u64)..episodes)
        .map(|i| p.trial(Phase::Train.key(i), None).image)
        .collect();
    Ok(OnlineRun { cue, records, examples })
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
