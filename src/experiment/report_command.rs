//! `cll report`: the batch files (a sweep's folder for its files) read, the report built, its
//! figures and curve tables written, and the document in the form asked for. It sits beside
//! `report` and `figures` because it uses both, and `figures` draws a `report::Report`.

use std::path::Path;

use crate::error::Result;
use crate::experiment::ReportFormat;
use crate::fsio::{self, Replace};
use crate::metrics::stats::BootstrapMethod;

/// What `cll report` is asked for.
#[derive(Clone, Debug)]
pub struct ReportOptions {
    /// Batch files, or sweep folders standing for theirs.
    pub files: Vec<String>,
    pub(crate) format: ReportFormat,
    /// The folder for SVG figures.
    pub(crate) figures: Option<String>,
    /// The folder for run-averaged curve tables.
    pub(crate) curves: Option<String>,
    pub(crate) replace: Replace,
    /// Keep the first of records that hold the same run twice.
    pub(crate) dedupe: bool,
    pub(crate) bootstrap: BootstrapMethod,
    /// Whether the output goes to a terminal: a CSV stays exact unless it does.
    pub(crate) to_terminal: bool,
}

/// Writes the report to `out`; warnings go to stderr. A worst run's line reopens its scenario
/// on `registry`'s domains.
pub fn report_command(
    registry: &crate::scenario::Registry,
    options: &ReportOptions,
    out: &mut dyn std::io::Write,
) -> Result<()> {
    let files = crate::experiment::sweep::expand_folders(&options.files)?;
    let (records, warnings) = super::report::read_records(&files, options.dedupe)?;
    for warning in warnings {
        fsio::warn(&format!("warning: {warning}"));
    }
    let report = super::report::build_with(registry, &records, options.bootstrap);
    let inputs: Vec<&Path> = files.iter().map(Path::new).collect();
    if let Some(dir) = &options.figures {
        crate::experiment::figures::write_all(&report, Path::new(dir), options.replace, &inputs)?;
    }
    if let Some(dir) = &options.curves {
        let written = report.write_curves(Path::new(dir), options.replace, &inputs)?;
        // A condition whose runs ran different lengths (a layer halted early) has no
        // run-averaged curve: say so rather than write nothing in silence.
        for c in report.conditions.iter().filter(|c| c.layer_curves().is_none()) {
            fsio::warn(&format!(
                "warning: {}: no curves written: its runs ran different numbers of episodes (a layer halted early)",
                crate::text::clean(&c.condition.label())
            ));
        }
        if written.is_empty() {
            fsio::warn(&format!("warning: {dir}: no condition has a run-averaged curve; nothing written"));
        }
    }
    // JSON escapes control characters itself; a CSV stays exact unless it goes to a terminal.
    let text = match options.format {
        ReportFormat::Md => crate::text::printable(&report.to_markdown()),
        ReportFormat::Csv if options.to_terminal => crate::text::printable(&report.to_csv()),
        ReportFormat::Csv => report.to_csv(),
        ReportFormat::Json => fsio::pretty_json(&report)?,
    };
    fsio::write_out(out, &text)
}
