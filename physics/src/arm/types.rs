//! The arm's parameters, inputs and outputs, generated from their one declaration,
//! `modelDescription/FlexibleArm.toml` (each field's unit, meaning, default and the default's
//! source are there and in its doc).
#![allow(clippy::approx_constant)] // the start values are the declared decimals, not constants

include!(concat!(env!("OUT_DIR"), "/types_FlexibleArm.rs"));
