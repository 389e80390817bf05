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
    pub fn new(location: impl Into<String>, message: impl Into<String>) -> Self {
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
}

impl fmt::Display for InputError {
    /// One line per problem: `<file>: <location>: <message>` (the caller adds `error: `).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.problems.iter().enumerate() {
            if i > 0 {
                write!(f, "\nerror: ")?;
            }
            write!(f, "{}: {}: {}", self.file, p.location, p.message)?;
        }
        Ok(())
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
    /// A check ran and found a result outside its bound.
    #[error("{0}")]
    Failed(String),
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
            Self::Io { .. } | Self::Failed(_) => 1,
            // The shell's convention for a process a signal ended.
            Self::Signal(signal) => 128u8.saturating_add(u8::try_from(*signal).unwrap_or(0)),
        }
    }

    /// A failed read or write of `context` (a path, or what was being written).
    pub fn io(context: impl Into<String>) -> impl FnOnce(std::io::Error) -> Self {
        let context = context.into();
        move |source| Self::Io { context, source }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
