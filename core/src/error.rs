//! The library's error type. Every variant says whether it is the user's input (exit 2) or a
//! failure while running (exit 1). It sits at the bottom of the module layers: the error types of
//! the layers above (a replay script's, say) convert into it, and it names none of them.

use std::fmt;

/// One thing wrong with a file: where (a field path, or a line and column) and what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    pub location: String,
    pub message: String,
}

impl Problem {
    pub(crate) fn new(location: impl Into<String>, message: impl Into<String>) -> Self {
        Self { location: location.into(), message: message.into() }
    }
}

/// A file that could not be used: every problem found in it (a scenario, lesson, script, batch
/// or table file).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct InputError {
    /// The file as the user named it (or `builtin:NAME`).
    pub file: String,
    pub problems: Vec<Problem>,
}

impl InputError {
    /// A file with one problem.
    pub fn one(file: &str, location: impl Into<String>, message: impl Into<String>) -> Self {
        Self { file: file.to_string(), problems: vec![Problem::new(location, message)] }
    }

    /// One line per problem: `<file>: <location>: <message>`.
    pub(crate) fn lines(&self) -> Vec<String> {
        self.problems.iter().map(|p| format!("{}: {}: {}", self.file, p.location, p.message)).collect()
    }
}

impl fmt::Display for InputError {
    /// One line per problem (the caller adds `error: `).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.lines().join("\nerror: "))
    }
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// An input file (or a scenario after command-line overrides) is invalid.
    #[error(transparent)]
    Input(#[from] InputError),
    /// The request is well-formed but names a combination the lab does not offer.
    #[error("{0}")]
    Usage(String),
    /// A check or a claim was measured and found outside its bound.
    #[error("{0}")]
    CheckFailed(String),
    /// A value could not be encoded as JSON (`context` says which).
    #[error("{context}: {source}")]
    Encode {
        context: String,
        #[source]
        source: serde_json::Error,
    },
    /// Text the lab generated is not UTF-8 (a completion script, a man page, a handout).
    #[error("{context}: {source}")]
    NotText {
        context: String,
        #[source]
        source: std::string::FromUtf8Error,
    },
    /// Worker threads could not be started.
    #[error("{context}: {source}")]
    Workers {
        context: String,
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A figure or a frame could not be drawn (the drawing library's message).
    #[error("{0}")]
    Draw(String),
    /// Work was stopped before its end, as its caller asked.
    #[error("{0}")]
    Stopped(String),
    /// The lab was asked for what its own state does not allow, or found its own work broken
    /// (a run without its scenario, a replay that did not end): never the user's input.
    #[error("{0}")]
    Internal(String),
    /// Reading or writing a file failed.
    #[error("{context}: {source}")]
    Io {
        context: String,
        #[source]
        source: std::io::Error,
    },
    /// A signal ended the command (the terminal restored first).
    #[error("ended by signal {0}")]
    Signal(i32),
}

impl Error {
    /// The process exit code for this error (see the README's exit codes).
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Input(_) | Self::Usage(_) => 2,
            Self::Io { .. }
            | Self::CheckFailed(_)
            | Self::Encode { .. }
            | Self::NotText { .. }
            | Self::Workers { .. }
            | Self::Draw(_)
            | Self::Stopped(_)
            | Self::Internal(_) => 1,
            // The shell's convention for a process a signal ended.
            Self::Signal(signal) => 128u8.saturating_add(u8::try_from(*signal).unwrap_or(0)),
        }
    }

    /// The message, one line per problem: each is printed as a line of its own, so that a
    /// newline inside a path or value never passes for one.
    pub fn lines(&self) -> Vec<String> {
        match self {
            Self::Input(input) => input.lines(),
            other => vec![other.to_string()],
        }
    }

    /// Whether this is stdout's reader having gone (`cll man | head -1`): the reader chose to stop
    /// reading, which ends the command quietly. A file output that cannot be written, a FIFO's
    /// included, is a failure.
    pub fn is_output_reader_gone(&self) -> bool {
        matches!(self, Self::Io { context, source } if context == OUTPUT && source.kind() == std::io::ErrorKind::BrokenPipe)
    }

    /// A failed JSON encoding of `context` (what was being encoded).
    pub fn encode(context: impl Into<String>) -> impl FnOnce(serde_json::Error) -> Self {
        let context = context.into();
        move |source| Self::Encode { context, source }
    }

    /// Generated bytes of `context` that are not UTF-8.
    pub fn not_text(context: impl Into<String>) -> impl FnOnce(std::string::FromUtf8Error) -> Self {
        let context = context.into();
        move |source| Self::NotText { context, source }
    }

    /// A failed read or write of `context` (a path, or what was being written).
    pub fn io(context: impl Into<String>) -> impl FnOnce(std::io::Error) -> Self {
        let context = context.into();
        move |source| Self::Io { context, source }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Text that does not parse as the value it should be (an option's argument, a setting, a
/// grid axis): what was expected, and what came.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct BadValue(pub String);

impl From<BadValue> for Error {
    /// A value the user wrote: their input.
    fn from(bad: BadValue) -> Self {
        Self::Usage(bad.0)
    }
}

/// The context of a failed write to stdout, the command's output stream.
pub const OUTPUT: &str = "writing the output";
