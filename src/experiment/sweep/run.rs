//! Running a sweep: every point × run this shard owns, in parallel, each line appended to its
//! point's file in run order.

use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};
use std::time::Instant;

use super::Sweep;
use crate::engine::same_prefix;
use crate::error::{Error, Result};
use crate::experiment::batch::{self, Progress, Shard};
use crate::experiment::in_order;
use crate::scenario::MemoryKind;

/// What a sweep did.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct SweepSummary {
    pub(crate) points: usize,
    /// Point × run jobs this shard owns.
    pub(crate) wanted: u64,
    /// Of those, already in the files before (with `--resume`).
    pub(crate) kept: u64,
    pub(crate) written: u64,
    /// Agent-steps simulated (the layers a group of points shares counted once).
    pub(crate) agent_steps: u64,
    pub(crate) seconds: f64,
    /// The groups of points (0-based) forked from one prefix per run.
    pub(crate) forked: Vec<Vec<usize>>,
}

impl SweepSummary {
    /// One line for stderr.
    pub(crate) fn describe(&self, options: &batch::Running) -> String {
        let forked = if self.forked.is_empty() {
            String::new()
        } else {
            let groups: Vec<String> = self.forked.iter().map(|g| point_list(g)).collect();
            format!(
                "; points {} forked at the final layer's start (their earlier layers run once per run)",
                groups.join(" and ")
            )
        };
        format!(
            "{} points; {} runs written, {} kept, of {} in this {}; {:.1} s, {:.2} M agent-steps/s{forked}",
            self.points,
            self.written,
            self.kept,
            self.wanted,
            if options.shard.is_some() { "shard" } else { "sweep" },
            self.seconds,
            self.agent_steps as f64 / self.seconds.max(1e-9) / 1e6,
        )
    }
}

/// Most point files a sweep holds open (and locked) at once, well under the 1024 descriptors a
/// process may have by default: a larger sweep runs a part of its points at a time.
const FILES_AT_ONCE: usize = 500;

/// Runs the sweep's jobs into its folder. Every point file is checked first, then the manifest
/// is written, then each point file this shard writes is locked before it is read (so that
/// nothing else writes it between the reading and the appending). Jobs are made as workers
/// take them, never listed whole. `progress` hears of every finished run of the whole sweep.
pub(crate) fn run_sweep(sweep: &Sweep, options: &batch::Running, progress: &mut Progress<'_>) -> Result<SweepSummary> {
    let runs = sweep.manifest.runs;
    let points = sweep.scenarios.len();
    // Every job index, point × runs + run, fits: the manifest's limits keep the product small.
    (points as u64).checked_mul(runs).ok_or_else(|| {
        Error::Usage(format!("the sweep's {points} points × {runs} runs are more jobs than can be counted"))
    })?;
    let paths: Vec<PathBuf> = (0..points).map(|k| sweep.point_path(k, options.shard)).collect();
    let owned: Vec<u64> = (0..points).map(|k| owned_runs(k, runs, options.shard)).collect();
    for (path, _) in paths.iter().zip(&owned).filter(|(_, n)| **n > 0) {
        check_point_file(path, options.resume)?;
    }
    let groups = prefix_groups(sweep);
    let parts = parts(&groups, &owned);
    sweep.write_manifest()?;
    let owns = |k: usize, run: u64| options.shard.is_none_or(|s| s.includes(k as u64 * runs + run));
    let kept_count = |k: usize, done: &BTreeSet<u64>| done.iter().filter(|&&run| owns(k, run)).count() as u64;
    let wanted: u64 = owned.iter().sum();
    // Run in parts, every file is read first, each under its lock, so that one that is not
    // this sweep's is refused before anything runs (and the kept runs are counted).
    let mut kept_before = None;
    if parts.len() > 1 {
        let mut kept = 0;
        if options.resume {
            for k in (0..points).filter(|&k| owned[k] > 0 && paths[k].exists()) {
                let _lock = batch::open_locked(&paths[k])?;
                kept += kept_count(k, &batch::kept_runs(&sweep.scenarios[k], runs, &paths[k], true)?);
            }
        }
        kept_before = Some(kept);
    }
    let forked = groups.iter().filter(|g| g.len() > 1).cloned().collect();
    let mut summary = SweepSummary { points, wanted, kept: 0, written: 0, agent_steps: 0, seconds: 0.0, forked };
    let start = Instant::now();
    for part in &parts {
        let mut in_part: Vec<usize> = part.iter().flatten().copied().filter(|&k| owned[k] > 0).collect();
        // The files there already first, so that a refused one leaves no new file behind.
        in_part.sort_by_key(|&k| (!paths[k].exists(), k));
        let mut writers: HashMap<usize, std::fs::File> = HashMap::with_capacity(in_part.len());
        let mut kept: HashMap<usize, BTreeSet<u64>> = HashMap::with_capacity(in_part.len());
        for k in in_part {
            writers.insert(k, batch::open_locked(&paths[k])?);
            kept.insert(k, batch::kept_runs(&sweep.scenarios[k], runs, &paths[k], options.resume)?);
        }
        let kept_here = *kept_before.get_or_insert_with(|| kept.iter().map(|(&k, done)| kept_count(k, done)).sum());
        summary.kept = kept_here;
        let total = wanted.saturating_sub(kept_here);
        // One job per run and group: the points of the group this shard owns and still needs.
        let kept = &kept;
        let needs = |k: usize, run: u64| owns(k, run) && kept.get(&k).is_some_and(|done| !done.contains(&run));
        let jobs = (0..runs).flat_map(|run| {
            part.iter().filter_map(move |group| {
                let needed: Vec<usize> = group.iter().copied().filter(|&k| needs(k, run)).collect();
                (!needed.is_empty()).then_some((needed, run))
            })
        });
        let work = |(ks, run): (Vec<usize>, u64)| {
            let (lines, steps) = match ks.as_slice() {
                [k] => batch::record_line(&sweep.scenarios[*k], runs, run).map(|(line, steps)| (vec![line], steps))?,
                _ => {
                    let scenarios: Vec<_> = ks.iter().map(|&k| &sweep.scenarios[k]).collect();
                    batch::forked_lines(&scenarios, runs, run)?
                }
            };
            Ok((ks, lines, steps))
        };
        let most = usize::try_from(total).unwrap_or(usize::MAX);
        in_order::run_lazily_in_order(jobs, most, options.jobs, work, |_, (ks, lines, steps)| {
            for (k, line) in ks.into_iter().zip(lines) {
                let Some(writer) = writers.get_mut(&k) else {
                    return Err(Error::Internal(format!("point {}: its file was not opened", k + 1)));
                };
                batch::append_line(writer, &paths[k], &line)?;
                summary.written += 1;
            }
            summary.agent_steps += steps;
            progress(summary.written, total, summary.agent_steps, start.elapsed().as_secs_f64());
            Ok(())
        })?;
    }
    summary.seconds = start.elapsed().as_secs_f64();
    Ok(summary)
}

/// The groups of points cut into parts of at most [`FILES_AT_ONCE`] points this shard writes,
/// in order; a group larger than that is cut too (each piece forks from a prefix of its own,
/// which changes no record).
fn parts(groups: &[Vec<usize>], owned: &[u64]) -> Vec<Vec<Vec<usize>>> {
    let mut parts: Vec<Vec<Vec<usize>>> = vec![Vec::new()];
    let mut files = 0;
    for group in groups {
        let mine: Vec<usize> = group.iter().copied().filter(|&k| owned[k] > 0).collect();
        for piece in mine.chunks(FILES_AT_ONCE) {
            if files + piece.len() > FILES_AT_ONCE {
                parts.push(Vec::new());
                files = 0;
            }
            files += piece.len();
            if let Some(part) = parts.last_mut() {
                part.push(piece.to_vec());
            }
        }
    }
    parts
}

/// How many of point `k`'s runs the shard owns: the pairs whose index, `k × runs + run`, is
/// ≡ I − 1 mod N (all of them without a shard). Counted, not listed.
fn owned_runs(k: usize, runs: u64, shard: Option<Shard>) -> u64 {
    let Some(shard) = shard else { return runs };
    // Wide enough for any product of the two.
    let (start, runs, count) = (k as u128 * u128::from(runs), u128::from(runs), u128::from(shard.count));
    // The first index at or after `start` that the shard owns, then every N-th.
    let first = start + (u128::from(shard.index - 1) + count - start % count) % count;
    let end = start + runs;
    if first >= end { 0 } else { ((end - 1 - first) / count + 1) as u64 }
}

/// What can be known of a point's file before anything is written: a folder, a link or a
/// device where it goes is refused, and so is a file with other names (a hard link: two points
/// on one file, or a point appending to a file elsewhere) and one that holds records without
/// `--resume`.
fn check_point_file(path: &Path, resume: bool) -> Result<()> {
    let file = crate::text::clean(&path.display().to_string());
    let Ok(meta) = std::fs::symlink_metadata(path) else { return Ok(()) };
    if meta.file_type().is_symlink() {
        return Err(Error::Usage(format!("{file}: is a symbolic link; a sweep writes its point files itself")));
    }
    if !meta.is_file() {
        return Err(Error::Usage(format!("{file}: is not a regular file; a sweep writes its point files itself")));
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::MetadataExt;
        if meta.nlink() > 1 {
            return Err(Error::Usage(format!(
                "{file}: has {} names (a hard link); each point needs a file of its own, which the sweep writes itself",
                meta.nlink()
            )));
        }
    }
    if meta.len() > 0 && !resume {
        return Err(Error::Usage(format!(
            "{file}: already holds records; --resume completes the sweep, or choose another --out"
        )));
    }
    Ok(())
}

/// The points, in order, grouped by the run they share until the final layer
/// ([`same_prefix`]); a group of several is forked. A one-layer scenario shares nothing, so
/// each of its points is a group of its own.
fn prefix_groups(sweep: &Sweep) -> Vec<Vec<usize>> {
    let mut groups: Vec<Vec<usize>> = Vec::new();
    // Points that share a prefix have one key (their scenario but for what the final layer
    // does); the key finds the group at once, `same_prefix` confirms it.
    let mut by_key: HashMap<(u64, String), usize> = HashMap::new();
    for (k, scenario) in sweep.scenarios.iter().enumerate() {
        if scenario.layers.len() <= 1 {
            groups.push(vec![k]);
            continue;
        }
        let key = (scenario.seed, prefix_key(scenario));
        match by_key.get(&key) {
            Some(&g) if same_prefix(&sweep.scenarios[groups[g][0]], scenario) => groups[g].push(k),
            _ => {
                by_key.insert(key, groups.len());
                groups.push(vec![k]);
            }
        }
    }
    groups
}

/// The hash of a scenario with what only its final layer reads set aside ([`same_prefix`]).
fn prefix_key(scenario: &crate::scenario::Scenario) -> String {
    let neutral = crate::scenario::Scenario { memory: MemoryKind::Ll, ltm_probability: 0.0, ..scenario.clone() };
    neutral.hash()
}

/// Points (0-based) as the manifest numbers them: `1–6`, or `1, 3, 5`.
fn point_list(points: &[usize]) -> String {
    let contiguous = points.windows(2).all(|w| w[1] == w[0] + 1);
    match (points.first(), points.last()) {
        (Some(a), Some(b)) if contiguous && points.len() > 2 => format!("{}–{}", a + 1, b + 1),
        _ => points.iter().map(|k| (k + 1).to_string()).collect::<Vec<_>>().join(", "),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_shards_runs_of_a_point_are_counted_as_they_would_be_listed() {
        for runs in 1..9u64 {
            for count in 1..12 {
                for index in 1..=count {
                    let shard = Shard { index, count };
                    for k in 0..6usize {
                        let listed = (0..runs).filter(|&r| shard.includes(k as u64 * runs + r)).count() as u64;
                        assert_eq!(owned_runs(k, runs, Some(shard)), listed, "point {k}, {runs} runs, {index}/{count}");
                    }
                }
            }
        }
        // The largest sweep: 10,000 points × 10,000,000 runs, in 3 shards.
        let shard = Shard { index: 2, count: 3 };
        let total: u64 = (0..10_000).map(|k| owned_runs(k, 10_000_000, Some(shard))).sum();
        assert_eq!(total, 100_000_000_000 / 3);
        assert_eq!(owned_runs(4, 7, None), 7);
    }

    #[test]
    fn parts_hold_at_most_so_many_files_and_keep_the_points_in_order() {
        let groups: Vec<Vec<usize>> = vec![(0..700).collect(), (700..710).collect(), (710..1200).collect()];
        let mut owned = vec![1u64; 1200];
        owned[705] = 0;
        let parts = parts(&groups, &owned);
        let sizes: Vec<Vec<usize>> = parts.iter().map(|p| p.iter().map(Vec::len).collect()).collect();
        assert_eq!(sizes, [vec![500], vec![200, 9], vec![490]]);
        let flat: Vec<usize> = parts.iter().flatten().flatten().copied().collect();
        assert_eq!(flat, (0..1200).filter(|&k| k != 705).collect::<Vec<_>>());
    }
}
