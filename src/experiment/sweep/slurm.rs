//! `cll sweep DIR --slurm`: a Slurm job-array script that runs a sweep, one array task per
//! shard, each resuming its shard, and the sweep's table once the array is done.
//!
//! The folder's name lands in several kinds of place: a command's word, a command passed as one
//! word to `sbatch --wrap`, a comment, a `#SBATCH` line, and Slurm's file name patterns. Each is
//! written by [`text::shell`] for its place, and a name that cannot be written safely in one of
//! them (a control character, a backslash) is refused before anything is written.

use super::Sweep;
use crate::error::{Error, Result};
use crate::text::{self, Shell, Unscriptable};

/// The script for `sweep` in `tasks` array tasks (default: one per point). `sbatch` runs the
/// array alone; `bash` submits the array and a table job that waits for it.
pub(crate) fn slurm_script(sweep: &Sweep, tasks: Option<u64>) -> Result<String> {
    let points = sweep.manifest.points.len() as u64;
    let runs = sweep.manifest.runs;
    let jobs = points.checked_mul(runs).ok_or_else(|| {
        Error::Usage(format!("the sweep's {points} points × {runs} runs are more jobs than can be counted"))
    })?;
    let tasks = tasks.unwrap_or(points);
    if !(1..=jobs).contains(&tasks) {
        return Err(Error::Usage(format!(
            "--array-size: must be between 1 and {jobs} (the sweep's points × runs), got {tasks}"
        )));
    }
    let name = sweep.dir.display().to_string();
    let refuse = |why: Unscriptable| {
        Error::Usage(format!("{}: {why}; --slurm needs a folder name a script can carry", text::clean(&name)))
    };
    // A name that starts with `-` would be read as an option.
    let dir = if name.starts_with('-') { format!("./{name}") } else { name.clone() };
    let word = text::shell(&dir, Shell::Word).map_err(refuse)?;
    let comment = text::shell(&word, Shell::Comment).map_err(refuse)?;
    let logs = file_pattern(&dir).map_err(refuse)?;
    let array_log = text::shell(&format!("--output={logs}/slurm-%A_%a.log"), Shell::Directive).map_err(refuse)?;
    let table_log = text::shell(&format!("--output={logs}/slurm-table-%j.log"), Shell::Word).map_err(refuse)?;
    // Quoted twice: the words for the table job's shell, then the command for this one.
    let table_command =
        format!("cll sweep {word} --table > {}", text::shell(&format!("{dir}/table.md"), Shell::Word).map_err(refuse)?);
    let wrap = text::shell(&table_command, Shell::Word).map_err(refuse)?;
    Ok(format!(
        r#"#!/bin/bash
# The sweep in {comment} ({points} points x {runs} runs) as a Slurm job array, one task per shard.
#   bash this-script     submits the array and a job that writes the sweep's table when every task succeeded
#   sbatch this-script   submits the array alone
# A requeued or rerun task continues its shard (--resume). Submit from the folder that holds
# {comment}; cll must be on the path of the jobs.
#SBATCH --job-name=cll-sweep
#SBATCH --array=1-{tasks}
#SBATCH --cpus-per-task=1
#SBATCH {array_log}
#SBATCH --requeue
set -euo pipefail
dir={word}
if [ -z "${{SLURM_ARRAY_TASK_ID:-}}" ]; then
  array=$(sbatch --parsable "$0")
  table=$(sbatch --parsable --dependency=afterok:"$array" --job-name=cll-sweep-table \
    {table_log} \
    --wrap {wrap})
  printf '%s\n' "submitted array $array and table job $table ($dir/table.md)"
  exit 0
fi
cll sweep "$dir" --shard "$SLURM_ARRAY_TASK_ID/{tasks}" --resume --jobs "${{SLURM_CPUS_PER_TASK:-1}}"
"#
    ))
}

/// `dir` in a Slurm file name pattern (`--output`): `%` doubled, so that Slurm expands only
/// the script's own `%A`, `%a` and `%j`. A backslash anywhere turns every expansion off, so a
/// name that holds one is refused.
fn file_pattern(dir: &str) -> std::result::Result<String, Unscriptable> {
    if dir.contains('\\') {
        return Err(Unscriptable::Backslash);
    }
    Ok(dir.replace('%', "%%"))
}
