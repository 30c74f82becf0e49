//! The PneumaticActuator FMU: the FMI layer's view of [`super::Actuator`].

/// Variable table, value references and GUID, generated from `modelDescription/PneumaticActuator.toml`.
pub mod interface {
    include!(concat!(env!("OUT_DIR"), "/PneumaticActuator.rs"));
}

pub fn info() -> &'static crate::fmi2::ModelInfo {
    &interface::INFO
}
