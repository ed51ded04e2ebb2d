//! Running a sweep's tasks: one into `DIR/tasks/K/`, or every missing one on this machine
//! (docs/sweeps.md). A task is idempotent: `task.json` is written last, atomically, with the
//! fingerprint of everything that determines the outputs; a task whose `task.json` matches the
//! plan is complete and skipped, any other is run again from the start. The task folder's lock
//! keeps two runners (two array jobs, or `--all` beside a cluster job) out of one task.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::error::SweepError;
use super::plan::{Protocol, SweepPlan, Task};
use crate::experiment::compare::{run_compare, CompareRun};
use crate::experiment::inputs::load_scene;
use crate::experiment::online::{run_learn, Checkpoints};
use crate::experiment::output::{
    fingerprint, read_jsonl_prefix, write_atomic, write_json_atomic, OutLock, OutputError, RUN_FILES,
};
use crate::experiment::record::EpisodeRecord;
use crate::experiment::{setup, ExperimentError, Silent};

/// The folder of the task folders.
pub const TASKS_DIR: &str = "tasks";
/// Written last into a task folder: the task is complete.
pub const DONE_FILE: &str = "task.json";
/// Written into a task folder whose protocol failed: the error.
pub const FAILED_FILE: &str = "failed.txt";

/// `task.json`: which task this folder completed, under which plan.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TaskDone {
    /// The task index.
    pub id: usize,
    /// [`Task::identity`] of the task that was run.
    pub identity: String,
    /// Wall time of the protocol (s).
    pub wall_s: f64,
}

/// The folder of task `id` in sweep folder `dir`.
pub fn task_dir(dir: &Path, id: usize) -> PathBuf {
    dir.join(TASKS_DIR).join(id.to_string())
}

/// Whether task `task`'s folder holds its complete outputs for this plan (see
/// [`complete_records`]).
pub fn is_complete(dir: &Path, plan: &SweepPlan, task: &Task) -> bool {
    complete_records(dir, plan, task).is_some()
}

/// The episode records of task `task` when its folder holds its complete outputs for this
/// plan: a matching `task.json`, a `summary.json`, and an episode log of exactly the
/// protocol's records (a log damaged after the run makes the task incomplete, so it is run
/// again). `None` otherwise.
pub fn complete_records(dir: &Path, plan: &SweepPlan, task: &Task) -> Option<Vec<EpisodeRecord>> {
    let out = task_dir(dir, task.id);
    let done: TaskDone = serde_json::from_str(&std::fs::read_to_string(out.join(DONE_FILE)).ok()?).ok()?;
    if done.id != task.id || done.identity != task.identity(plan) || !out.join("summary.json").is_file() {
        return None;
    }
    let log = out.join("episodes.jsonl");
    let (records, prefix) = read_jsonl_prefix::<EpisodeRecord>(&log, u64::MAX).ok()?;
    let whole = std::fs::metadata(&log).ok()?.len() == prefix.bytes;
    (whole && records.len() as u64 == plan.protocol.grasps()).then_some(records)
}

/// What became of one task.
#[derive(Debug, Clone, PartialEq)]
pub enum TaskOutcome {
    /// The protocol ran to the end, in `wall_s` seconds.
    Ran {
        /// Wall time (s).
        wall_s: f64,
    },
    /// The folder already held the task's complete outputs.
    Complete,
}

/// Runs task `id` of `plan` into its folder unless it is complete. The protocol uses the
/// current rayon pool (its outputs do not depend on the number of threads).
pub fn run_task(dir: &Path, plan: &SweepPlan, id: usize) -> Result<TaskOutcome, SweepError> {
    let task = plan.task(id)?;
    let out = task_dir(dir, id);
    let mut files = RUN_FILES.to_vec();
    files.extend([DONE_FILE, FAILED_FILE]);
    let _lock = OutLock::acquire_for(&out, &files)?;
    if is_complete(dir, plan, task) {
        return Ok(TaskOutcome::Complete);
    }
    // A partial or stale task starts over: its log is recreated, every other file replaced.
    for f in [DONE_FILE, FAILED_FILE] {
        match std::fs::remove_file(out.join(f)) {
            Err(e) if e.kind() != std::io::ErrorKind::NotFound => return Err(OutputError::io(&out.join(f), e).into()),
            _ => {}
        }
    }
    let t0 = Instant::now();
    let fail = |source: ExperimentError| {
        let text = format!("{source}\n");
        match write_atomic(&out.join(FAILED_FILE), text.as_bytes()) {
            Ok(()) => SweepError::Task { task: id, source },
            Err(e) => e.into(),
        }
    };
    let scene = match checked_inputs(plan, task) {
        Ok(scene) => scene,
        Err(e) => {
            write_atomic(&out.join(FAILED_FILE), format!("{e}\n").as_bytes())?;
            return Err(e);
        }
    };
    let p = setup::pipeline(&scene, plan.urdf.as_deref(), task.seed).map_err(fail)?;
    let result = match plan.protocol {
        Protocol::Compare { train, test } => {
            run_compare(&p, &p, &Silent, CompareRun { train, test, ceiling: false, reach_model: None }, &out)
        }
        Protocol::Learn { episodes } => run_learn(&p, &Silent, episodes, &out, false, Checkpoints::Auto),
    };
    result.map_err(fail)?;
    let wall_s = t0.elapsed().as_secs_f64();
    write_json_atomic(&out.join(DONE_FILE), &TaskDone { id, identity: task.identity(plan), wall_s })?;
    Ok(TaskOutcome::Ran { wall_s })
}

/// The task's scene, loaded once; refused when it (a mesh included) or the hand-model file
/// changed since the plan was made.
fn checked_inputs(plan: &SweepPlan, task: &Task) -> Result<crate::scene::ValidScene, SweepError> {
    let scene = load_scene(plan.scene.as_deref(), &task.sets)?;
    let now = super::plan::scene_fingerprint(&scene)?;
    let changed = |what: &str| {
        SweepError::Argument(format!("task {}: the {what} changed since the plan was made; plan again", task.id))
    };
    if now != task.scene_fingerprint {
        return Err(changed("scene"));
    }
    if let (Some(path), Some(expected)) = (&plan.urdf, &plan.urdf_fingerprint) {
        let bytes = std::fs::read(path).map_err(|e| OutputError::io(path, e))?;
        if fingerprint(&bytes) != *expected {
            return Err(changed("hand model"));
        }
    }
    Ok(scene)
}

/// What `run_all` reports as it goes, on the calling thread.
#[derive(Debug, Clone, PartialEq)]
pub enum TaskEvent {
    /// The task was complete already.
    Skipped(usize),
    /// Another runner holds the task's folder; it is left to that runner.
    Busy(usize),
    /// The task ran.
    Finished {
        /// The task.
        id: usize,
        /// Its wall time (s).
        wall_s: f64,
    },
    /// The task failed (its folder's `failed.txt` holds the error).
    Failed {
        /// The task.
        id: usize,
        /// The error.
        error: String,
    },
}

/// Runs every task of `plan` that is not complete, `jobs` at a time, each in its own pool of
/// `threads_per_task` threads (the model of a job array's one CPU per task), reporting each
/// task to `on_event` as it ends. Fails listing the tasks that failed, after running the rest.
pub fn run_all(
    dir: &Path,
    plan: &SweepPlan,
    jobs: usize,
    threads_per_task: usize,
    on_event: &mut dyn FnMut(&TaskEvent),
) -> Result<(), SweepError> {
    let mut pending = Vec::new();
    for t in &plan.tasks {
        if is_complete(dir, plan, t) {
            on_event(&TaskEvent::Skipped(t.id));
        } else {
            pending.push(t.id);
        }
    }
    let next = AtomicUsize::new(0);
    let (tx, rx) = mpsc::channel::<TaskEvent>();
    let mut failed = Vec::new();
    std::thread::scope(|s| -> Result<(), SweepError> {
        for _ in 0..jobs.clamp(1, pending.len().max(1)) {
            let tx = tx.clone();
            let (next, pending) = (&next, &pending);
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(threads_per_task.max(1))
                .build()
                .map_err(|e| SweepError::Argument(format!("worker threads: {e}")))?;
            s.spawn(move || {
                while let Some(&id) = pending.get(next.fetch_add(1, Ordering::SeqCst)) {
                    let event = match pool.install(|| run_task(dir, plan, id)) {
                        Ok(TaskOutcome::Ran { wall_s }) => TaskEvent::Finished { id, wall_s },
                        Ok(TaskOutcome::Complete) => TaskEvent::Skipped(id),
                        Err(SweepError::Output(OutputError::Locked { .. })) => TaskEvent::Busy(id),
                        Err(e) => TaskEvent::Failed { id, error: e.to_string() },
                    };
                    if tx.send(event).is_err() {
                        return;
                    }
                }
            });
        }
        drop(tx);
        for event in rx {
            if let TaskEvent::Failed { id, .. } = event {
                failed.push(id);
            }
            on_event(&event);
        }
        Ok(())
    })?;
    if failed.is_empty() {
        Ok(())
    } else {
        failed.sort_unstable();
        Err(SweepError::Failed { failed, total: plan.tasks.len() })
    }
}
