//! The FMUs this project builds: each one's interface and the crate that builds its binary.

use crate::fmi2::ModelInfo;

/// One FMU: its interface and the workspace package whose cdylib is its binary.
pub struct Fmu {
    pub info: &'static ModelInfo,
    pub package: &'static str,
}

/// Every FMU of the project, in packaging order.
pub fn all() -> Vec<Fmu> {
    vec![
        Fmu {
            info: crate::actuator::fmu::info(),
            package: "PneumaticActuator",
        },
        Fmu {
            info: crate::arm::fmu::info(),
            package: "FlexibleArm",
        },
    ]
}
