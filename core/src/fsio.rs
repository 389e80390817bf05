//! Every file the lab reads or writes goes through here. Longer than 400 lines: every read and
//! write, with the checks that make it safe, in one place.
//!
//! Reads are bounded: a file is read up to the cap of its kind (docs/limits.md), as UTF-8 (a
//! leading byte-order mark is dropped), and a batch file line by line, each line capped.
//!
//! Writes never replace what they should not: a new file is written whole to a temporary file
//! created beside it (never following a link), then moved into place only if nothing appeared
//! there meanwhile; an existing regular file is replaced only when the user allowed it
//! (`--force`); a device, FIFO or socket (`/dev/null`) is written in place, never replaced; a
//! link to a regular file is refused, or with `--force` replaced itself (its target is left
//! alone). No output may be one of the command's inputs.
//!
//! Where an output may go ([`place`]): an empty path is refused, a file is written only into a
//! folder that exists, a folder of outputs is made unless a file or device stands where it
//! would be, and a path that names one of the process's own descriptors (`/dev/stdout`,
//! `/dev/fd/N`, `/proc/self/fd/N`) is written to that descriptor in place.

mod place;

use std::io::{BufRead, Read, Write};
use std::path::{Path, PathBuf};

use crate::error::{Error, InputError, Result};

pub use place::{can_make_dir, closed_stdout_error, folder_of, note_stdout_closed};

/// What a text file is, which decides how large it may be.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    Scenario,
    Lesson,
    Script,
    /// One of the authors' XML configs.
    Xml,
    /// A CSV table of averages.
    Table,
    /// A sweep's manifest.
    Manifest,
}

/// Bytes a file of each kind may hold (docs/limits.md).
pub(crate) const TEXT_CAP: u64 = 4 << 20;
/// Bytes a sweep's manifest may hold, written or read.
pub const MANIFEST_CAP: u64 = 4 << 20;
pub const TABLE_CAP: u64 = 64 << 20;
/// Bytes one line of a batch file may hold (a Q-learning record of `uav-paper` is ~250 KB).
pub(crate) const RECORD_LINE_CAP: u64 = 16 << 20;
/// Bytes and lines a whole batch file may hold.
pub(crate) const BATCH_FILE_CAP: u64 = 4 << 30;
pub(crate) const BATCH_LINES_CAP: usize = 1_000_000;

impl Kind {
    fn cap(self) -> u64 {
        match self {
            Self::Table => TABLE_CAP,
            Self::Manifest => MANIFEST_CAP,
            _ => TEXT_CAP,
        }
    }

    fn name(self) -> &'static str {
        match self {
            Self::Scenario => "scenario",
            Self::Lesson => "lesson",
            Self::Script => "replay script",
            Self::Xml => "config",
            Self::Table => "table",
            Self::Manifest => "sweep manifest",
        }
    }
}

fn megabytes(bytes: u64) -> String {
    format!("{} MB", bytes >> 20)
}

/// A text file of `kind`, whole; `file` names it in errors.
pub fn read_text(path: &Path, kind: Kind) -> std::result::Result<String, InputError> {
    let file = path.display().to_string();
    let fail = |message: String| InputError::one(&file, "file", message);
    if path.is_dir() {
        return Err(fail("is a directory; expected a file".into()));
    }
    let handle = std::fs::File::open(path).map_err(|e| fail(format!("cannot be read: {e}")))?;
    let mut bytes = Vec::new();
    handle.take(kind.cap() + 1).read_to_end(&mut bytes).map_err(|e| fail(format!("cannot be read: {e}")))?;
    if bytes.len() as u64 > kind.cap() {
        return Err(fail(format!(
            "holds more than the {} a {} may have (docs/limits.md)",
            megabytes(kind.cap()),
            kind.name()
        )));
    }
    text_of(bytes).map_err(|(line, column)| fail_at(&file, line, column))
}

fn fail_at(file: &str, line: usize, column: usize) -> InputError {
    InputError::one(file, format!("line {line}, column {column}"), "is not UTF-8 text")
}

/// Bytes as text without a byte-order mark; the line and column of the first byte that is not
/// UTF-8 otherwise.
fn text_of(mut bytes: Vec<u8>) -> std::result::Result<String, (usize, usize)> {
    if bytes.starts_with(b"\xEF\xBB\xBF") {
        bytes.drain(..3);
    }
    String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        let line = good.iter().filter(|b| **b == b'\n').count() + 1;
        let column = good.iter().rev().take_while(|b| **b != b'\n').count() + 1;
        (line, column)
    })
}

/// One line of a batch file.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// 1-based.
    pub number: usize,
    pub text: String,
    /// It ends in a newline (a file cut off while being written ends in one that does not).
    pub terminated: bool,
    /// Bytes of the file up to the end of this line.
    pub end: u64,
}

/// The lines of a batch file, each read up to [`RECORD_LINE_CAP`], the whole up to
/// [`BATCH_LINES_CAP`] lines and [`BATCH_FILE_CAP`] bytes.
/// Each is handed to `each` as soon as it is read, so a file that is not a batch file is refused
/// at its first bad line, not after reading it all.
pub fn each_line(path: &Path, mut each: impl FnMut(Line) -> Result<()>) -> Result<()> {
    let file = path.display().to_string();
    if path.is_dir() {
        return Err(InputError::one(&file, "file", "is a directory; expected a batch file").into());
    }
    let handle =
        std::fs::File::open(path).map_err(|e| InputError::one(&file, "file", format!("cannot be read: {e}")))?;
    let mut reader = std::io::BufReader::new(handle);
    let mut number = 0;
    let mut end = 0u64;
    loop {
        let mut bytes = Vec::new();
        let read = (&mut reader)
            .take(RECORD_LINE_CAP + 1)
            .read_until(b'\n', &mut bytes)
            // As any other input that cannot be read: the file is named, exit 2.
            .map_err(|e| InputError::one(&file, format!("line {}", number + 1), format!("cannot be read: {e}")))?;
        if read == 0 {
            return Ok(());
        }
        number += 1;
        if number > BATCH_LINES_CAP || end + read as u64 > BATCH_FILE_CAP {
            let message = format!(
                "the file goes on past the {BATCH_LINES_CAP} lines or {} a batch file may hold (docs/limits.md)",
                megabytes(BATCH_FILE_CAP)
            );
            return Err(InputError::one(&file, format!("line {number}"), message).into());
        }
        if bytes.len() as u64 > RECORD_LINE_CAP {
            let message =
                format!("is longer than the {} a record may have (docs/limits.md)", megabytes(RECORD_LINE_CAP));
            return Err(InputError::one(&file, format!("line {number}"), message).into());
        }
        end += read as u64;
        let terminated = bytes.ends_with(b"\n");
        if terminated {
            bytes.pop();
        }
        if number == 1 && bytes.starts_with(b"\xEF\xBB\xBF") {
            bytes.drain(..3);
        }
        let text = String::from_utf8(bytes).map_err(|e| {
            let column = e.utf8_error().valid_up_to() + 1;
            InputError::one(&file, format!("line {number}, column {column}"), "is not UTF-8 text")
        })?;
        each(Line { number, text: text.trim_end_matches('\r').to_string(), terminated, end })?;
    }
}

/// Whether an existing output may be replaced.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Replace {
    /// Never (the default): an existing file is an error.
    #[default]
    No,
    /// `--force`.
    Yes,
}

/// Where a write goes.
enum Target {
    New,
    /// A regular file (or a link to one) that may be replaced.
    Replace,
    /// A device, FIFO or socket: written in place.
    InPlace,
    /// One of the process's own descriptors (`/dev/stdout`): written to it in place.
    Descriptor(place::Descriptor),
}

/// Decides what writing `path` means, or refuses.
fn target(path: &Path, replace: Replace) -> Result<Target> {
    let file = path.display().to_string();
    let refuse = |message: &str| -> Error { Error::Usage(format!("{file}: {message}")) };
    place::refuse_empty(path)?;
    if let Some(descriptor) = place::own_descriptor(path) {
        return Ok(Target::Descriptor(descriptor));
    }
    let Ok(own) = std::fs::symlink_metadata(path) else {
        place::can_be_in_its_folder(path)?;
        return Ok(Target::New);
    };
    if own.is_dir() {
        return Err(refuse("is a directory; name a file"));
    }
    let followed = std::fs::metadata(path).ok();
    let special = followed.as_ref().is_some_and(|m| !m.is_file() && !m.is_dir());
    if special {
        return Ok(Target::InPlace);
    }
    match replace {
        Replace::Yes => Ok(Target::Replace),
        Replace::No if own.file_type().is_symlink() => {
            Err(refuse("is a symbolic link; name the file itself, or --force replaces the link (not its target)"))
        }
        Replace::No => Err(refuse("already exists; --force replaces it")),
    }
}

/// Refuses any of `outputs` that is one of `inputs` (the same file, whatever its name).
pub fn not_an_input(outputs: &[&Path], inputs: &[&Path]) -> Result<()> {
    for out in outputs {
        let Ok(o) = std::fs::metadata(out) else { continue };
        for input in inputs {
            if std::fs::metadata(input).is_ok_and(|i| same_file(&o, &i)) {
                return Err(Error::Usage(format!(
                    "{}: is also an input of this command ({}); choose another output",
                    out.display(),
                    input.display()
                )));
            }
        }
    }
    Ok(())
}

#[cfg(unix)]
fn same_file(a: &std::fs::Metadata, b: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    a.is_file() && a.dev() == b.dev() && a.ino() == b.ino()
}

#[cfg(not(unix))]
fn same_file(_a: &std::fs::Metadata, _b: &std::fs::Metadata) -> bool {
    false
}

/// Checks, before anything is written, that every one of `paths` may be written (their folder
/// may still be missing: [`create`] refuses that, [`make_dir`] makes it).
pub fn can_write_all(paths: &[PathBuf], replace: Replace) -> Result<()> {
    paths.iter().try_for_each(|p| match target(p, replace)? {
        Target::Descriptor(d) if !d.open => place::open_descriptor(p, d).map(|_| ()),
        _ => Ok(()),
    })
}

/// Whether `path` names one of the process's own descriptors (`/dev/stdout`), which is
/// written in place.
pub fn names_a_descriptor(path: &Path) -> bool {
    place::own_descriptor(path).is_some()
}

/// A file opened to append to, made if missing (a batch file): its folder must exist, and a
/// path naming one of the process's descriptors is that descriptor.
pub fn open_to_append(path: &Path) -> Result<std::fs::File> {
    place::refuse_empty(path)?;
    if let Some(descriptor) = place::own_descriptor(path) {
        return place::open_descriptor(path, descriptor);
    }
    place::folder_of(path)?;
    std::fs::OpenOptions::new().create(true).append(true).open(path).map_err(Error::io(path.display().to_string()))
}

/// A file being written as the module says: whole into a temporary file beside it, moved into
/// place by [`Writing::commit`] (dropped without it, nothing appears); or a device written in
/// place.
pub struct Writing {
    path: PathBuf,
    to: Into,
    /// The temporary file on the list of those a signal removes.
    _registered: Option<crate::interrupt::Registered>,
}

enum Into {
    Temporary(tempfile::NamedTempFile, bool),
    InPlace(std::fs::File),
}

/// The mode a new file gets (0666 less the umask), or the one of the file it replaces; not the
/// temporary file's private 0600.
#[cfg(unix)]
fn output_permissions(path: &Path) -> std::fs::Permissions {
    use std::os::unix::fs::PermissionsExt;
    let mode = std::fs::metadata(path).map_or(0o666, |m| m.permissions().mode() & 0o7777);
    std::fs::Permissions::from_mode(mode)
}

/// Starts writing `path`.
pub fn create(path: &Path, replace: Replace) -> Result<Writing> {
    let file = path.display().to_string();
    let to = match target(path, replace)? {
        Target::InPlace => Into::InPlace(std::fs::OpenOptions::new().write(true).open(path).map_err(Error::io(&file))?),
        Target::Descriptor(descriptor) => Into::InPlace(place::open_descriptor(path, descriptor)?),
        target => {
            let dir = place::folder_of(path)?;
            let mut builder = tempfile::Builder::new();
            builder.prefix(".cll-").suffix(".partial");
            #[cfg(unix)]
            builder.permissions(output_permissions(path));
            let tmp = builder.tempfile_in(&dir).map_err(Error::io(dir.display().to_string()))?;
            Into::Temporary(tmp, matches!(target, Target::Replace))
        }
    };
    let registered = match &to {
        Into::Temporary(tmp, _) => Some(crate::interrupt::Registered::new(tmp.path().to_path_buf())),
        Into::InPlace(_) => None,
    };
    Ok(Writing { path: path.to_path_buf(), to, _registered: registered })
}

impl Write for Writing {
    fn write(&mut self, bytes: &[u8]) -> std::io::Result<usize> {
        match &mut self.to {
            Into::Temporary(tmp, _) => tmp.write(bytes),
            Into::InPlace(f) => f.write(bytes),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.to {
            Into::Temporary(tmp, _) => tmp.flush(),
            Into::InPlace(f) => f.flush(),
        }
    }
}

impl Writing {
    /// Puts the file in place (without replacing anything that appeared meanwhile, unless
    /// replacing was allowed).
    pub fn commit(mut self) -> Result<()> {
        let file = self.path.display().to_string();
        self.flush().map_err(Error::io(&file))?;
        match self.to {
            Into::InPlace(_) => Ok(()),
            Into::Temporary(tmp, true) => tmp.persist(&self.path).map(|_| ()).map_err(|e| Error::io(&file)(e.error)),
            Into::Temporary(tmp, false) => tmp.persist_noclobber(&self.path).map(|_| ()).map_err(|e| {
                if e.error.kind() == std::io::ErrorKind::AlreadyExists {
                    Error::Usage(format!("{file}: appeared while it was being written; nothing was replaced"))
                } else {
                    Error::io(&file)(e.error)
                }
            }),
        }
    }
}

/// Writes `bytes` to `path` whole or not at all, as the module says.
pub fn write_file(path: &Path, bytes: &[u8], replace: Replace) -> Result<()> {
    let mut out = create(path, replace)?;
    out.write_all(bytes).map_err(Error::io(path.display().to_string()))?;
    out.commit()
}

/// Creates a folder for outputs (and its parents); one that exists is fine, a file or a
/// device where it would be is refused ([`can_make_dir`]).
pub fn make_dir(dir: &Path) -> Result<()> {
    can_make_dir(dir)?;
    std::fs::create_dir_all(dir).map_err(Error::io(dir.display().to_string()))
}

/// Writes a command's output to its stream, flushed: a failed write is [`crate::error::OUTPUT`]'s
/// (a reader that went away ends the command quietly, [`Error::is_output_reader_gone`]).
pub fn write_out(out: &mut dyn Write, text: &str) -> Result<()> {
    out.write_all(text.as_bytes()).and_then(|()| out.flush()).map_err(Error::io(crate::error::OUTPUT))
}

/// A line on stderr, whatever `text` holds (a newline in it is replaced as every control
/// character is); a stderr that cannot be written is no reason to stop.
pub fn warn(text: &str) {
    let _ = writeln!(std::io::stderr(), "{}", crate::text::one_line(text));
}

/// A value as a command prints it in JSON: indented, with a final newline.
pub fn pretty_json(value: &impl serde::Serialize) -> Result<String> {
    let mut json = serde_json::to_string_pretty(value).map_err(Error::encode("cannot encode the output"))?;
    json.push('\n');
    Ok(json)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_drops_a_byte_order_mark_and_names_the_first_bad_byte() {
        assert_eq!(text_of(b"\xEF\xBB\xBF{}".to_vec()), Ok("{}".into()));
        assert_eq!(text_of(b"ab\ncd\xFFe".to_vec()), Err((2, 3)));
    }
}
