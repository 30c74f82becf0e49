//! One error type for the master: each variant says which FMU, file or setting is at fault.

/// What went wrong, with enough context to act on it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read, written or unpacked.
    #[error("{0}")]
    Io(String),
    /// An FMU lacks what the coupling needs (name, causality, type or unit).
    #[error("contract breach: {0}")]
    Contract(String),
    /// The scenario file is malformed or inconsistent.
    #[error("scenario: {0}")]
    Scenario(String),
    /// An FMU could not be loaded, or one of its calls failed (the importer's message).
    #[error(transparent)]
    Import(#[from] fmi_import::Error),
}

/// The master's result type.
pub type Result<T> = std::result::Result<T, Error>;
