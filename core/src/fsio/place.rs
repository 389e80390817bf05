//! Where an output may go: never an empty path, into a folder that is one, and a path that
//! names one of this process's open descriptors (`/dev/stdout`, `/dev/fd/N`, `/proc/self/fd/N`)
//! onto that descriptor itself.

use std::fs::Metadata;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};

use crate::error::{Error, Result};

/// An empty path names no file or folder (it would mean the current folder to some calls and
/// nothing to others): refused.
pub(crate) fn refuse_empty(path: &Path) -> Result<()> {
    if path.as_os_str().is_empty() {
        return Err(Error::Usage("an empty path names no file or folder; give the output a name".into()));
    }
    Ok(())
}

/// What a thing that is not a folder is, for the message that refuses it.
fn kind(meta: &Metadata) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        let t = meta.file_type();
        if t.is_char_device() || t.is_block_device() {
            return "a device";
        }
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if meta.file_type().is_symlink() { "a symbolic link to nothing" } else { "a file" }
}

/// The folder itself or, if it is missing, the nearest of its parents that exists: what stands
/// where `dir` is or would be made. `None` when nothing of it can be looked at.
fn nearest_existing(dir: &Path) -> Option<(&Path, Metadata)> {
    let mut at = dir;
    loop {
        if let Ok(meta) = std::fs::metadata(at) {
            return Some((at, meta));
        }
        // A link to nothing stands in the way as much as a file does.
        if let Ok(meta) = std::fs::symlink_metadata(at) {
            return Some((at, meta));
        }
        match at.parent() {
            Some(p) if !p.as_os_str().is_empty() => at = p,
            _ => return None,
        }
    }
}

/// Checks that `dir` is a folder, or can be made as one: neither it nor the nearest of its
/// parents that exists is a file, a device or anything else that is not a folder.
pub fn can_make_dir(dir: &Path) -> Result<()> {
    refuse_empty(dir)?;
    match nearest_existing(dir) {
        Some((_, meta)) if meta.is_dir() => Ok(()),
        Some((at, meta)) if at == dir => Err(Error::Usage(format!(
            "{}: is {}, not a folder; name a folder for the outputs (one that is missing is made)",
            dir.display(),
            kind(&meta)
        ))),
        Some((at, meta)) => Err(Error::Usage(format!(
            "{}: is {}, not a folder; the folder {} cannot be made in it",
            at.display(),
            kind(&meta),
            dir.display()
        ))),
        None => Ok(()),
    }
}

/// The folder a file at `path` is written into.
fn parent_of(path: &Path) -> PathBuf {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
        _ => PathBuf::from("."),
    }
}

/// Checks that nothing but folders stands on the way to `path`'s folder (which may still be
/// missing: a command checks its outputs before it makes their folder).
pub(crate) fn can_be_in_its_folder(path: &Path) -> Result<()> {
    refuse_empty(path)?;
    if path.to_string_lossy().ends_with('/') {
        return Err(Error::Usage(format!("{}: ends in `/`, which names a folder; name a file", path.display())));
    }
    let dir = parent_of(path);
    match nearest_existing(&dir) {
        Some((at, meta)) if !meta.is_dir() => Err(Error::Usage(format!(
            "{}: is {}, not a folder; {} cannot be written in it",
            at.display(),
            kind(&meta),
            path.display()
        ))),
        _ => Ok(()),
    }
}

/// The folder a file at `path` is written into, which must exist and be a folder.
pub fn folder_of(path: &Path) -> Result<PathBuf> {
    can_be_in_its_folder(path)?;
    let dir = parent_of(path);
    if !dir.is_dir() {
        return Err(Error::Usage(format!(
            "{}: no such folder; make it first, or write {} into a folder that exists",
            dir.display(),
            path.display()
        )));
    }
    Ok(dir)
}

/// A descriptor of this process that a path names.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct Descriptor {
    pub(crate) number: u32,
    /// The process has it open (`/dev/fd/7` names descriptor 7 whether it is open or not).
    pub(crate) open: bool,
}

/// Most links followed to find whether a path names a descriptor (the kernel's own limit).
const MAX_LINKS: usize = 40;

/// The descriptor of this process that `path` names, directly (`/proc/self/fd/1`, `/dev/fd/1`)
/// or through links (`/dev/stdout`, a link to it), found by following its links one at a time:
/// the last of them is the process's own, and following it would lead to the file behind the
/// descriptor instead.
pub(crate) fn own_descriptor(path: &Path) -> Option<Descriptor> {
    // The process's folder under /proc, by the name the kernel gives it (not by the number the
    // process knows itself by, which differs in another PID namespace).
    let own = std::fs::canonicalize("/proc/self").ok();
    let mut path = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        let name = path.file_name()?.to_owned();
        let folder = std::fs::canonicalize(parent_of(&path)).ok()?;
        let entry = folder.join(&name);
        let here = std::fs::symlink_metadata(&entry);
        if descriptors_folder(&folder, own.as_deref()) {
            let number = name.to_str()?.parse().ok()?;
            return Some(Descriptor { number, open: here.is_ok() });
        }
        if !here.ok()?.file_type().is_symlink() {
            return None;
        }
        path = folder.join(std::fs::read_link(&entry).ok()?);
    }
    None
}

/// Whether `folder` lists this process's descriptors: `/proc/<own>/fd`,
/// `/proc/<own>/task/<thread>/fd`, or a system's `/dev/fd` of its own (BSD, macOS).
fn descriptors_folder(folder: &Path, own: Option<&Path>) -> bool {
    if folder == Path::new("/dev/fd") {
        return true;
    }
    let Some(rest) = own.and_then(|own| folder.strip_prefix(own).ok()) else { return false };
    let parts: Vec<_> = rest.iter().collect();
    matches!(parts.as_slice(), [fd] if *fd == "fd")
        || matches!(parts.as_slice(), [task, _, fd] if *task == "task" && *fd == "fd")
}

/// Set when the process began with its stdout closed (the runtime puts `/dev/null` in its
/// place before `main`, where only the binary can notice).
static STDOUT_CLOSED: AtomicBool = AtomicBool::new(false);

/// Records that stdout was closed when the process began: writing to it is then an error.
pub fn note_stdout_closed() {
    STDOUT_CLOSED.store(true, Ordering::Relaxed);
}

/// Whether stdout was closed when the process began.
pub(crate) fn stdout_closed() -> bool {
    STDOUT_CLOSED.load(Ordering::Relaxed)
}

/// The error of a write to a closed stdout.
pub fn closed_stdout_error() -> std::io::Error {
    std::io::Error::other("stdout is closed; nothing can be written to it")
}

/// The open descriptor `path` names, to write to in place: stdout and stderr as the process
/// holds them (a copy of the descriptor, sharing its offset, so that what the command prints
/// and what it writes there follow each other), any other by opening the path to append.
pub(crate) fn open_descriptor(path: &Path, descriptor: Descriptor) -> Result<std::fs::File> {
    let file = path.display().to_string();
    if !descriptor.open {
        return Err(Error::Usage(format!(
            "{file}: names descriptor {} of this command, which is not open",
            descriptor.number
        )));
    }
    #[cfg(unix)]
    {
        use std::os::fd::AsFd;
        let copy = match descriptor.number {
            1 if stdout_closed() => return Err(Error::io(&file)(closed_stdout_error())),
            1 => Some(std::io::stdout().as_fd().try_clone_to_owned()),
            2 => Some(std::io::stderr().as_fd().try_clone_to_owned()),
            _ => None,
        };
        if let Some(copy) = copy {
            return copy.map(std::fs::File::from).map_err(Error::io(&file));
        }
    }
    std::fs::OpenOptions::new().append(true).open(path).map_err(Error::io(&file))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn empty_paths_and_files_on_the_way_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let file = dir.path().join("f.txt");
        std::fs::write(&file, "x").unwrap();
        let message = |r: Result<()>| r.err().map(|e| e.to_string()).unwrap_or_default();
        assert!(message(refuse_empty(Path::new(""))).contains("an empty path"));
        assert!(message(can_make_dir(&file)).contains("is a file, not a folder; name a folder"));
        assert!(message(can_make_dir(&file.join("a/b"))).contains("f.txt: is a file, not a folder; the folder"));
        assert!(can_make_dir(&dir.path().join("new/deeper")).is_ok());
        assert!(message(can_be_in_its_folder(&file.join("x.csv"))).contains("f.txt: is a file, not a folder"));
        assert!(message(can_be_in_its_folder(Path::new("x/"))).contains("ends in `/`"));
        let missing = folder_of(&dir.path().join("nope/x.csv")).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(missing.contains("nope: no such folder"), "{missing}");
    }

    #[cfg(target_os = "linux")]
    #[test]
    fn descriptors_are_found_by_every_name() {
        for name in ["/dev/stdout", "/dev/fd/1", "/proc/self/fd/1", "/proc/thread-self/fd/1", "//dev/./stdout"] {
            assert_eq!(own_descriptor(Path::new(name)), Some(Descriptor { number: 1, open: true }), "{name}");
        }
        assert_eq!(own_descriptor(Path::new("/dev/stderr")).map(|d| d.number), Some(2));
        assert_eq!(own_descriptor(Path::new("/dev/fd/999")), Some(Descriptor { number: 999, open: false }));
        assert_eq!(own_descriptor(Path::new("/dev/null")), None);
        assert_eq!(own_descriptor(Path::new("/proc/1/fd/1")), None);
        let dir = tempfile::tempdir().unwrap();
        let link = dir.path().join("out");
        std::os::unix::fs::symlink("/dev/stdout", &link).unwrap();
        assert_eq!(own_descriptor(&link).map(|d| d.number), Some(1));
        assert_eq!(own_descriptor(&dir.path().join("missing")), None);
    }
}
