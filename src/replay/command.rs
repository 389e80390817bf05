//! `cll walkthrough`: which form of a lesson is asked for (a handout, its claims checked, its
//! frames written, or the lab following it) and the lesson's inputs that no output may replace.

use std::io::Write;
use std::path::Path;

use crate::error::Result;
use crate::fsio::Replace;

/// What `cll walkthrough` is asked for.
#[derive(Clone, Debug)]
pub(crate) struct WalkthroughOptions {
    /// The lesson, built-in or a file (the built-in `lotz` when `None`).
    pub(crate) name: Option<String>,
    /// Write every step's frame instead of opening the lab.
    pub(crate) headless: bool,
    /// With `headless`: the folder for the frames (the output stream without one).
    pub(crate) dir: Option<String>,
    pub(crate) replace: Replace,
    pub(crate) size: (u16, u16),
    /// Print every claim with its measured value instead.
    pub(crate) check: bool,
    /// The presenter layout.
    pub(crate) present: bool,
    /// Write the lesson as a Markdown handout into this file instead.
    pub(crate) handout: Option<String>,
    /// What the lesson's runs may cost.
    pub(crate) limits: crate::limits::Limits,
}

/// `cll walkthrough`: the lesson as a handout, checked, its frames written, or in the lab.
pub(crate) fn walkthrough_command(options: &WalkthroughOptions, mut out: &mut dyn Write) -> Result<()> {
    let lesson = crate::lesson::load_within(options.name.as_deref().unwrap_or("lotz"), &options.limits)?;
    // The lesson's file and every scenario file it opens are inputs.
    let requests = std::iter::once(&lesson.run).chain(lesson.steps.iter().filter_map(|s| s.open.as_ref()));
    let input_names: Vec<String> = options.name.iter().cloned().chain(requests.map(|r| r.source.clone())).collect();
    let inputs: Vec<&Path> = input_names.iter().map(Path::new).collect();
    if let Some(file) = &options.handout {
        super::handout::write_handout(lesson, options.size, Path::new(file), options.replace, &inputs)
    } else if options.check {
        super::lesson::check_lesson(lesson, &mut out)
    } else if options.headless {
        let dir = options.dir.as_deref().map(Path::new);
        super::lesson::write_lesson_frames(
            lesson,
            options.size,
            options.present,
            dir,
            options.replace,
            &inputs,
            &mut out,
        )
    } else {
        crate::ui::run_lesson(lesson, options.present)
    }
}
