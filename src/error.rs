//! The library's error type. Every variant says whether it is the user's input (exit 2) or a
//! failure while running (exit 1).

use crate::scenario::ScenarioError;

#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A scenario file (or the scenario after command-line overrides) is invalid.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A replay script is invalid.
    #[error(transparent)]
    Script(#[from] crate::replay::ScriptError),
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
}

impl Error {
    /// The process exit code for this error (see the README's exit codes).
    pub fn exit_code(&self) -> u8 {
        match self {
            Self::Scenario(_) | Self::Script(_) | Self::Usage(_) => 2,
            Self::Io { .. } | Self::Failed(_) => 1,
        }
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
