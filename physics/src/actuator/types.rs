//! The actuator's parameters, inputs and outputs, generated from their one declaration,
//! `modelDescription/PneumaticActuator.toml` (each field's unit, meaning, default and the
//! default's source are there and in its doc).

include!(concat!(env!("OUT_DIR"), "/types_PneumaticActuator.rs"));
