//! Errors a user can cause, each saying what is wrong and how to fix it.
//!
//! Every variant here is bad input or an unusable output path: the CLI maps
//! all of them to exit code 2. Internal failures (a validation check that
//! does not meet its bound) are reported as results, not as errors.

use std::fmt;
use std::path::PathBuf;

/// Where a value came from, so that a message can point at it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Origin {
    /// A TOML file (vehicle or scenario), by path or by shipped name.
    File(String),
    /// A command-line flag.
    CommandLine,
}

impl fmt::Display for Origin {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Origin::File(name) => f.write_str(name),
            Origin::CommandLine => f.write_str("command line"),
        }
    }
}

/// A value that is present but not acceptable.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{origin}: {field} {problem}; allowed: {allowed}")]
pub struct InputError {
    pub origin: Origin,
    /// The TOML key or the flag, as the user typed it.
    pub field: String,
    pub problem: String,
    pub allowed: String,
}

#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error(transparent)]
    Input(#[from] InputError),
    #[error("cannot read {}: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    /// TOML syntax errors, unknown keys, wrong types: the message of the
    /// parser, which names the key and the line.
    #[error("{origin}: {message}")]
    Parse { origin: Origin, message: String },
    #[error("cannot write {}: {source}", path.display())]
    Write {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{0}")]
    Usage(String),
}

impl Error {
    /// Exit code for the CLI: every user-caused error is 2.
    pub fn exit_code(&self) -> i32 {
        2
    }
}

pub type Result<T, E = Error> = std::result::Result<T, E>;
