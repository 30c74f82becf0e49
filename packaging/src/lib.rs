//! The project's `dist/` writer's library side, on top of the model-agnostic packager
//! `fmi-package` (which zips each FMU with its licences and source commit): [`listed`], the
//! project's FMUs as its root manifest lists them; [`contract`], the
//! interface contract check of packaged FMUs, shared by the packaging run (which checks what it
//! wrote) and the `check-contract` command; [`references`], the reference results inside each
//! FMU; [`system`], what a system file says of itself; and [`diagram`], a system file's picture
//! drawn from its own geometry (the `diagram` command). What fails is an [`Error`], its cause
//! kept as its source; [`report`] writes the whole chain, as the commands print it.

pub mod contract;
pub mod diagram;
mod error;
mod listed;
pub mod references;
pub mod system;

pub use error::{report, Error};
pub use listed::{listed, Listed, Role};
