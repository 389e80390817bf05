//! `cll sweep`: one batch per point of a grid of settings, in one folder with a manifest that
//! names each point's settings and its batch file.
//!
//! Every point's run `i` plays `run_seed(base, i)`, the seed its own batch would give it, so a
//! point's file holds exactly the lines `cll batch` would write for it. `--shard I/N` owns the
//! point × run pairs whose index (point × runs + run) is ≡ I − 1 mod N. The sweep runs them as
//! jobs (run-major, made as workers take them, never listed), in parallel: one job per run and
//! group of points that are the same run until the final layer
//! ([`crate::engine::same_prefix`]), which runs the earlier layers once and forks into each
//! point of the group. A sweep of more points than it may hold files open runs in parts.

mod grid;
mod manifest;
mod run;
mod slurm;
mod table;

use std::collections::HashMap;
use std::path::{Path, PathBuf};

pub(crate) use grid::{Axis, Beside, MAX_POINTS, points};
pub(crate) use manifest::{MANIFEST, Manifest, Point, SWEEP_SCHEMA};
pub(crate) use run::run_sweep;
pub(crate) use slurm::slurm_script;
pub(crate) use table::{batch_files, sweep_table};

use crate::error::{BadValue, Error, Result};
use crate::experiment::batch::Shard;
use crate::scenario::{Overrides, Registry, Setting, ValidScenario};

/// Most runs of every point (the command line's `--runs` and a manifest's `runs` alike).
pub(crate) const MAX_RUNS: u64 = crate::experiment::batch::MAX_RUNS;

/// Refuses runs outside 1 to [`MAX_RUNS`].
fn check_runs(runs: u64) -> std::result::Result<(), BadValue> {
    if (1..=MAX_RUNS).contains(&runs) {
        Ok(())
    } else {
        Err(BadValue(format!("runs: must be between 1 and {MAX_RUNS}, got {runs}")))
    }
}

/// A sweep ready to run: its folder, its manifest and each point's scenario.
#[derive(Clone, Debug)]
pub(crate) struct Sweep {
    pub(crate) dir: PathBuf,
    pub(crate) manifest: Manifest,
    pub(crate) scenarios: Vec<ValidScenario>,
}

/// What the command line asks for: a new sweep, or the one a folder's manifest describes.
#[derive(Clone, Debug, Default)]
pub struct Request {
    pub(crate) target: String,
    pub(crate) grid: Vec<Axis>,
    /// Points beside the grid (`--point`).
    pub(crate) beside: Vec<Vec<Setting>>,
    pub(crate) runs: Option<u64>,
    pub(crate) out: Option<String>,
    pub overrides: Overrides,
}

impl Sweep {
    /// The sweep a request names. A folder holding a manifest is that sweep (and takes no
    /// grid, runs, folder or run options); anything else is a scenario, which needs all three.
    pub fn resolve(registry: &Registry, request: &Request) -> Result<Self> {
        let dir = Path::new(&request.target);
        let manifest_only = dir.join(MANIFEST).is_file();
        if manifest_only {
            let extra = !request.grid.is_empty()
                || !request.beside.is_empty()
                || request.runs.is_some()
                || request.out.is_some()
                || request.overrides.choices() != Overrides::default();
            if extra {
                return Err(Error::Usage(format!(
                    "{}: is a sweep folder; its manifest gives the scenario, grid, runs and options (give only --shard, --jobs, --resume or --slurm)",
                    crate::text::clean(&request.target)
                )));
            }
            return Self::open(registry, dir, &request.overrides.limits.unwrap_or_default());
        }
        let missing: Vec<&str> = [
            ("--grid or --point", request.grid.is_empty() && request.beside.is_empty()),
            ("--runs", request.runs.is_none()),
            ("--out", request.out.is_none()),
        ]
        .iter()
        .filter(|(_, absent)| *absent)
        .map(|(name, _)| *name)
        .collect();
        match (request.runs, &request.out) {
            (Some(runs), Some(out)) if missing.is_empty() => Self::new(
                registry,
                &request.target,
                &request.overrides,
                (&request.grid, &request.beside),
                runs,
                Path::new(out),
            ),
            _ => Err(Error::Usage(format!(
                "sweep {}: needs {} (or name a sweep folder that holds {MANIFEST})",
                crate::text::clean(&request.target),
                missing.join(", ")
            ))),
        }
    }

    /// A new sweep of `source` over the grid's axes and the points beside it, every point with
    /// `overrides` under its settings. Two points that make the same scenario are refused, and
    /// so is a manifest larger than a manifest may be read back.
    pub fn new(
        registry: &Registry,
        source: &str,
        overrides: &Overrides,
        (axes, beside): (&[Axis], &[Vec<Setting>]),
        runs: u64,
        dir: &Path,
    ) -> Result<Self> {
        check_runs(runs)?;
        let grid = points(axes, beside)?;
        let width = grid.len().to_string().len();
        // The scenario is read once; each point is its settings on top of it.
        let base = registry.load_within(source, &overrides.limits.unwrap_or_default())?;
        let mut scenarios = Vec::with_capacity(grid.len());
        let mut entries: Vec<Point> = Vec::with_capacity(grid.len());
        let mut seen: HashMap<String, usize> = HashMap::with_capacity(grid.len());
        for (k, settings) in grid.into_iter().enumerate() {
            let valid = base.clone().with_overrides(&overrides.then(&Overrides::default().set(settings.clone())))?;
            let hash = valid.hash();
            if let Some(&same) = seen.get(&hash) {
                let named = |p: &[Setting]| p.iter().map(Setting::to_string).collect::<Vec<_>>().join(" ");
                return Err(Error::Usage(format!(
                    "point {} ({}) is the same scenario as point {} ({}); give each point once",
                    k + 1,
                    crate::text::one_line(&named(&settings)),
                    same + 1,
                    crate::text::one_line(&named(&entries[same].set))
                )));
            }
            seen.insert(hash.clone(), k);
            entries.push(Point { file: format!("point-{:0width$}.jsonl", k + 1), set: settings, scenario_hash: hash });
            scenarios.push(valid);
        }
        let base_seed = scenarios.first().map_or(0, |s| s.seed);
        let manifest = Manifest {
            schema: SWEEP_SCHEMA.to_string(),
            scenario: source.to_string(),
            runs,
            base_seed,
            overrides: overrides.choices(),
            grid: axes.to_vec(),
            beside: beside.to_vec(),
            points: entries,
        };
        manifest.checked_text()?;
        Ok(Self { dir: dir.to_path_buf(), manifest, scenarios })
    }

    /// The sweep of a folder, as its manifest says; a point whose scenario no longer has the
    /// manifest's hash (the scenario file changed) is refused. Every point is checked against
    /// `limits`.
    pub fn open(registry: &Registry, dir: &Path, limits: &crate::limits::Limits) -> Result<Self> {
        let manifest = Manifest::read(&dir.join(MANIFEST))?;
        let base = registry.load_within(&manifest.scenario, limits)?;
        let mut scenarios = Vec::with_capacity(manifest.points.len());
        for point in &manifest.points {
            let set = Overrides::default().set(point.set.clone());
            let valid = base.clone().with_overrides(&manifest.overrides.then(&set).limits(*limits))?;
            if valid.hash() != point.scenario_hash {
                return Err(Error::Usage(format!(
                    "{}: point {}: its scenario has changed since the sweep began (hash then {}, now {})",
                    crate::text::clean(&dir.join(MANIFEST).display().to_string()),
                    point.file,
                    point.scenario_hash,
                    valid.hash()
                )));
            }
            scenarios.push(valid);
        }
        Ok(Self { dir: dir.to_path_buf(), manifest, scenarios })
    }

    /// The batch file of point `k` (0-based) that this shard writes.
    pub(crate) fn point_path(&self, k: usize, shard: Option<Shard>) -> PathBuf {
        let file = &self.manifest.points[k].file;
        match shard {
            None => self.dir.join(file),
            Some(s) => {
                let stem = file.strip_suffix(".jsonl").unwrap_or(file);
                self.dir.join(format!("{stem}.shard-{}-of-{}.jsonl", s.index, s.count))
            }
        }
    }

    /// Writes the manifest into the folder (made if missing); a manifest there already must
    /// be this sweep's, and is left as it is.
    pub(crate) fn write_manifest(&self) -> Result<()> {
        crate::fsio::make_dir(&self.dir)?;
        self.manifest.write_new(&self.dir.join(MANIFEST))
    }
}

/// What `cll sweep` is asked for: the sweep, and whether to run it, print its table or print
/// its Slurm script.
#[derive(Clone, Debug)]
pub struct SweepCommand {
    pub request: Request,
    pub(crate) running: crate::experiment::batch::Running,
    /// Print the table of the runs in the folder instead of running.
    pub(crate) table: bool,
    /// The table's form.
    pub(crate) format: crate::experiment::ExplainFormat,
    /// Write the manifest and print a Slurm job-array script instead of running.
    pub(crate) slurm: bool,
    /// The script's array tasks (default one per grid point).
    pub(crate) array_size: Option<u64>,
}

/// `cll sweep`: the sweep run (progress and a summary line on stderr), or its table or its
/// Slurm script written to `out`; its scenarios are opened on `registry`'s domains.
pub fn sweep_command(registry: &Registry, command: &SweepCommand, out: &mut dyn std::io::Write) -> Result<()> {
    let plan = Sweep::resolve(registry, &command.request)?;
    if command.table {
        let table = sweep_table(registry, &plan)?;
        return crate::fsio::write_out(
            out,
            &match command.format {
                crate::experiment::ExplainFormat::Md => table.to_markdown(plan.manifest.runs),
                crate::experiment::ExplainFormat::Json => crate::fsio::pretty_json(&table)?,
            },
        );
    }
    if command.slurm {
        // The script first: a sweep it cannot be written for leaves nothing behind.
        let script = slurm_script(&plan, command.array_size)?;
        plan.write_manifest()?;
        return crate::fsio::write_out(out, &script);
    }
    let mut progress = crate::experiment::progress::Reporter::new(&format!("sweep {}", plan.dir.display()));
    let summary =
        run_sweep(&plan, &command.running, &mut |done, total, steps, secs| progress.update(done, total, steps, secs))?;
    progress.finish();
    crate::fsio::warn(&format!("{}: {}", plan.dir.display(), summary.describe(&command.running)));
    Ok(())
}

/// The batch files `files` name: a sweep's folder stands for its point files and shard files.
pub(crate) fn expand_folders(files: &[String]) -> Result<Vec<String>> {
    let mut expanded = Vec::new();
    for f in files {
        let dir = Path::new(f);
        if dir.join(MANIFEST).is_file() {
            expanded.extend(batch_files(dir)?);
        } else {
            expanded.push(f.clone());
        }
    }
    Ok(expanded)
}
