//! `cll atlas`: the records read and checked, the atlas built with its progress on stderr, its
//! figure written, and the document in the form asked for.

use std::path::Path;

use crate::error::Result;
use crate::experiment::ExplainFormat;
use crate::fsio::{self, Replace};

/// What `cll atlas` is asked for.
#[derive(Clone, Debug)]
pub(crate) struct AtlasOptions {
    /// Batch files of one condition.
    pub(crate) files: Vec<String>,
    pub(crate) request: super::Request,
    pub(crate) format: ExplainFormat,
    /// The SVG to draw the atlas into.
    pub(crate) figure: Option<String>,
    pub(crate) replace: Replace,
    /// Keep the first of records that hold the same run twice.
    pub(crate) dedupe: bool,
}

/// Writes the atlas to `out`; warnings and progress go to stderr.
pub fn atlas_command(
    registry: &crate::scenario::Registry,
    options: &AtlasOptions,
    out: &mut dyn std::io::Write,
) -> Result<()> {
    let (records, warnings) =
        crate::experiment::record::read_records_within(&options.files, options.dedupe, &options.request.limits)?;
    for warning in warnings {
        fsio::warn(&format!("warning: {warning}"));
    }
    if let Some(path) = &options.figure {
        let inputs: Vec<&Path> = options.files.iter().map(Path::new).collect();
        fsio::can_write_all(&[path.into()], options.replace)?;
        fsio::not_an_input(&[Path::new(path)], &inputs)?;
    }
    let mut progress = crate::experiment::progress::Reporter::new("atlas");
    let built = super::prepare(registry, &records, &options.request).and_then(|prepared| {
        let cancel = std::sync::atomic::AtomicBool::new(false);
        let atlas = prepared.build(
            &mut |done, total, steps, secs| {
                // The records checked, before the first run: said at once, whatever stderr is.
                if done == 0 {
                    fsio::warn(&format!(
                        "atlas: running {} again to explain their events",
                        crate::text::count(total as usize, "run")
                    ));
                }
                progress.update(done, total, steps, secs)
            },
            &cancel,
        );
        atlas.map(|atlas| (atlas, prepared))
    });
    progress.finish();
    let (built, prepared) = built?;
    if let Some(path) = &options.figure {
        fsio::write_file(Path::new(path), super::figure(&built)?.as_bytes(), options.replace)?;
    }
    let printed = crate::experiment::explain::Printed::new(&built, &prepared.heading().domain);
    let text = match options.format {
        ExplainFormat::Json => fsio::pretty_json(&printed)?,
        ExplainFormat::Md => printed.to_markdown(),
    };
    fsio::write_out(out, &text)
}
