//! FMI 2.0 co-simulation over any [`Model`](crate::Model).
//!
//! The C ABI ([`export_fmi2!`](crate::export_fmi2)), the call-sequence state machine
//! ([`state`]), pointer and value checks, logging through the importer's callback, the FMU state
//! (save, restore, serialize). It follows the idea of the Modelica Association's Reference FMUs
//! (one `fmi2Functions.c` over many `model.c`), with Rust types instead of masks.

mod export;
pub mod ffi;
pub mod state;
