//! The project's `dist/` writer's library side, on top of the model-agnostic packager
//! `fmi-package` (which zips each FMU with its licences and source commit): [`contract`], the
//! interface contract check of packaged FMUs, shared by the packaging run (which checks what it
//! wrote) and the `check-contract` command; [`references`], the reference results inside each
//! FMU; [`system`], what a system file says of itself; and [`diagram`], a system file's picture
//! drawn from its own geometry (the `diagram` command). What fails is an [`Error`], its cause
//! kept as its source; [`report`] writes the whole chain, as the commands print it.

pub mod contract;
pub mod diagram;
mod error;
pub mod references;
pub mod system;

pub use error::{report, Error};
use fmus::{Fmu, Role};

/// Everything the packaging writes: the project's FMUs and the example of exporting one's own
/// model (`examples/pneumatic-spring`), in FMI 2.0 and FMI 3.0.
pub fn fmus() -> Vec<Fmu> {
    let mut all = fmus::all();
    all.push(Fmu {
        info: &PneumaticSpring::interface::INFO,
        package: "PneumaticSpring",
        role: Role::Example,
        fmi3: true,
    });
    all
}
