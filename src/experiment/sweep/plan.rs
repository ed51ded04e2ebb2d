//! A sweep's plan: the Cartesian product of `--grid` values × seeds, one task per point and
//! seed, each with the full arguments of the protocol it runs (docs/sweeps.md).

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::error::SweepError;
use crate::experiment::inputs::{load_scene, load_scene_settings};
use crate::experiment::output::fingerprint;

/// The plan file in a sweep folder.
pub const PLAN_FILE: &str = "plan.json";
/// Bumped whenever the plan's meaning changes; older plans are refused.
pub const PLAN_VERSION: u32 = 1;
/// The most tasks one plan holds (a typo in `--seeds` cannot ask for millions).
pub const MAX_TASKS: usize = 100_000;

/// The protocol every task runs, with its options.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Protocol {
    /// `compare --train N --test M`.
    Compare {
        /// On-line training episodes.
        train: u64,
        /// Test objects.
        test: u64,
    },
    /// `learn --episodes N`.
    Learn {
        /// On-line episodes.
        episodes: u64,
    },
}

impl Protocol {
    /// The protocol's subcommand and options as command-line words.
    pub fn args(&self) -> Vec<String> {
        match self {
            Self::Compare { train, test } => {
                vec!["compare".into(), "--train".into(), train.to_string(), "--test".into(), test.to_string()]
            }
            Self::Learn { episodes } => vec!["learn".into(), "--episodes".into(), episodes.to_string()],
        }
    }

    /// The grasps one task runs (every test object is grasped under every test condition).
    pub fn grasps(&self) -> u64 {
        match self {
            Self::Compare { train, test } => train + crate::experiment::compare::TEST_CONDITIONS.len() as u64 * test,
            Self::Learn { episodes } => *episodes,
        }
    }
}

/// One swept scene key and its values, in the order given.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct GridKey {
    /// The dotted scene key (`render.noise_sigma`).
    pub key: String,
    /// Its values as `--set` writes them.
    pub values: Vec<String>,
}

impl GridKey {
    /// Parses `KEY=V1,V2,…` (at least one value, none empty).
    pub fn parse(text: &str) -> Result<Self, SweepError> {
        let bad = |reason: &str| SweepError::Argument(format!("--grid {text:?}: {reason}"));
        let (key, values) = text.split_once('=').ok_or_else(|| bad("expected KEY=V1,V2,…"))?;
        let key = key.trim();
        if key.is_empty() {
            return Err(bad("the key is empty"));
        }
        let values: Vec<String> = values.split(',').map(|v| v.trim().to_string()).collect();
        if values.iter().any(String::is_empty) {
            return Err(bad("a value is empty"));
        }
        let mut seen = values.clone();
        seen.sort();
        seen.dedup();
        if seen.len() != values.len() {
            return Err(bad("a value is repeated"));
        }
        Ok(Self { key: key.to_string(), values })
    }
}

/// Parses `--seeds A..B` (inclusive) or a single seed `A`.
pub fn parse_seeds(text: &str) -> Result<Vec<u64>, SweepError> {
    let bad = |reason: String| SweepError::Argument(format!("--seeds {text:?}: {reason}"));
    let num = |s: &str| s.trim().parse::<u64>().map_err(|e| bad(format!("{s:?} is not a seed: {e}")));
    let (a, b) = match text.split_once("..") {
        Some((a, b)) => (num(a)?, num(b)?),
        None => (num(text)?, num(text)?),
    };
    if b < a {
        return Err(bad(format!("the range is empty ({b} < {a})")));
    }
    if b - a >= MAX_TASKS as u64 {
        return Err(bad(format!("more than {MAX_TASKS} seeds")));
    }
    Ok((a..=b).collect())
}

/// What `sweep plan` is asked for, before anything is checked.
#[derive(Debug, Clone)]
pub struct SweepRequest {
    /// The swept keys (at least one).
    pub grid: Vec<GridKey>,
    /// The seeds of every grid point.
    pub seeds: Vec<u64>,
    /// The protocol of every task.
    pub protocol: Protocol,
    /// The scene file (the embedded default when `None`).
    pub scene: Option<PathBuf>,
    /// `--set` overrides common to every task (the grid's come after them).
    pub sets: Vec<String>,
    /// The hand model (the embedded one when `None`).
    pub urdf: Option<PathBuf>,
    /// The `preshape` executable the job script runs.
    pub executable: PathBuf,
}

/// One task: a grid point and a seed.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Task {
    /// Task index K: its folder `tasks/K` and its Slurm array index.
    pub id: usize,
    /// Index of its grid point (points in row-major order of the grid keys).
    pub point: usize,
    /// The point's value of each grid key, in key order.
    pub values: Vec<String>,
    /// The run seed.
    pub seed: u64,
    /// Every `--set` of the task: the common ones, then the grid point's.
    pub sets: Vec<String>,
    /// The equivalent stand-alone command (without `--out`).
    pub command: Vec<String>,
    /// Fingerprint of the task's resolved scene: a scene file edited after planning is caught.
    pub scene_fingerprint: String,
}

impl Task {
    /// The fingerprint of everything that determines the task's outputs.
    pub fn identity(&self, plan: &SweepPlan) -> String {
        let key = serde_json::json!({
            "protocol": plan.protocol, "command": self.command, "scene": self.scene_fingerprint,
            "urdf": plan.urdf_fingerprint, "version": PLAN_VERSION,
        });
        fingerprint(key.to_string().as_bytes())
    }
}

/// Rough resources of one task, for the job script's `#SBATCH` lines.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Estimate {
    /// Wall time of one task on one CPU (s), with a safety factor.
    pub task_seconds: u64,
    /// Memory of one task (MB).
    pub memory_mb: u64,
}

/// Seconds per grasp on one CPU of a 2-core 2020s machine, with margin (measured ~0.07–0.1 s
/// per grasp with its rendering, vision and learning; doubled for slower cluster nodes).
const SECONDS_PER_GRASP: f64 = 0.25;
/// The smallest time limit asked of the scheduler (s).
const MIN_TASK_SECONDS: u64 = 600;
/// Memory asked per task (MB): a compare run peaks near 200 MB.
const TASK_MEMORY_MB: u64 = 1024;

/// `plan.json`: everything a runner needs, with no reference to where the plan is stored.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SweepPlan {
    /// [`PLAN_VERSION`] when written.
    pub version: u32,
    /// The protocol of every task.
    pub protocol: Protocol,
    /// The swept keys and values.
    pub grid: Vec<GridKey>,
    /// The seeds of every point.
    pub seeds: Vec<u64>,
    /// The scene file (absolute), `None` for the embedded default.
    pub scene: Option<PathBuf>,
    /// The hand model (absolute), `None` for the embedded one.
    pub urdf: Option<PathBuf>,
    /// Fingerprint of the hand model file, when one is given.
    pub urdf_fingerprint: Option<String>,
    /// The common `--set` overrides.
    pub sets: Vec<String>,
    /// The `preshape` executable the job script runs (absolute).
    pub executable: PathBuf,
    /// Resources of one task.
    pub estimate: Estimate,
    /// Every task, in index order.
    pub tasks: Vec<Task>,
}

/// An absolute form of `path` (relative to the working directory), naming it on failure.
fn absolute(path: &Path, what: &str) -> Result<PathBuf, SweepError> {
    std::fs::canonicalize(path).map_err(|e| SweepError::Argument(format!("{what} {}: {e}", path.display())))
}

/// Checks a request and expands it into a plan: every task's scene is loaded and validated
/// here, so a bad key or value is an error now, not in task 73 on a cluster.
pub fn make_plan(req: &SweepRequest) -> Result<SweepPlan, SweepError> {
    if req.grid.is_empty() {
        return Err(SweepError::Argument("give at least one --grid KEY=V1,V2,…".into()));
    }
    for (i, g) in req.grid.iter().enumerate() {
        if req.grid[..i].iter().any(|h| h.key == g.key) {
            return Err(SweepError::Argument(format!("--grid {}: the key is swept twice", g.key)));
        }
    }
    let too_many = || SweepError::Argument(format!("the plan has more than {MAX_TASKS} tasks"));
    let points = req.grid.iter().try_fold(1usize, |n, g| n.checked_mul(g.values.len())).ok_or_else(too_many)?;
    if points.saturating_mul(req.seeds.len()) > MAX_TASKS {
        return Err(too_many());
    }
    let scene = req.scene.as_deref().map(|p| absolute(p, "--scene")).transpose()?;
    let urdf = req.urdf.as_deref().map(|p| absolute(p, "--urdf")).transpose()?;
    let urdf_fingerprint = match &urdf {
        Some(p) => Some(fingerprint(
            &std::fs::read(p).map_err(|e| SweepError::Argument(format!("--urdf {}: {e}", p.display())))?,
        )),
        None => None,
    };
    let executable = absolute(&req.executable, "the preshape executable")?;
    let mut tasks = Vec::with_capacity(points * req.seeds.len());
    for point in 0..points {
        let values = point_values(&req.grid, point);
        let mut sets = req.sets.clone();
        sets.extend(req.grid.iter().zip(&values).map(|(g, v)| format!("{}={v}", g.key)));
        let settings = load_scene_settings(scene.as_deref(), &sets)?;
        if scene.is_none() && settings.objects.mesh.iter().any(|m| Path::new(m).is_relative()) {
            // Without a scene file they would be found from whatever folder a task starts in.
            return Err(SweepError::Argument(
                "objects.mesh: with the embedded scene give absolute paths (or put the meshes in a --scene file, \
                 whose folder relative paths start from)"
                    .into(),
            ));
        }
        let resolved = load_scene(scene.as_deref(), &sets)?;
        let scene_fingerprint = scene_fingerprint(&resolved)?;
        for &seed in &req.seeds {
            let mut command = req.protocol.args();
            command.extend(["--seed".into(), seed.to_string()]);
            if let Some(s) = &scene {
                command.extend(["--scene".into(), s.display().to_string()]);
            }
            if let Some(u) = &urdf {
                command.extend(["--urdf".into(), u.display().to_string()]);
            }
            for s in &sets {
                command.extend(["--set".into(), s.clone()]);
            }
            let id = tasks.len();
            tasks.push(Task {
                id,
                point,
                values: values.clone(),
                seed,
                sets: sets.clone(),
                command,
                scene_fingerprint: scene_fingerprint.clone(),
            });
        }
    }
    let seconds = (req.protocol.grasps() as f64 * SECONDS_PER_GRASP).ceil() as u64;
    let estimate = Estimate { task_seconds: seconds.max(MIN_TASK_SECONDS), memory_mb: TASK_MEMORY_MB };
    Ok(SweepPlan {
        version: PLAN_VERSION,
        protocol: req.protocol.clone(),
        grid: req.grid.clone(),
        seeds: req.seeds.clone(),
        scene,
        urdf,
        urdf_fingerprint,
        sets: req.sets.clone(),
        executable,
        estimate,
        tasks,
    })
}

/// The fingerprint of a task's resolved scene, meshes included.
pub fn scene_fingerprint(scene: &crate::scene::ValidScene) -> Result<String, SweepError> {
    let text = scene.identity_text().map_err(|e| SweepError::Argument(format!("scene: {e}")))?;
    Ok(fingerprint(text.as_bytes()))
}

/// The values of grid point `point` (row-major: the last key varies fastest).
fn point_values(grid: &[GridKey], mut point: usize) -> Vec<String> {
    let mut values = vec![String::new(); grid.len()];
    for (i, g) in grid.iter().enumerate().rev() {
        values[i] = g.values[point % g.values.len()].clone();
        point /= g.values.len();
    }
    values
}

impl SweepPlan {
    /// The number of grid points (0 for a grid too large to count, which no plan has).
    pub fn points(&self) -> usize {
        self.grid.iter().try_fold(1usize, |n, g| n.checked_mul(g.values.len())).unwrap_or(0)
    }

    /// Reads and checks `DIR/plan.json`.
    pub fn load(dir: &Path) -> Result<Self, SweepError> {
        let path = dir.join(PLAN_FILE);
        let bad = |reason: String| SweepError::Plan { file: path.display().to_string(), reason };
        let text = std::fs::read_to_string(&path).map_err(|e| bad(e.to_string()))?;
        let plan: Self = serde_json::from_str(&text).map_err(|e| bad(e.to_string()))?;
        if plan.version != PLAN_VERSION {
            return Err(bad(format!("plan version {} (this preshape reads {PLAN_VERSION}); plan again", plan.version)));
        }
        if plan.tasks.iter().enumerate().any(|(i, t)| t.id != i || t.point >= plan.points()) {
            return Err(bad("the task list is inconsistent".into()));
        }
        Ok(plan)
    }

    /// The task with index `id`, or a clear error.
    pub fn task(&self, id: usize) -> Result<&Task, SweepError> {
        self.tasks.get(id).ok_or_else(|| {
            SweepError::Argument(format!("--task {id}: the plan has tasks 0 to {}", self.tasks.len().saturating_sub(1)))
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_and_seeds_parse_and_refuse() {
        let g = GridKey::parse("render.noise_sigma=0,0.05, 0.1").unwrap();
        assert_eq!(g.key, "render.noise_sigma");
        assert_eq!(g.values, ["0", "0.05", "0.1"]);
        for bad in ["noise", "=1,2", "k=1,,2", "k=1,1"] {
            assert!(GridKey::parse(bad).is_err(), "{bad}");
        }
        assert_eq!(parse_seeds("3..5").unwrap(), [3, 4, 5]);
        assert_eq!(parse_seeds("7").unwrap(), [7]);
        assert!(parse_seeds("5..3").is_err() && parse_seeds("a..b").is_err() && parse_seeds("0..1000000").is_err());
    }

    #[test]
    fn points_are_row_major_and_tasks_seed_minor() {
        let grid = [
            GridKey { key: "a".into(), values: vec!["1".into(), "2".into()] },
            GridKey { key: "b".into(), values: vec!["x".into(), "y".into(), "z".into()] },
        ];
        assert_eq!(point_values(&grid, 0), ["1", "x"]);
        assert_eq!(point_values(&grid, 2), ["1", "z"]);
        assert_eq!(point_values(&grid, 3), ["2", "x"]);
        assert_eq!(point_values(&grid, 5), ["2", "z"]);
    }

    #[test]
    fn a_plan_checks_every_point_and_names_the_key() {
        let req = |grid: &str| SweepRequest {
            grid: vec![GridKey::parse(grid).unwrap()],
            seeds: vec![1, 2],
            protocol: Protocol::Compare { train: 3, test: 2 },
            scene: None,
            sets: vec!["render.noise_sigma=0.02".into()],
            urdf: None,
            executable: std::env::current_exe().unwrap(),
        };
        let plan = make_plan(&req("hand.fingertip_friction=0.3,0.5")).unwrap();
        assert_eq!(plan.tasks.len(), 4);
        let t = &plan.tasks[3];
        assert_eq!((t.point, t.seed), (1, 2));
        assert_eq!(t.sets, ["render.noise_sigma=0.02", "hand.fingertip_friction=0.5"]);
        assert_eq!(t.command[..5], ["compare", "--train", "3", "--test", "2"]);
        assert_ne!(plan.tasks[0].scene_fingerprint, plan.tasks[2].scene_fingerprint);
        assert_ne!(plan.tasks[0].identity(&plan), plan.tasks[1].identity(&plan));
        let err = make_plan(&req("hand.fingertip_friction=0.3,-4")).unwrap_err().to_string();
        assert!(err.contains("fingertip_friction"), "{err}");
        assert!(make_plan(&req("no.such_key=1")).is_err());
        // A grid whose size overflows is refused before anything is loaded.
        let values: Vec<String> = (0..256).map(|i| i.to_string()).collect();
        let mut big = req("hand.fingertip_friction=0.5");
        big.grid = (0..8).map(|k| GridKey { key: format!("no.k{k}"), values: values.clone() }).collect();
        assert!(make_plan(&big).unwrap_err().to_string().contains("more than"));
    }
}
