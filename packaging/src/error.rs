//! What can go wrong in packaging, checking and drawing: one variant per failure, with the files,
//! models and values that make it, and the error it comes from as its
//! [`source`](std::error::Error::source). A variant's message is its own part only;
//! [`report`] writes the whole chain, as the commands print it.

use std::path::{Path, PathBuf};
use std::process::ExitStatus;

pub use fmi_export_build::report;

/// Why a file could not be packaged, checked or drawn.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A file could not be read.
    #[error("cannot read {}", path.display())]
    Read {
        /// The file or folder.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("cannot write {}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// A folder could not be made.
    #[error("cannot create the folder {}", path.display())]
    CreateDir {
        /// The folder.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// A file could not be removed.
    #[error("cannot remove {}", path.display())]
    Remove {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// A zip archive could not be opened or written.
    #[error("zip archive {}", path.display())]
    Zip {
        /// The archive.
        path: PathBuf,
        /// What the zip crate said.
        source: zip::result::ZipError,
    },
    /// A member of a zip archive is missing or does not read.
    #[error("{}: {member}", archive.display())]
    ZipMember {
        /// The archive.
        archive: PathBuf,
        /// The member's name.
        member: String,
        /// What the zip crate said.
        source: zip::result::ZipError,
    },
    /// A member of a zip archive could not be read to its end.
    #[error("{}: {member}", archive.display())]
    ReadMember {
        /// The archive.
        archive: PathBuf,
        /// The member's name.
        member: String,
        /// What the reader said.
        source: std::io::Error,
    },
    /// Text that is not UTF-8.
    #[error("{what} is not UTF-8")]
    NotUtf8 {
        /// Whose text.
        what: String,
        /// Where it stops being UTF-8.
        source: std::string::FromUtf8Error,
    },
    /// An XML document that does not parse.
    #[error("{what}")]
    Xml {
        /// Which document.
        what: String,
        /// What the XML reader said, with the position.
        source: roxmltree::Error,
    },
    /// The generated documentation page has no `</body>` to put the packaging's section before.
    #[error("documentation/index.html has no </body>")]
    PageWithoutBody,
    /// A Rust target or platform FMI has no name for (the message is fmi-platform's).
    #[error(transparent)]
    Platform(fmi_platform::Error),
    /// Two binaries for one place in an FMU.
    #[error("{}: two binaries for {member}", fmu.display())]
    TwoBinaries {
        /// The FMU.
        fmu: PathBuf,
        /// The place, `binaries/<folder>/<file>`.
        member: String,
    },
    /// A model's binary is not there.
    #[error("binary of {model} missing: {} (build it, or drop --no-build)", path.display())]
    MissingBinary {
        /// The model.
        model: String,
        /// Where it was looked for.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// A model's binary built from another interface.
    #[error("{} is stale: it does not carry {model}'s GUID {guid} (rebuild it)", path.display())]
    StaleBinary {
        /// The binary.
        path: PathBuf,
        /// The model.
        model: String,
        /// The GUID it lacks.
        guid: String,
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
    /// cargo could not be started.
    #[error("cannot run cargo")]
    RunCargo(#[source] std::io::Error),
    /// A cargo command that failed.
    #[error("{command} failed: {stderr}")]
    Cargo {
        /// The command line.
        command: String,
        /// What it printed on standard error.
        stderr: String,
    },
    /// `cargo build` of the libraries failed.
    #[error("cargo build failed ({0})")]
    Build(ExitStatus),
    /// `cargo metadata` printed what does not read.
    #[error("cargo metadata")]
    Metadata(#[source] serde_json::Error),
    /// `cargo tree` printed a crate before any root.
    #[error("cargo tree: a crate before its root")]
    TreeWithoutRoot,
    /// `cargo tree` printed nothing of a package.
    #[error("cargo tree printed no tree of {package}")]
    NoTree {
        /// The package.
        package: String,
    },
    /// One crate of one version from two sources.
    #[error("{name} {version} comes from two sources")]
    TwoSources {
        /// The crate.
        name: String,
        /// Its version.
        version: String,
    },
    /// A crate `cargo tree` lists that `cargo metadata` does not.
    #[error("cargo metadata lists no {name} {version}")]
    NotInMetadata {
        /// The crate.
        name: String,
        /// Its version.
        version: String,
    },
    /// A package and target the inventory has no crate list of.
    #[error("no crate list of {package} for {target}: not in the inventory")]
    NoCrateList {
        /// The package.
        package: String,
        /// The Rust target.
        target: String,
    },
    /// A crate without licence files, neither its own nor supplied.
    #[error(
        "{name} {version} ships no licence file (LICENSE*, COPYING*, NOTICE*, … in {}): copy its \
         licence texts from its repository ({}) into {}, or drop the crate",
        dir.display(),
        repository.as_deref().unwrap_or("not stated"),
        supplement.display()
    )]
    NoLicence {
        /// The crate.
        name: String,
        /// Its version.
        version: String,
        /// Its package's folder.
        dir: Box<Path>,
        /// Its repository, as its Cargo.toml states it.
        repository: Option<String>,
        /// Where the project would supply its texts.
        supplement: Box<Path>,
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
    /// A model without reference cases.
    #[error("no reference case for {0}")]
    NoCase(String),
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
    /// A `--binary` argument that is not `MODEL:PLATFORM=PATH`.
    #[error("--binary {0:?}: expected MODEL:PLATFORM=PATH")]
    BinaryArgument(String),
    /// A `--binary` argument whose platform FMI has no name for.
    #[error("--binary {argument:?}")]
    BinaryPlatform {
        /// The argument.
        argument: String,
        /// fmi-platform's error.
        #[source]
        platform: fmi_platform::Error,
    },
}
