//! Exports a plain Rust model as an FMI co-simulation FMU.
//!
//! A model is a Rust type implementing [`Model`]: it declares its variables once, in a TOML
//! declaration that the build-time crate `fmi-export-build` turns into the modelDescription, the
//! documentation and a Rust table ([`ModelInfo`]); it builds itself from parameters, recomputes
//! outputs and steps. This crate owns everything else: the C ABI, the call-sequence state
//! machine, pointer and value checks, the panic boundary, logging through the importer's
//! callback and the FMU state (save, restore, serialize).
//!
//! - [`Model`], [`StepError`], [`ModelError`]: the contract a model implements.
//! - [`Error`]: what the layer refuses, the model's error beneath; the importer's log message.
//! - [`Context`]: what the importer told the instance (logger, resources, tolerance, stop time).
//! - [`Values`], [`ModelInfo`], [`Variable`]: the variables, by value reference.
//! - [`fmi2`]: the FMI 2.0 co-simulation API, [`export_fmi2!`].
//! - [`fmi3`]: the FMI 3.0 co-simulation API, [`export_fmi3!`].
//! - [`Instance`], [`Logger`], [`abi`]: what both APIs share.

#![warn(missing_docs)]

pub mod abi;
mod context;
mod error;
mod exports;
pub mod fmi2;
pub mod fmi3;
mod fmu_state;
mod instance;
mod instance_core;
mod logger;
mod model;
mod probe;
mod state;
mod status;
mod uri;
mod values;
mod variables;

pub use context::{Context, Experiment, Log, Severity, Silent};
pub use error::Error;
pub use instance::Instance;
pub use logger::Logger;
pub use model::{BoxError, Model, ModelError, StepError};
pub use state::State;
pub use values::Values;
pub use variables::{
    marker, Causality, Fmi3Variable, Icon, ModelInfo, Unit, VarType, Variability, Variable,
};
