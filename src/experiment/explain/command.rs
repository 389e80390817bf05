//! `cll explain`: the run it names (a scenario, or a batch file's run), which combinations of
//! those are refused, and the explanation in the form asked for.

use std::path::Path;

use crate::error::{Error, Result};
use crate::experiment::ExplainFormat;
use crate::experiment::record::{self, Pick};
use crate::lab::Lab;
use crate::scenario::Overrides;

/// What `cll explain` is asked for.
#[derive(Clone, Debug)]
pub struct ExplainOptions {
    /// The scenario to run, with `overrides`.
    pub(crate) scenario: Option<String>,
    pub(crate) overrides: Overrides,
    /// A batch file whose run (`run`, or the record on `line`) is explained instead.
    pub(crate) from: Option<String>,
    pub(crate) run: Option<u64>,
    pub(crate) line: Option<u64>,
    pub(crate) request: super::Request,
    /// A pair's history instead of events: the agent and the state's id or words.
    pub(crate) pair: Option<(String, String)>,
    pub(crate) format: ExplainFormat,
}

/// Runs the lab the options name, explains it and writes the explanation to `out`.
pub fn explain_command(
    registry: &crate::scenario::Registry,
    options: &ExplainOptions,
    out: &mut dyn std::io::Write,
) -> Result<()> {
    let limits = options.overrides.limits.unwrap_or_default();
    let reopen =
        |pick| record::reopen_within(registry, Path::new(options.from.as_deref().unwrap_or_default()), pick, &limits);
    let lab = match (&options.scenario, &options.from, options.run, options.line) {
        (_, Some(_), Some(run), None) => Lab::new(reopen(Pick::Run(run))?.0)?,
        (_, Some(_), None, Some(line)) => Lab::new(reopen(Pick::Line(line as usize))?.0)?,
        (_, Some(_), ..) => {
            return Err(Error::Usage("--from needs the run to explain: --run I or --line L".into()));
        }
        (_, None, Some(_), _) | (_, None, _, Some(_)) => {
            return Err(Error::Usage(
                "--run and --line explain a run of a batch file: give it with --from FILE".into(),
            ));
        }
        (Some(scenario), None, None, None) => Lab::open(registry, scenario, &options.overrides)?,
        (None, None, None, None) => {
            return Err(Error::Usage("explain: name a scenario, or a batch's run with --from FILE --run I".into()));
        }
    };
    let info = lab.snapshot().info.clone();
    let explanation = super::run_and_explain(lab, options.request.clone(), options.pair.clone())?;
    let printed = super::Printed::new(&explanation, &info);
    let text = match options.format {
        ExplainFormat::Json => crate::fsio::pretty_json(&printed)?,
        ExplainFormat::Md => printed.to_markdown(),
    };
    crate::fsio::write_out(out, &text)
}
