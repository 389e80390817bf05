//! `cll check`'s three commands: each measured, printed to the output stream, and (policies,
//! reference) its verdict after the table it rests on.

use std::path::Path;

use crate::error::Result;
use crate::experiment::Format;
use crate::fsio::{self, Replace};
use crate::scenario::Profile;

/// `cll check policies`: the hand policies' table, then its verdict.
pub(crate) fn policies_command(episodes: u64, seed: u64, out: &mut dyn std::io::Write) -> Result<()> {
    let rows = super::check_policies(episodes, seed)?;
    fsio::write_out(out, &super::comparisons_to_text(&rows, super::POLICY_BOUND))?;
    super::policies_verdict(&rows)
}

/// What `cll check reference` is asked for.
#[derive(Clone, Debug)]
pub(crate) struct ReferenceOptions {
    pub(crate) runs: u64,
    pub(crate) episodes: u64,
    pub(crate) profile: Profile,
    /// The folder of the authors' XML configs (the built-in stands in without it).
    pub(crate) configs: Option<String>,
    pub(crate) seed: u64,
}

/// `cll check reference`: the comparison with the reference, then its verdict.
pub(crate) fn reference_command(options: &ReferenceOptions, out: &mut dyn std::io::Write) -> Result<()> {
    let result = super::check_reference(
        options.runs,
        options.episodes,
        options.profile,
        options.seed,
        options.configs.as_deref(),
    )?;
    fsio::write_out(out, &crate::text::printable(&result.to_text(options.profile)))?;
    result.verdict(options.profile)
}

/// What `cll check forgetting` is asked for.
#[derive(Clone, Debug)]
pub(crate) struct ForgettingOptions {
    /// The table of per-episode averages.
    pub(crate) file: String,
    /// The CSV for every metric's per-episode series.
    pub(crate) series: Option<String>,
    pub(crate) replace: Replace,
    pub(crate) format: Format,
}

/// `cll check forgetting`: the metrics of the table, its series written if asked for.
pub(crate) fn forgetting_command(options: &ForgettingOptions, out: &mut dyn std::io::Write) -> Result<()> {
    if let Some(path) = &options.series {
        fsio::not_an_input(&[Path::new(path)], &[Path::new(&options.file)])?;
    }
    let averages = crate::experiment::averages::read(&options.file)?;
    let result = super::forgetting_of(&averages);
    if let Some(path) = &options.series {
        result.write_series(&averages, Path::new(path), options.replace)?;
    }
    let text = match options.format {
        Format::Text => crate::text::printable(&result.to_text(&options.file)),
        Format::Json => fsio::pretty_json(&result)?,
    };
    fsio::write_out(out, &text)
}
