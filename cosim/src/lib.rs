//! The coupled system of the paper: a co-simulation master over the FMI 2.0 C API, the
//! monolithic reference, and the strain-gauge identification of paper III-B.

pub mod error;

pub use error::{Error, Result};
pub use fmi_export_build::report;
pub mod accuracy;
pub mod contract;
pub mod coupling;
pub mod identify;
pub mod plots;
pub mod reference;
pub mod results;
pub mod scenario;

pub use coupling::{run, run_with_progress, Fmus};
pub use results::{ErrorEstimate, Results, Stats};
pub use scenario::{Connected, Scenario, Scheme};
