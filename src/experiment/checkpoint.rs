//! The checkpoint of an on-line run (`learner.json`) and the rules that make resuming safe.
//!
//! Crash safety. `learner.json` records how many lines of `episodes.jsonl` it covers, with
//! their byte length and hash; it is replaced atomically and only after the lines it covers
//! were written. A fresh run writes a checkpoint of 0 episodes *before* it truncates the log.
//! So whenever the process is killed, the checkpoint on disk covers a prefix of the log (the
//! log may hold more, torn or not), and `--resume` cuts the log back to that prefix in place
//! and replays, deterministically, the episodes after it. A log shorter than its checkpoint, or
//! one whose covered lines changed, cannot come from a kill and is refused. The checkpoint also
//! records the run's identity — seed, a fingerprint of the resolved scene (after `--set`) and
//! of the hand model — and a resume under another identity is refused, naming what differs.

use std::path::Path;

use serde::{Deserialize, Serialize};

use super::episode::Pipeline;
use super::error::{ExperimentError, ResumeError};
use super::output::{fingerprint, read_jsonl_prefix, write_json_compact_atomic, LogHash, LogPrefix};
use super::record::{EpisodeRecord, ONLINE};
use crate::learn::{LearnerParams, VisualLearner};
use crate::vision::Feature;

/// Least wall time between two checkpoints of the learner (s) when no
/// `--checkpoint-every` is given. Checkpoint timing does not affect results: a
/// resumed run repeats, deterministically, every episode after the last checkpoint.
const CHECKPOINT_SECONDS: f64 = 2.0;

/// Without `--checkpoint-every`, a checkpoint also waits until the episodes since the
/// last one, times this many bytes, reach the last checkpoint's size: the checkpoints of
/// a run then write about this many bytes per episode in all (8 KiB against the log's
/// ≈ 0.7 KB per episode), whatever the state's size, and a killed run repeats at most
/// size / 8 KiB episodes (≈ 400 for a 3 MB state).
const CHECKPOINT_BYTES_PER_EPISODE: u64 = 8 * 1024;

/// Without `--checkpoint-every`, the wall time between two checkpoints is also at least
/// this many times the last one took to encode, write and sync (≤ 5 % of the run).
const CHECKPOINT_TIME_FACTOR: f64 = 20.0;

/// When the default checkpoint policy (no `--checkpoint-every`) saves next.
#[derive(Debug, Clone, Copy)]
pub struct CheckpointPolicy {
    /// Episodes covered by the last checkpoint.
    pub episodes: u64,
    /// Its size in bytes.
    pub bytes: u64,
    /// When it was written.
    pub at: std::time::Instant,
    /// How long it took (s).
    pub took: f64,
}

impl CheckpointPolicy {
    /// Whether a checkpoint is due after `done` episodes.
    pub fn due(&self, done: u64) -> bool {
        let wait = CHECKPOINT_SECONDS.max(CHECKPOINT_TIME_FACTOR * self.took);
        self.at.elapsed().as_secs_f64() >= wait
            && done.saturating_sub(self.episodes).saturating_mul(CHECKPOINT_BYTES_PER_EPISODE) >= self.bytes
    }
}

/// The checkpoint format written by this version (3: compact JSON, occurrence records packed,
/// see `learn::codec`; 4: the learner's rules as named modes, see `learn::modes`).
pub const CHECKPOINT_VERSION: u32 = 4;

/// Who a run is: what a resume must match.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunIdentity {
    /// The run seed.
    pub seed: u64,
    /// The scene's name.
    pub scene: String,
    /// FNV-1a hash of the resolved scene's canonical JSON serialisation.
    pub scene_fingerprint: String,
    /// The resolved scene (after `--set`), to name the keys that differ.
    pub scene_values: serde_json::Value,
    /// Where the hand model came from.
    pub hand: String,
    /// FNV-1a hash of the parsed hand model's JSON serialisation.
    pub hand_fingerprint: String,
}

impl RunIdentity {
    /// The identity of a pipeline's run.
    pub fn of(p: &Pipeline<'_>) -> Result<Self, ExperimentError> {
        let what = "the run identity";
        let scene_values = serde_json::to_value(p.scene).map_err(|source| ExperimentError::Encode { what, source })?;
        let mut scene_text =
            serde_json::to_string(&scene_values).map_err(|source| ExperimentError::Encode { what, source })?;
        if !p.scene.objects.meshes.is_empty() {
            // The meshes' geometry is not in the scene's serialisation; an edited file must count.
            let meshes = serde_json::to_string(&p.scene.objects.meshes)
                .map_err(|source| ExperimentError::Encode { what, source })?;
            scene_text.push_str(&meshes);
        }
        let hand_text =
            serde_json::to_string(&p.hand.robot).map_err(|source| ExperimentError::Encode { what, source })?;
        Ok(Self {
            seed: p.seed,
            scene: p.scene.name.clone(),
            scene_fingerprint: fingerprint(scene_text.as_bytes()),
            scene_values,
            hand: p.hand.source.clone(),
            hand_fingerprint: fingerprint(hand_text.as_bytes()),
        })
    }
}

/// `learner.json`: the learner's complete state after `episodes_done` episodes.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Checkpoint<L = VisualLearner<Feature>> {
    /// The format version ([`CHECKPOINT_VERSION`]).
    pub version: u32,
    /// The run this state belongs to.
    #[serde(flatten)]
    pub identity: RunIdentity,
    /// Episodes already learned from.
    pub episodes_done: u64,
    /// Lines of `episodes.jsonl` the state covers.
    pub log_lines: u64,
    /// Their length in bytes.
    pub log_bytes: u64,
    /// Their FNV-1a hash.
    pub log_hash: String,
    /// The learner.
    pub learner: L,
}

/// Writes the checkpoint (compact JSON); returns its size in bytes.
pub fn save(
    out: &Path,
    id: &RunIdentity,
    learner: &VisualLearner<Feature>,
    done: u64,
    log: &LogPrefix,
) -> Result<u64, ExperimentError> {
    let cp = Checkpoint {
        version: CHECKPOINT_VERSION,
        identity: id.clone(),
        episodes_done: done,
        log_lines: log.lines,
        log_bytes: log.bytes,
        log_hash: log.hash.hex(),
        learner,
    };
    Ok(write_json_compact_atomic(&out.join("learner.json"), &cp)?)
}

/// Dotted keys of `a` and `b` whose values differ, each with both values.
fn differences(a: &serde_json::Value, b: &serde_json::Value, key: &str, out: &mut Vec<String>) {
    use serde_json::Value;
    match (a, b) {
        (Value::Object(x), Value::Object(y)) => {
            let keys: std::collections::BTreeSet<&String> = x.keys().chain(y.keys()).collect();
            for k in keys {
                let sub = if key.is_empty() { k.clone() } else { format!("{key}.{k}") };
                differences(x.get(k).unwrap_or(&Value::Null), y.get(k).unwrap_or(&Value::Null), &sub, out);
            }
        }
        _ if a != b => out.push(format!("{key} = {a} there, {b} now")),
        _ => {}
    }
}

fn check_identity(cp: &RunIdentity, now: &RunIdentity, out: &Path) -> Result<(), ResumeError> {
    let mismatch = |what: String| ResumeError::Mismatch { out: out.display().to_string(), what };
    if cp.seed != now.seed {
        return Err(mismatch(format!("--seed {}, not {}", cp.seed, now.seed)));
    }
    if cp.scene_fingerprint != now.scene_fingerprint {
        let mut diffs = Vec::new();
        differences(&cp.scene_values, &now.scene_values, "", &mut diffs);
        let shown = diffs.len().min(6);
        let more = if diffs.len() > shown { format!(" and {} more", diffs.len() - shown) } else { String::new() };
        let list =
            if diffs.is_empty() { "its recorded values are damaged".to_string() } else { diffs[..shown].join("; ") };
        return Err(mismatch(format!(
            "another scene (\"{}\" there, \"{}\" now, with --set applied): {list}{more}",
            cp.scene, now.scene
        )));
    }
    if cp.hand_fingerprint != now.hand_fingerprint {
        return Err(mismatch(format!("another hand model ({} there, {} now)", cp.hand, now.hand)));
    }
    Ok(())
}

/// Reads and checks the state in `out` for a resume to `episodes` episodes of the scene whose
/// learner parameters are `params`; returns it with the log's covered records and prefix.
pub fn load_state(
    out: &Path,
    id: &RunIdentity,
    params: &LearnerParams,
    episodes: u64,
) -> Result<(Checkpoint, Vec<EpisodeRecord>, LogPrefix), ExperimentError> {
    let learner_path = out.join("learner.json");
    let log_path = out.join("episodes.jsonl");
    let unreadable = |reason: String| ResumeError::Unreadable { file: learner_path.display().to_string(), reason };
    let text = std::fs::read_to_string(&learner_path).map_err(|e| unreadable(e.to_string()))?;
    let version: serde_json::Value = serde_json::from_str(&text).map_err(|e| unreadable(e.to_string()))?;
    match version.get("version").and_then(serde_json::Value::as_u64) {
        Some(v) if v == CHECKPOINT_VERSION as u64 => {}
        v => {
            return Err(unreadable(format!(
                "checkpoint format {} is not {CHECKPOINT_VERSION} (written by another preshape version); start afresh without --resume",
                v.map_or("unknown".into(), |v| v.to_string())
            ))
            .into())
        }
    }
    let cp: Checkpoint = serde_json::from_value(version).map_err(|e| unreadable(e.to_string()))?;
    check_identity(&cp.identity, id, out)?;
    // The scene's learner parameters were checked; the state's must be exactly those.
    if cp.learner.params != *params {
        return Err(unreadable("its learner parameters are not the scene's [learner] (edited?)".into()).into());
    }
    if episodes < cp.episodes_done {
        return Err(
            ResumeError::Shrink { out: out.display().to_string(), done: cp.episodes_done, asked: episodes }.into()
        );
    }
    let inconsistent = |reason: String| ResumeError::Inconsistent { log: log_path.display().to_string(), reason };
    if cp.log_lines != cp.episodes_done {
        return Err(unreadable(format!("covers {} log lines for {} episodes", cp.log_lines, cp.episodes_done)).into());
    }
    let (records, prefix) = if cp.log_lines == 0 && !log_path.exists() {
        (Vec::new(), LogPrefix { lines: 0, bytes: 0, hash: LogHash::new() })
    } else {
        read_jsonl_prefix::<EpisodeRecord>(&log_path, cp.log_lines)?
    };
    if prefix.lines < cp.log_lines {
        return Err(inconsistent(format!(
            "holds {} complete episodes, but learner.json covers {}",
            prefix.lines, cp.log_lines
        ))
        .into());
    }
    if prefix.bytes != cp.log_bytes || prefix.hash.hex() != cp.log_hash {
        return Err(inconsistent(format!(
            "its first {} episodes are not those learner.json covers (edited, or written by another run)",
            cp.log_lines
        ))
        .into());
    }
    if let Some((i, _)) =
        records.iter().enumerate().find(|(i, r)| r.condition != ONLINE || r.episode != *i as u64 || r.seed != id.seed)
    {
        return Err(inconsistent(format!("line {} is not on-line episode {i} of seed {}", i + 1, id.seed)).into());
    }
    Ok((cp, records, prefix))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The default policy writes about `CHECKPOINT_BYTES_PER_EPISODE` per episode: a 1 MB
    /// state waits 123 episodes, a 1 kB one only for the clock.
    #[test]
    fn checkpoints_wait_for_their_byte_budget_and_the_clock() {
        let past = std::time::Instant::now() - std::time::Duration::from_secs(60);
        let p = CheckpointPolicy { episodes: 100, bytes: 1_000_000, at: past, took: 0.01 };
        assert!(!p.due(222) && p.due(223));
        let small = CheckpointPolicy { bytes: 1000, ..p };
        assert!(small.due(101));
        let now = CheckpointPolicy { at: std::time::Instant::now(), ..small };
        assert!(!now.due(1000), "no two checkpoints within CHECKPOINT_SECONDS");
        let slow =
            CheckpointPolicy { at: std::time::Instant::now() - std::time::Duration::from_secs(10), took: 1.0, ..small };
        assert!(!slow.due(1000), "a checkpoint that took 1 s waits 20 s");
    }

    #[test]
    fn differences_name_the_dotted_keys() {
        let a = serde_json::json!({"render": {"width": 64, "noise_sigma": 0.02}, "name": "x"});
        let b = serde_json::json!({"render": {"width": 64, "noise_sigma": 0.03}, "name": "x"});
        let mut d = Vec::new();
        differences(&a, &b, "", &mut d);
        assert_eq!(d, vec!["render.noise_sigma = 0.02 there, 0.03 now"]);
    }
}
