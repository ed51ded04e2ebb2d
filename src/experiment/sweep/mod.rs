//! Parameter studies as job arrays (docs/sweeps.md): `plan` expands a grid of scene keys ×
//! seeds into tasks and writes `plan.json` and a Slurm job script; `run` executes tasks into
//! their own folders, idempotently, one at a time or every missing one; `merge` pools the
//! complete tasks into per-point figures with intervals, a paired test and a figure.
pub mod error;
pub mod merge;
pub mod plan;
pub mod run;
pub mod sbatch;
pub mod stats;
pub mod sweep_plot;

pub use error::SweepError;
pub use merge::{merge, SweepSummary};
pub use plan::{make_plan, parse_seeds, GridKey, Protocol, SweepPlan, SweepRequest};
pub use run::{run_all, run_task, TaskEvent, TaskOutcome};
pub use sbatch::write_plan;
