//! Writing a plan into its folder: `plan.json` and `sweep.sbatch`, the Slurm job-array script
//! whose task K runs `preshape sweep run DIR --task K` (docs/sweeps.md).

use std::path::Path;

use super::error::SweepError;
use super::plan::{SweepPlan, PLAN_FILE};
use super::run::TASKS_DIR;
use crate::experiment::output::{ensure_dir, write_atomic, write_json_atomic, OutputError};

/// The job script in a sweep folder.
pub const SBATCH_FILE: &str = "sweep.sbatch";
/// The folder of the job array's per-task output files.
pub const LOGS_DIR: &str = "logs";

/// `path` quoted for a POSIX shell.
fn shell_quote(path: &Path) -> String {
    format!("'{}'", path.display().to_string().replace('\'', r"'\''"))
}

/// `H:MM:SS` of `seconds`.
fn slurm_time(seconds: u64) -> String {
    format!("{}:{:02}:{:02}", seconds / 3600, seconds / 60 % 60, seconds % 60)
}

/// The job-array script for `plan` stored in the (absolute) folder `dir`.
pub fn sbatch_script(plan: &SweepPlan, dir: &Path) -> String {
    let n = plan.tasks.len();
    let logs = dir.join(LOGS_DIR);
    format!(
        "#!/bin/bash\n\
# A Slurm job array over the {n} tasks of the sweep in {dir}: array task K runs\n\
# `preshape sweep run DIR --task K` into DIR/tasks/K (a finished task is skipped if run again).\n\
#   submit:  sbatch {script}      (sbatch --wait blocks until every task has ended)\n\
#   merge:   preshape sweep merge {dir}\n\
# Edit the #SBATCH lines for your cluster (partition, account, limits). The time and memory\n\
# are estimates from the plan ({grasps} grasps per task). A cluster whose MaxArraySize is\n\
# below {n} takes the array in parts: sbatch --array=0-999 …, then --array=1000-1999 ….\n\
#SBATCH --job-name=preshape-sweep\n\
#SBATCH --array=0-{last}\n\
#SBATCH --ntasks=1\n\
#SBATCH --cpus-per-task=1\n\
#SBATCH --time={time}\n\
#SBATCH --mem={mem}M\n\
#SBATCH --output={logs}/task-%a.out\n\
#SBATCH --error={logs}/task-%a.err\n\
set -euo pipefail\n\
exec {exe} sweep run {qdir} --task \"${{SLURM_ARRAY_TASK_ID}}\" --threads \"${{SLURM_CPUS_PER_TASK:-1}}\" --quiet\n",
        dir = dir.display(),
        script = dir.join(SBATCH_FILE).display(),
        grasps = plan.protocol.grasps(),
        last = n.saturating_sub(1),
        time = slurm_time(plan.estimate.task_seconds),
        mem = plan.estimate.memory_mb,
        logs = logs.display(),
        exe = shell_quote(&plan.executable),
        qdir = shell_quote(dir),
    )
}

/// Writes `plan` into `dir` (created if needed): `plan.json`, `sweep.sbatch`, and the
/// `tasks/` and `logs/` folders. A folder that already holds a different plan is refused
/// (its tasks belong to that plan); the same plan again is a no-op apart from the script.
pub fn write_plan(dir: &Path, plan: &SweepPlan) -> Result<(), SweepError> {
    ensure_dir(dir)?;
    let dir = std::fs::canonicalize(dir).map_err(|e| OutputError::io(dir, e))?;
    let path = dir.join(PLAN_FILE);
    if path.exists() {
        match SweepPlan::load(&dir) {
            Ok(old) if old == *plan => {}
            _ => {
                return Err(SweepError::Argument(format!(
                    "{}: holds another plan; give a new --out or remove the folder",
                    path.display()
                )))
            }
        }
    }
    ensure_dir(&dir.join(TASKS_DIR))?;
    ensure_dir(&dir.join(LOGS_DIR))?;
    write_json_atomic(&path, plan)?;
    write_atomic(&dir.join(SBATCH_FILE), sbatch_script(plan, &dir).as_bytes())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoting_and_times() {
        assert_eq!(shell_quote(Path::new("/a b/it's")), r"'/a b/it'\''s'");
        assert_eq!(slurm_time(3725), "1:02:05");
        assert_eq!(slurm_time(600), "0:10:00");
    }
}
