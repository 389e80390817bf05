//! What `cll tui` opens: the lab on a scenario, a batch's run, or the forgetting atlas of its
//! runs; which combinations of its options are refused, and where each goes.

use std::path::Path;

use crate::error::{Error, Result};
use crate::experiment::atlas;
use crate::experiment::record::Pick;
use crate::scenario::Overrides;

/// The scenario the lab opens when none is named.
pub const DEFAULT_SCENARIO: &str = "uav-quick";

/// What `cll tui` (or `cll` without a command) is asked for.
#[derive(Clone, Debug, Default)]
pub struct TuiOptions {
    /// The scenario to open ([`DEFAULT_SCENARIO`] when `None`), with `overrides` and `memory`.
    pub(crate) scenario: Option<String>,
    pub(crate) overrides: Overrides,
    pub(crate) memory: Option<super::MemoryChoice>,
    /// Batch files: one's run (`run` or `line`), or the atlas of their runs.
    pub(crate) from: Vec<String>,
    pub(crate) run: Option<u64>,
    pub(crate) line: Option<u64>,
    pub(crate) event: Option<usize>,
    pub(crate) at: Option<crate::experiment::explain::At>,
    pub(crate) subtask: Option<String>,
    pub(crate) layer: Option<usize>,
    pub(crate) dedupe: bool,
}

/// Opens what the options name in the terminal, until the user quits.
pub fn open_tui(registry: &crate::scenario::Registry, options: TuiOptions) -> Result<()> {
    if !options.from.is_empty() {
        options.open_from(registry)
    } else if !options.is_bare() {
        options.refused_without_from()
    } else {
        let scenario = options.scenario.as_deref().unwrap_or(DEFAULT_SCENARIO);
        super::run_lab(registry, scenario, &options.overrides, options.memory)
    }
}

impl TuiOptions {
    /// None of the options that need --from.
    fn is_bare(&self) -> bool {
        self.run.is_none()
            && self.line.is_none()
            && self.event.is_none()
            && self.at.is_none()
            && self.subtask.is_none()
            && self.layer.is_none()
            && !self.dedupe
    }

    fn refused_without_from(&self) -> Result<()> {
        Err(Error::Usage(if self.run.is_some() || self.line.is_some() || self.event.is_some() {
            "--run, --line and --event open a run of a batch file: give it with --from FILE".into()
        } else {
            "--subtask, --layer, --at and --dedupe choose what the forgetting atlas of batch files shows: give them with --from FILE…"
                .into()
        }))
    }

    /// A run of --from (with --run or --line), else the atlas of every run of the files.
    fn open_from(self, registry: &crate::scenario::Registry) -> Result<()> {
        let at = self.at.unwrap_or(crate::experiment::explain::At::Lowest);
        let pick = match (self.run, self.line) {
            (Some(run), _) => Some(Pick::Run(run)),
            (None, Some(line)) => Some(Pick::Line(line as usize)),
            (None, None) => None,
        };
        let Some(pick) = pick else {
            if self.event.is_some() {
                return Err(Error::Usage(
                    "--from needs the run to open at --event: --run I or --line L (without --event, --from FILE… opens the atlas of the files' runs)"
                        .into(),
                ));
            }
            let limits = self.overrides.limits.unwrap_or_default();
            let request = atlas::Request { subtask: self.subtask, layer: self.layer, at, threads: None, limits };
            return super::atlas::run_atlas(registry, &self.from, &request, self.dedupe);
        };
        if self.subtask.is_some() || self.layer.is_some() || self.dedupe {
            return Err(Error::Usage(
                "--subtask, --layer and --dedupe choose what the atlas of --from FILE… shows; with --run or --line a run opens (at --event K)"
                    .into(),
            ));
        }
        if self.at.is_some() && self.event.is_none() {
            return Err(Error::Usage("--at explains the event --event K opens: give --event with it".into()));
        }
        match self.from.as_slice() {
            [file] => super::run_from(
                registry,
                Path::new(file),
                pick,
                self.event,
                at,
                &self.overrides.limits.unwrap_or_default(),
            ),
            files => Err(Error::Usage(format!(
                "--run and --line open a run of one batch file, and --from names {} (without --run or --line, --from FILE… opens the atlas of their runs)",
                files.len()
            ))),
        }
    }
}
