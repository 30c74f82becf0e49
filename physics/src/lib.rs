//! The pneumatically driven flexible arm of the paper, in plain Rust: no FMI here (the crate
//! `fmus` joins these models to the exporter).
//!
//! - [`actuator`]: the pneumatic cylinder, valve and friction of paper section II-D.
//! - [`arm`]: the flexible bar by assumed modes (II-A to II-C) and the driving linkage (II-E).
//! - [`force_law`]: the rod force as a law of the piston's motion, from actuator to arm.
//! - [`error`]: the crate's error type: refused parameters, inputs or state, a step that failed.

pub mod actuator;
pub mod arm;
pub mod error;
pub mod force_law;

pub use error::Error;
