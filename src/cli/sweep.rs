//! `preshape sweep plan | run | merge`: the command line of parameter studies.

use std::path::PathBuf;

use clap::{Subcommand, ValueEnum};
use preshape::experiment::sweep::{
    self, GridKey, Protocol, SweepError, SweepPlan, SweepRequest, TaskEvent, TaskOutcome,
};

use super::output::line;
use super::CliError;

/// The protocol a sweep's tasks run.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum ProtocolArg {
    /// `compare` (training, then the four test conditions on the same objects).
    Compare,
    /// `learn` (on-line learning episodes).
    Learn,
}

/// The sweep subcommands.
#[derive(Debug, Subcommand)]
pub enum SweepCommand {
    /// Write DIR/plan.json and DIR/sweep.sbatch (a Slurm job array) for a grid of scene keys × seeds.
    Plan {
        /// A swept scene key and its values, KEY=V1,V2,… (repeatable: the Cartesian product).
        #[arg(long = "grid", value_name = "KEY=V1,V2,...", required = true)]
        grid: Vec<String>,
        /// Seeds of every grid point: A..B (inclusive) or one seed.
        #[arg(long, value_name = "A..B")]
        seeds: String,
        /// The protocol of every task.
        #[arg(long, value_enum, default_value = "compare")]
        protocol: ProtocolArg,
        /// compare: on-line training episodes [default: 300].
        #[arg(long, value_parser = super::super::episodes)]
        train: Option<u64>,
        /// compare: test objects [default: 200].
        #[arg(long, value_parser = super::super::episodes)]
        test: Option<u64>,
        /// learn: episodes [default: 400].
        #[arg(long, value_parser = super::super::episodes)]
        episodes: Option<u64>,
        /// The sweep folder.
        #[arg(long)]
        out: PathBuf,
    },
    /// Run task K into DIR/tasks/K (K from $SLURM_ARRAY_TASK_ID when --task is absent), or
    /// with --all every task that is not complete.
    Run {
        /// The sweep folder.
        dir: PathBuf,
        /// The task index.
        #[arg(long, conflicts_with = "all")]
        task: Option<usize>,
        /// Run every task that is not complete, on this machine.
        #[arg(long)]
        all: bool,
        /// With --all: tasks run at once (each on --threads threads, default 1).
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u16).range(1..=256))]
        jobs: u16,
    },
    /// Merge the complete tasks into DIR/sweep.csv, DIR/sweep.png and DIR/summary.json.
    Merge {
        /// The sweep folder.
        dir: PathBuf,
    },
}

/// What the global options held that a sweep command needs to know.
pub struct Globals {
    /// `--scene`.
    pub scene: Option<PathBuf>,
    /// `--set`, in order.
    pub sets: Vec<String>,
    /// `--urdf`.
    pub urdf: Option<PathBuf>,
    /// `--threads`.
    pub threads: Option<u16>,
}

/// Runs one sweep subcommand.
pub fn run(command: SweepCommand, g: Globals) -> Result<(), CliError> {
    match command {
        SweepCommand::Plan { grid, seeds, protocol, train, test, episodes, out } => {
            let protocol = protocol_of(protocol, train, test, episodes)?;
            plan(&grid, &seeds, protocol, &out, g)
        }
        SweepCommand::Run { dir, task, all, jobs } => run_tasks(&dir, task, all, jobs, &g),
        SweepCommand::Merge { dir } => merge(&dir, &g),
    }
}

/// The protocol of `sweep plan`'s options; options of the other protocol are refused.
fn protocol_of(
    protocol: ProtocolArg,
    train: Option<u64>,
    test: Option<u64>,
    episodes: Option<u64>,
) -> Result<Protocol, CliError> {
    Ok(match protocol {
        ProtocolArg::Compare if episodes.is_some() => {
            return Err(arg("--episodes belongs to --protocol learn; compare takes --train and --test"))
        }
        ProtocolArg::Learn if train.is_some() || test.is_some() => {
            return Err(arg("--train and --test belong to --protocol compare; learn takes --episodes"))
        }
        ProtocolArg::Compare => Protocol::Compare { train: train.unwrap_or(300), test: test.unwrap_or(200) },
        ProtocolArg::Learn => Protocol::Learn { episodes: episodes.unwrap_or(400) },
    })
}

/// `sweep plan`.
fn plan(grid: &[String], seeds: &str, protocol: Protocol, out: &std::path::Path, g: Globals) -> Result<(), CliError> {
    let grid = grid.iter().map(|s| GridKey::parse(s)).collect::<Result<Vec<_>, _>>()?;
    let executable = std::env::current_exe().map_err(|e| arg(&format!("the preshape executable: {e}")))?;
    let req = SweepRequest {
        grid,
        seeds: sweep::parse_seeds(seeds)?,
        protocol,
        scene: g.scene,
        sets: g.sets,
        urdf: g.urdf,
        executable,
    };
    let plan = sweep::make_plan(&req)?;
    sweep::write_plan(out, &plan)?;
    line(&format!(
        "planned {} tasks ({} grid points x {} seeds) in {}\n  here:  preshape sweep run {} --all --jobs 2\n  Slurm: sbatch {}\n  then:  preshape sweep merge {}",
        plan.tasks.len(),
        plan.points(),
        plan.seeds.len(),
        out.display(),
        out.display(),
        out.join(sweep::sbatch::SBATCH_FILE).display(),
        out.display()
    ))
}

/// `sweep run`.
fn run_tasks(dir: &std::path::Path, task: Option<usize>, all: bool, jobs: u16, g: &Globals) -> Result<(), CliError> {
    plan_only_options(g)?;
    let plan = SweepPlan::load(dir)?;
    if all {
        let threads = g.threads.unwrap_or(1) as usize;
        let (mut ran, mut skipped, mut busy) = (0, 0, 0);
        let mut print_err = None;
        let result = sweep::run_all(dir, &plan, jobs as usize, threads, &mut |e| {
            let text = match e {
                TaskEvent::Skipped(id) => {
                    skipped += 1;
                    format!("task {id}: complete, skipped")
                }
                TaskEvent::Busy(id) => {
                    busy += 1;
                    format!("task {id}: in use by another runner, left to it")
                }
                TaskEvent::Finished { id, wall_s } => {
                    ran += 1;
                    format!("task {id}: done in {wall_s:.1} s ({})", describe(&plan, *id))
                }
                TaskEvent::Failed { id, error } => format!("task {id}: FAILED: {error}"),
            };
            if let Err(e) = line(&text) {
                print_err.get_or_insert(e);
            }
        });
        if let Some(e) = print_err {
            return Err(e);
        }
        line(&format!("{ran} ran, {skipped} already complete, {busy} left to other runners"))?;
        result.map_err(CliError::from)
    } else {
        let id = match task {
            Some(k) => k,
            None => std::env::var("SLURM_ARRAY_TASK_ID")
                .ok()
                .and_then(|v| v.trim().parse().ok())
                .ok_or_else(|| arg("give --task K or --all (or run inside a Slurm job array)"))?,
        };
        match sweep::run_task(dir, &plan, id)? {
            TaskOutcome::Ran { wall_s } => line(&format!("task {id}: done in {wall_s:.1} s ({})", describe(&plan, id))),
            TaskOutcome::Complete => line(&format!("task {id}: complete, skipped")),
        }
    }
}

/// `sweep merge`.
fn merge(dir: &std::path::Path, g: &Globals) -> Result<(), CliError> {
    plan_only_options(g)?;
    let s = sweep::merge(dir)?;
    let merged = s.tasks - s.missing.len() - s.failed.len();
    line(&format!("merged {merged} of {} tasks into {} grid points", s.tasks, s.points.len()))?;
    if !s.missing.is_empty() {
        line(&format!("missing (not run or not finished): tasks {}", ids(&s.missing)))?;
    }
    if !s.failed.is_empty() {
        line(&format!("failed (see tasks/K/failed.txt): tasks {}", ids(&s.failed)))?;
    }
    let keys: Vec<&str> = s.grid.iter().map(|g| g.key.as_str()).collect();
    line(&format!(
        "{:<28} {:<10} {:>6} {:>22}  {}",
        keys.join(" "),
        "condition",
        "n",
        "good rate [95% seeds]",
        "paired"
    ))?;
    for p in &s.points {
        for (name, c) in &p.conditions {
            let m = &c.metrics["good_rate"];
            let ci = m.seed_ci.map_or("-".into(), |c| format!("[{:.3}, {:.3}]", c[0], c[1]));
            let paired = match (&p.paired, name.as_str()) {
                (Some(t), "cued") => format!("vs {}: p = {:.3}", t.against, t.p_value),
                _ => String::new(),
            };
            line(&format!(
                "{:<28} {:<10} {:>6} {:>6} {:>15}  {}",
                p.values.join(" "),
                name,
                c.n,
                m.mean.map_or("-".into(), |v| format!("{v:.3}")),
                ci,
                paired
            ))?;
        }
    }
    line(&format!("wrote sweep.csv, sweep.png and summary.json in {}", dir.display()))
}

fn arg(text: &str) -> CliError {
    CliError::Sweep(SweepError::Argument(text.to_string()))
}

/// `sweep run` and `merge` read the scene, overrides and hand model from the plan.
fn plan_only_options(g: &Globals) -> Result<(), CliError> {
    if g.scene.is_some() || !g.sets.is_empty() || g.urdf.is_some() {
        return Err(arg(
            "--scene, --set and --urdf belong to `sweep plan`; run and merge read them from DIR/plan.json",
        ));
    }
    Ok(())
}

fn describe(plan: &SweepPlan, id: usize) -> String {
    let t = &plan.tasks[id];
    let mut parts: Vec<String> = plan.grid.iter().zip(&t.values).map(|(g, v)| format!("{}={v}", g.key)).collect();
    parts.push(format!("seed {}", t.seed));
    parts.join(", ")
}

fn ids(v: &[usize]) -> String {
    v.iter().map(|i| i.to_string()).collect::<Vec<_>>().join(", ")
}
