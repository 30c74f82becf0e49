//! What can go wrong in packaging: one variant per failure, with the files, models and values
//! that make it, and the error it comes from as its [`source`](std::error::Error::source). A
//! variant's message is its own part only; [`report`] writes the whole chain, as the command
//! prints it.

use std::path::{Path, PathBuf};
use std::process::ExitStatus;

pub use fmi_export_build::report;

/// Why a model could not be packaged.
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
    #[error("binary of {model} missing: {} (build it)", path.display())]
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
    /// A model's binary without the API of the FMU's FMI version.
    #[error("{} does not export {entry_point}", path.display())]
    NotExported {
        /// The binary.
        path: PathBuf,
        /// The entry point it lacks.
        entry_point: &'static str,
    },
    /// A generated FMI 2.0 description without the model's GUID.
    #[error("{0}'s modelDescription.xml has no guid")]
    NoGuid(String),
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
    /// `cargo build` printed a message that does not read.
    #[error("cargo build's message {0:?}")]
    BuildMessage(String, #[source] serde_json::Error),
    /// A package that is not in the workspace.
    #[error("no package {0} in the workspace")]
    NoPackage(String),
    /// A package whose build gave no shared library.
    #[error("{0} builds no cdylib: its [lib] needs crate-type = [\"cdylib\", …]")]
    NoLibrary(String),
    /// A model whose generated files no build script of the build wrote.
    #[error(
        "no build script wrote {0}.xml, {0}.fmi3.xml and {0}.html: its build.rs calls \
         fmi_export_build::generate_dir, and the [lib] name is the modelName"
    )]
    NoInterface(String),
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
