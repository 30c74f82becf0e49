//! The documented defaults: the start values of each FMU's declaration
//! (`modelDescription/<Model>.toml`, where each default's source is given), as constants.

/// `modelDescription/PneumaticActuator.toml`.
pub mod actuator {
    include!(concat!(env!("OUT_DIR"), "/defaults_PneumaticActuator.rs"));
}
