//! What can go wrong in writing `dist/`, checking and drawing: one variant per failure, with
//! the files, models and values that make it, and the error it comes from as its
//! [`source`](std::error::Error::source); what the packager beneath refuses is its
//! [`fmi_package::Error`]. A variant's message is its own part only; [`report`] writes the
//! whole chain, as the commands print it.

use std::path::PathBuf;

pub use fmi_package::report;

/// Why a file could not be packaged, checked or drawn.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// What the model-agnostic packager refused (its message and sources are fmi-package's).
    #[error(transparent)]
    Package(#[from] fmi_package::Error),
    /// A file could not be removed.
    #[error("cannot remove {}", path.display())]
    Remove {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The repository's `docs/contract.json` does not read.
    #[error("docs/contract.json")]
    ContractJson(#[source] serde_json::Error),
    /// A modelDescription without a CoSimulation element.
    #[error("no CoSimulation element")]
    NoCoSimulation,
    /// A model the contract does not speak of.
    #[error("modelIdentifier {0:?} is not in the contract")]
    NotInContract(String),
    /// An FMU that could not be checked against the contract.
    #[error("{}", fmu.display())]
    Check {
        /// The FMU.
        fmu: PathBuf,
        /// Why it could not be checked.
        source: Box<Error>,
    },
    /// A contract FMU that breaches the contract (and was therefore removed).
    #[error("{} breaches the contract: {}", fmu.display(), breaches.join("; "))]
    Breaches {
        /// The FMU.
        fmu: PathBuf,
        /// Each breach.
        breaches: Vec<String>,
    },
    /// A system file's component without its geometry.
    #[error("{element}: no ssd:ElementGeometry")]
    NoElementGeometry {
        /// The component.
        element: String,
    },
    /// A coordinate of a component's geometry missing or no number.
    #[error("{element}: ElementGeometry {attribute} missing")]
    ElementGeometry {
        /// The component.
        element: String,
        /// `x1`, `y1`, `x2` or `y2`.
        attribute: &'static str,
    },
    /// A path without a file name.
    #[error("{} has no file name", path.display())]
    NoFileName {
        /// The path.
        path: PathBuf,
    },
    /// A reference case that sets what is no input of its FMU.
    #[error("case {case}: `{input}` is no input")]
    NotAnInput {
        /// The case.
        case: String,
        /// What it sets.
        input: String,
    },
    /// A reference case that failed on the packaged FMU.
    #[error("{}, case {case}", fmu.display())]
    Reference {
        /// The FMU.
        fmu: PathBuf,
        /// The case.
        case: String,
        /// What the importer said.
        source: Box<fmi_import::Error>,
    },
    /// A model's description that the importer cannot read.
    #[error("the model's description")]
    Description(#[source] Box<fmi_import::Error>),
    /// The root manifest's list of FMUs does not read.
    #[error("the list of FMUs in the root Cargo.toml ([workspace.metadata] fmus)")]
    List(#[source] serde_json::Error),
    /// The coupled run of the paper's experiment for the references failed.
    #[error("the paper's experiment for the references")]
    PaperRun(#[source] Box<cosim::Error>),
    /// The coupled run's column does not hold what the references need.
    #[error("the coupled run's column {column}")]
    PaperColumn {
        /// The column.
        column: String,
        /// What the results said.
        source: Box<cosim::Error>,
    },
    /// The coupled run has fewer rows than the references need.
    #[error("the coupled run has {rows} rows of {column}")]
    PaperRows {
        /// The column.
        column: String,
        /// How many rows it has.
        rows: usize,
    },
    /// A row of the coupled run off its time.
    #[error("the coupled run's row {row} is at {time} s, not {expected} s")]
    PaperTime {
        /// The row.
        row: usize,
        /// Its time (s).
        time: f64,
        /// The time it should be at (s).
        expected: f64,
    },
    /// The arm's rod.staticForce at its defaults could not be found.
    #[error("the arm's static force at its defaults")]
    StaticForce(#[source] Box<dyn std::error::Error + Send + Sync>),
    /// A name the system file would write unescaped that is no structured name.
    #[error("{0:?} is not a structured name")]
    NotStructured(String),
    /// Two FMUs of a system defining one unit differently.
    #[error("unit {unit:?}: {fmu} and another FMU define it differently")]
    UnitConflict {
        /// The unit.
        unit: String,
        /// The FMU that differs.
        fmu: String,
    },
    /// An input two components would feed.
    #[error("{component}.{input}: both {first} and {second} output it")]
    TwoFeeds {
        /// The component.
        component: String,
        /// The input.
        input: String,
        /// One component that outputs it.
        first: String,
        /// Another.
        second: String,
    },
    /// A model without a parameter the system binds.
    #[error("{model} declares no parameter {parameter}")]
    NoParameter {
        /// The model.
        model: String,
        /// The parameter.
        parameter: String,
    },
    /// A parameter two FMUs declare with different defaults (or without one).
    #[error(
        "{parameter}: the two FMUs' defaults differ ({first:?} and {second:?}); the system needs \
         one value"
    )]
    DefaultsDiffer {
        /// The parameter.
        parameter: String,
        /// One FMU's default.
        first: Option<f64>,
        /// The other's.
        second: Option<f64>,
    },
    /// A model the packaging does not know.
    #[error("no FMU {0}")]
    NoFmu(String),
}
