//! What can go wrong in loading, reading and calling an FMU: one variant per failure, with the
//! file, variable or call that makes it, and the error it comes from as its
//! [`source`](std::error::Error::source). A variant's message is its own part only; the caller
//! writes the whole chain (as `fmi_export_build::report` does).

use std::path::PathBuf;

/// Why an FMU could not be loaded, read or called.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A `.fmu` that could not be opened, unpacked or loaded (the source says why).
    #[error("cannot load FMU: {fmu}")]
    Load {
        /// The file, as given.
        fmu: String,
        /// Why.
        source: Box<Error>,
    },
    /// The file could not be opened.
    #[error("cannot open it")]
    Open(#[source] std::io::Error),
    /// No temporary folder to unpack into.
    #[error("cannot create a temporary folder")]
    TempDir(#[source] std::io::Error),
    /// The file is no zip archive, or one that does not unpack.
    #[error("not a readable zip archive")]
    Zip(#[source] zip::result::ZipError),
    /// The archive has no readable `modelDescription.xml`.
    #[error("modelDescription.xml")]
    ReadDescription(#[source] std::io::Error),
    /// `modelDescription.xml` is no well-formed XML.
    #[error("modelDescription.xml is no well-formed XML")]
    Xml(#[source] roxmltree::Error),
    /// An FMI version other than 2.0 and 3.x.
    #[error("fmiVersion {found:?}, expected \"2.0\" or \"3.0\"")]
    FmiVersion {
        /// The version declared, `none` when there is none.
        found: String,
    },
    /// A description without `<CoSimulation>`.
    #[error("no <CoSimulation> element: not a co-simulation FMU")]
    NoCoSimulation,
    /// A description without `<ModelVariables>`.
    #[error("no <ModelVariables>")]
    NoModelVariables,
    /// An element without an attribute it must have.
    #[error("<{element}> has no {attribute}")]
    MissingAttribute {
        /// The element's tag.
        element: String,
        /// The attribute.
        attribute: &'static str,
    },
    /// A variable the master cannot read (the source says why).
    #[error("{name}")]
    Variable {
        /// The variable.
        name: String,
        /// Why.
        source: Box<Error>,
    },
    /// A value reference that is no unsigned 32-bit number.
    #[error("valueReference")]
    ValueReference(#[source] std::num::ParseIntError),
    /// An FMI 2.0 `<ScalarVariable>` without its type element.
    #[error("no type element")]
    NoTypeElement,
    /// A type element the master does not know.
    #[error("unknown type <{0}>")]
    UnknownType(String),
    /// An FMI 3.0 array sized by a structural parameter, which the master does not resolve.
    #[error("a Dimension without start (sized by a structural parameter)")]
    DimensionWithoutStart,
    /// An FMI 3.0 `<Dimension start>` that is no size.
    #[error("Dimension start")]
    DimensionStart(#[source] std::num::ParseIntError),
    /// The platform this importer was built for is none FMI names (fmi-platform's message).
    #[error(transparent)]
    Platform(fmi_platform::Error),
    /// The FMU has no binary for this platform.
    #[error("no binary for {platform}: {} missing", binary.display())]
    NoBinary {
        /// The FMI platform folder.
        platform: String,
        /// The binary looked for, inside the FMU.
        binary: PathBuf,
    },
    /// The binary does not load, or lacks a function of its FMI version.
    #[error("{}", library.display())]
    Library {
        /// The unpacked binary.
        library: PathBuf,
        /// What the loader said.
        source: libloading::Error,
    },
    /// An instance name that is no C string.
    #[error("instance name {name:?} contains a NUL")]
    InstanceName {
        /// The name.
        name: String,
    },
    /// A variable the FMU does not declare.
    #[error("{fmu} has no variable `{name}`")]
    NoVariable {
        /// The FMU, as opened.
        fmu: String,
        /// The variable.
        name: String,
    },
    /// An FMI function that returned Discard, Error, Fatal or Pending (or NULL from
    /// instantiation), with the FMU's last log message.
    #[error("FMU `{instance}`: {call} returned {status}{}", logged(log))]
    Call {
        /// Instance name, e.g. `actuator`.
        instance: String,
        /// The FMI function and what it was asked, e.g. `fmi2DoStep(t = 0, h = 0.001)`.
        call: String,
        /// What it returned.
        status: Status,
        /// The FMU's last log message, empty when it logged nothing.
        log: String,
    },
}

/// The log message as the end of a [`Error::Call`]'s message.
fn logged(log: &str) -> String {
    if log.is_empty() {
        " (it logged nothing)".to_string()
    } else {
        format!(": {log}")
    }
}

/// What a failed FMI call returned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// A status other than OK and Warning; FMI 2.0 and 3.0 number them alike: 2 Discard,
    /// 3 Error, 4 Fatal (2.0 also 5 Pending).
    Code {
        /// `fmi2` or `fmi3`, for its name.
        prefix: &'static str,
        /// The status.
        code: u32,
    },
    /// NULL from an instantiation.
    Null,
}

impl Status {
    /// Whether the FMU discarded the call (a step it could not complete), which a master may
    /// retry, where any other status is final.
    pub fn is_discard(self) -> bool {
        matches!(self, Status::Code { code: 2, .. })
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let Status::Code { prefix, code } = *self else {
            return write!(f, "NULL");
        };
        let name = match code {
            0 => "OK",
            1 => "Warning",
            2 => "Discard",
            3 => "Error",
            4 => "Fatal",
            5 => "Pending",
            _ => " with an unknown status",
        };
        write!(f, "{prefix}{name}")
    }
}

/// The importer's result type.
pub type Result<T> = std::result::Result<T, Error>;
