//! The `preshape` command line: raw arguments → checked scene → a protocol of
//! `preshape::experiment` → what it returns, printed. The binary owns parsing, printing,
//! progress bars and exit codes (`src/cli/`); the library returns data and typed errors.
//!
//! Exit codes: 0 success, 1 the run failed, 2 bad input (a message names the
//! file, the key and the problem).

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand, ValueEnum};
use preshape::experiment::ExperimentError;
use preshape::learn::FingerClass;

mod cli;

use cli::output;
use cli::progress::Bars;
use cli::CliError;

/// Closed-loop grasping in physics with an online visual learner that pre-shapes each grasp.
#[derive(Debug, Parser)]
#[command(name = "preshape", version, about, propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
    #[command(flatten)]
    common: Common,
}

/// Options every subcommand takes.
#[derive(Debug, Args)]
struct Common {
    /// Scene file (TOML); without it the embedded scenes/default.toml is used.
    #[arg(long, global = true, value_name = "FILE")]
    scene: Option<PathBuf>,
    /// Override a scene key, e.g. --set render.noise_sigma=0.03 (repeatable).
    #[arg(long = "set", global = true, value_name = "KEY=VALUE")]
    set: Vec<String>,
    /// No progress bars.
    #[arg(long, global = true)]
    quiet: bool,
    /// Hand model (URDF); without it the embedded robots/stanford_jpl_hand.urdf is used.
    #[arg(long, global = true, value_name = "FILE")]
    urdf: Option<PathBuf>,
    /// Worker threads, 1 to 1024 (default: all cores).
    #[arg(long, global = true, value_name = "N", value_parser = clap::value_parser!(u16).range(1..=1024))]
    threads: Option<u16>,
}

/// The most episodes (or test objects) a run takes: far more than any
/// experiment needs (10⁷ grasps are days of compute), few enough that a typo
/// cannot ask for an impossible run.
const MAX_EPISODES: u64 = 10_000_000;

fn episodes(s: &str) -> Result<u64, String> {
    let n: u64 = s.parse().map_err(|e| format!("{e}"))?;
    if n > MAX_EPISODES {
        return Err(format!("at most {MAX_EPISODES}, got {n}"));
    }
    Ok(n)
}

#[derive(Debug, Clone, Copy, ValueEnum)]
enum ObjectArg {
    Cube,
    Triangle,
    Cylinder,
    Rectangle,
    Polygon,
    Irregular,
    Mesh,
}

impl From<ObjectArg> for preshape::object::Category {
    fn from(o: ObjectArg) -> Self {
        match o {
            ObjectArg::Cube => Self::Cube,
            ObjectArg::Triangle => Self::Triangle,
            ObjectArg::Cylinder => Self::Cylinder,
            ObjectArg::Rectangle => Self::Rectangle,
            ObjectArg::Polygon => Self::Polygon,
            ObjectArg::Irregular => Self::Irregular,
            ObjectArg::Mesh => Self::Mesh,
        }
    }
}

#[derive(Debug, Subcommand)]
enum Command {
    /// One grasp of one object, printed as JSON.
    Grasp {
        /// Object category.
        #[arg(long, value_enum)]
        object: ObjectArg,
        /// Number of fingers (2 or 3).
        #[arg(long, value_parser = clap::value_parser!(u8).range(2..=3))]
        fingers: u8,
        /// Initial hand azimuth in degrees (random when absent).
        #[arg(long, allow_hyphen_values = true)]
        azimuth: Option<f64>,
        /// Run seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Print the outcome as JSON (the default output is a short summary).
        #[arg(long)]
        json: bool,
        /// Also draw the converged grasp over the overhead view into this PNG.
        #[arg(long, value_name = "PNG")]
        render: Option<PathBuf>,
    },
    /// Blind two- and three-finger grasps of the same objects (conditions haptic2, haptic3).
    Haptic {
        /// Number of objects (at most 10,000,000).
        #[arg(long, default_value_t = 120, value_parser = episodes)]
        episodes: u64,
        /// Run seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output folder.
        #[arg(long, default_value = "out/haptic")]
        out: PathBuf,
    },
    /// On-line learning from empty feature sets (Algorithm 6.2, condition online).
    Learn {
        /// Number of episodes (at most 10,000,000).
        #[arg(long, default_value_t = 400, value_parser = episodes)]
        episodes: u64,
        /// Run seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output folder.
        #[arg(long, default_value = "out/learn")]
        out: PathBuf,
        /// Continue an interrupted run in --out (same scene, --set, --urdf and seed).
        #[arg(long)]
        resume: bool,
        /// Checkpoint the learner every N episodes (default: every 2 s of wall time).
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
        checkpoint_every: Option<u64>,
    },
    /// On-line training, then haptic2 / haptic3 / cued / oracle on the same test objects.
    Compare {
        /// On-line training episodes (at most 10,000,000).
        #[arg(long, default_value_t = 300, value_parser = episodes)]
        train: u64,
        /// Test objects, each grasped under every condition (at most 10,000,000).
        #[arg(long, default_value_t = 200, value_parser = episodes)]
        test: u64,
        /// Run seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output folder.
        #[arg(long, default_value = "out/compare")]
        out: PathBuf,
        /// Also grasp every test object from both classes at metrics.exhaustive_azimuths
        /// azimuths and keep the best (condition exhaustive, the reachable ceiling).
        #[arg(long)]
        ceiling: bool,
        /// Train under this scene (with the --set overrides) and test under --scene.
        #[arg(long, value_name = "FILE")]
        train_scene: Option<PathBuf>,
        /// Override a scene key for the test phase only (after --set; repeatable).
        #[arg(long = "test-set", value_name = "KEY=VALUE")]
        test_set: Vec<String>,
        /// The grasp-point classifier for cued_vision_reach (a reach_model.json of train-reach);
        /// without it one is trained under the training scene first.
        #[arg(long, value_name = "FILE")]
        reach_model: Option<PathBuf>,
    },
    /// Train the grasp-point classifier of the reach cue on synthetic views (Saxena's features,
    /// logistic regression) and measure it on held-out objects.
    TrainReach {
        /// Run seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Output folder (reach_model.json, reach_report.json, reach_maps.png).
        #[arg(long, default_value = "out/reach")]
        out: PathBuf,
    },
    /// Parameter studies: a grid of scene keys x seeds as a Slurm job array (plan), its tasks
    /// (run), pooled with intervals and a paired test (merge).
    Sweep {
        #[command(subcommand)]
        command: cli::sweep::SweepCommand,
    },
    /// Print the resolved scene (defaults, --scene and --set) as a complete scene file.
    Scene,
    /// Overhead views of sampled objects.
    Render {
        /// Object category (random by the scene's mix when absent).
        #[arg(long, value_enum)]
        object: Option<ObjectArg>,
        /// Run seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
        /// Number of images (1 to 1024); more than one are laid out as a contact sheet.
        #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1024))]
        count: u32,
        /// Output PNG.
        #[arg(long, value_name = "PNG")]
        out: PathBuf,
    },
    /// Regenerate the reference pictures of renders/ (one view per category, a
    /// 4x4 contact sheet, a converged grasp, salient points).
    Gallery {
        /// Output folder.
        #[arg(long, default_value = "renders")]
        out: PathBuf,
        /// Run seed.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Salient points of an image, drawn and counted.
    Features {
        /// Input image (PNG, converted to grayscale).
        #[arg(long, value_name = "PNG")]
        image: PathBuf,
        /// Refuse images of more pixels (width x height, read from the header before decoding).
        #[arg(long, value_name = "N", default_value_t = preshape::experiment::inputs::DEFAULT_MAX_PIXELS,
              value_parser = clap::value_parser!(u64).range(1..))]
        max_pixels: u64,
        /// Draw the salient points into this PNG.
        #[arg(long, value_name = "PNG")]
        out: Option<PathBuf>,
        /// Print the counts (and points) as JSON.
        #[arg(long)]
        json: bool,
    },
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    // Every command runs inside one pool of --threads workers (all cores by default), so that
    // work a protocol overlaps (compare's test conditions beside its training) stays within it.
    let pool = rayon::ThreadPoolBuilder::new().num_threads(cli.common.threads.map_or(0, usize::from)).build();
    let result = match pool {
        Ok(pool) => pool.install(|| run(cli)),
        Err(e) => Err(CliError::Threads(e.to_string())),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(CliError::ClosedPipe) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("preshape: error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

fn run(cli: Cli) -> Result<(), CliError> {
    use preshape::experiment::output::{OutLock, RUN_FILES};
    use preshape::experiment::{compare, haptic, inputs, online, setup, tools};
    let c = cli.common;
    if let Command::Sweep { command } = cli.command {
        let globals = cli::sweep::Globals { scene: c.scene, sets: c.set, urdf: c.urdf, threads: c.threads };
        return cli::sweep::run(command, globals);
    }
    let scene = inputs::load_scene(c.scene.as_deref(), &c.set)?;
    let bars = Bars::new(c.quiet);
    let pipeline = |seed| setup::pipeline(&scene, c.urdf.as_deref(), seed);
    let lock = |out: &std::path::Path| OutLock::acquire_for(out, &RUN_FILES).map_err(ExperimentError::from);
    match cli.command {
        Command::Grasp { object, fingers, azimuth, seed, json, render } => {
            let class = if fingers == 3 { FingerClass::Three } else { FingerClass::Two };
            let report = tools::grasp(&pipeline(seed)?, object.into(), class, azimuth, render.as_deref())?;
            if json {
                output::json(&report.json)
            } else {
                output::line(&report.line)
            }
        }
        Command::Haptic { episodes, seed, out } => {
            let p = pipeline(seed)?;
            let _lock = lock(&out)?;
            output::summary(&haptic::run_haptic(&p, &bars, episodes, &out)?, &out)
        }
        Command::Learn { episodes, seed, out, resume, checkpoint_every } => {
            let p = pipeline(seed)?;
            let _lock = lock(&out)?;
            let every = checkpoint_every.map_or(online::Checkpoints::Auto, online::Checkpoints::Every);
            output::summary(&online::run_learn(&p, &bars, episodes, &out, resume, every)?, &out)
        }
        Command::Compare { train, test, seed, out, ceiling, train_scene, test_set, reach_model } => {
            let train_loaded = train_scene.as_deref().map(|f| inputs::load_scene(Some(f), &c.set)).transpose()?;
            let test_loaded = match test_set.is_empty() {
                true => None,
                false => Some(inputs::load_scene(c.scene.as_deref(), &[c.set.as_slice(), &test_set].concat())?),
            };
            let train_p = setup::pipeline(train_loaded.as_ref().unwrap_or(&scene), c.urdf.as_deref(), seed)?;
            let test_p = setup::pipeline(test_loaded.as_ref().unwrap_or(&scene), c.urdf.as_deref(), seed)?;
            let _lock = lock(&out)?;
            let run = compare::CompareRun { train, test, ceiling, reach_model: reach_model.as_deref() };
            output::summary(&compare::run_compare(&train_p, &test_p, &bars, run, &out)?, &out)
        }
        Command::TrainReach { seed, out } => {
            let p = pipeline(seed)?;
            let _lock = lock(&out)?;
            let report = preshape::experiment::reach_run::run_train_reach(&p, &bars, &out)?;
            output::json(&serde_json::to_value(&report).map_err(|e| CliError::Encode(e.to_string()))?)
        }
        Command::Render { object, seed, count, out } => {
            let (w, h) = tools::render(&pipeline(seed)?, object.map(Into::into), count, &out)?;
            output::line(&format!("wrote {} ({w}x{h})", out.display()))
        }
        Command::Sweep { .. } => unreachable!("handled above"),
        Command::Scene => output::line(&preshape::scene::describe::annotated(&scene)),
        Command::Gallery { out, seed } => {
            tools::gallery(&pipeline(seed)?, &out)?;
            output::line(&format!("wrote the gallery into {}", out.display()))
        }
        Command::Features { image, max_pixels, out, json } => {
            let report = tools::features(&scene.vision, &image, max_pixels, out.as_deref())?;
            if json {
                output::json(&report.json)
            } else {
                output::line(&report.line)
            }
        }
    }
}
