//! `cll sweep DIR --slurm`: a Slurm job-array script that runs a sweep, one array task per
//! shard, each resuming its shard, and the sweep's table once the array is done.

use super::Sweep;
use crate::error::{Error, Result};
use crate::text::shell_word;

/// The script for `sweep` in `tasks` array tasks (default: one per point). `sbatch` runs the
/// array alone; `bash` submits the array and a table job that waits for it.
pub fn slurm_script(sweep: &Sweep, tasks: Option<u64>) -> Result<String> {
    let jobs = sweep.manifest.points.len() as u64 * sweep.manifest.runs;
    let tasks = tasks.unwrap_or(sweep.manifest.points.len() as u64);
    if !(1..=jobs).contains(&tasks) {
        return Err(Error::Usage(format!(
            "--array-size: must be between 1 and {jobs} (the sweep's points × runs), got {tasks}"
        )));
    }
    let dir = shell_word(&sweep.dir.display().to_string());
    let points = sweep.manifest.points.len();
    let runs = sweep.manifest.runs;
    Ok(format!(
        r#"#!/bin/bash
# The sweep in {dir} ({points} points x {runs} runs) as a Slurm job array, one task per shard.
#   bash this-script     submits the array and a job that writes the sweep's table when every task succeeded
#   sbatch this-script   submits the array alone
# A requeued or rerun task continues its shard (--resume). Submit from the folder that holds
# {dir}; cll must be on the path of the jobs.
#SBATCH --job-name=cll-sweep
#SBATCH --array=1-{tasks}
#SBATCH --cpus-per-task=1
#SBATCH --output={dir}/slurm-%A_%a.log
#SBATCH --requeue
set -euo pipefail
if [ -z "${{SLURM_ARRAY_TASK_ID:-}}" ]; then
  array=$(sbatch --parsable "$0")
  table=$(sbatch --parsable --dependency=afterok:"$array" --job-name=cll-sweep-table \
    --output={dir}/slurm-table-%j.log \
    --wrap 'cll sweep {dir} --table > {dir}/table.md')
  echo "submitted array $array and table job $table ({dir}/table.md)"
  exit 0
fi
cll sweep {dir} --shard "$SLURM_ARRAY_TASK_ID/{tasks}" --resume --jobs "${{SLURM_CPUS_PER_TASK:-1}}"
"#
    ))
}
