//! One error type for the master: each variant says which FMU, file or setting is at fault.

use std::fmt;

/// What went wrong, with enough context to act on it.
#[derive(Debug, Clone, PartialEq)]
pub enum Error {
    /// A file could not be read, written or unpacked.
    Io(String),
    /// A `.fmu` is not a usable FMI 2.0 co-simulation FMU for this platform.
    Load(String),
    /// An FMU lacks what the coupling needs (name, causality, type or unit).
    Contract(String),
    /// The scenario file is malformed or inconsistent.
    Scenario(String),
    /// An FMI call returned fmi2Error or fmi2Fatal (or fmi2Discard where no retry is possible).
    Fmu {
        /// Instance name, e.g. `actuator`.
        instance: String,
        /// The FMI function and what it was asked.
        call: String,
        /// `fmi2Error`, `fmi2Fatal`, ...
        status: String,
        /// The FMU's last log message, empty when it logged nothing.
        log: String,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Io(m) => write!(f, "{m}"),
            Error::Load(m) => write!(f, "cannot load FMU: {m}"),
            Error::Contract(m) => write!(f, "contract breach: {m}"),
            Error::Scenario(m) => write!(f, "scenario: {m}"),
            Error::Fmu {
                instance,
                call,
                status,
                log,
            } => {
                write!(f, "FMU `{instance}`: {call} returned {status}")?;
                if log.is_empty() {
                    write!(f, " (it logged nothing)")
                } else {
                    write!(f, ": {log}")
                }
            }
        }
    }
}

impl std::error::Error for Error {}

/// The master's result type.
pub type Result<T> = std::result::Result<T, Error>;
