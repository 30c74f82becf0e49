//! Packages a model exported with `fmi-export` into `.fmu` files, knowing no model in
//! particular: [`Interface`], what the model's build script generated (its modelDescriptions,
//! documentation, terminals and icon); [`binary`], its libraries, each checked to carry the
//! model's GUID; [`archive`], which zips both deterministically; [`licenses`], [`provenance`]
//! and [`release`], what each file says of itself (the licences of every crate in its binaries,
//! the commit it was built from, its version); [`cargo`], the build that makes the libraries
//! and tells where the generated files are. The command `fmi-package` does all of it for the
//! packages it is given; a project that writes more (system files, reference results) calls the
//! same functions. What fails is an [`Error`], its cause kept as its source; [`report`] writes
//! the whole chain, as the command prints it.

pub mod archive;
pub mod binary;
pub mod cargo;
mod error;
mod interface;
pub mod licenses;
pub mod provenance;
pub mod release;
mod version;

pub use error::{report, Error};
pub use interface::Interface;
pub use version::Version;
