//! The project's FMUs: each model of the crate `physics` joined to `fmi-export` through its
//! declaration in `modelDescription/<Model>.toml`, and the package whose cdylib is its binary.
//!
//! - [`actuator`]: PneumaticActuator, over `physics::actuator`.
//! - [`arm`]: FlexibleArm, over `physics::arm`.
//! - [`spring_damper`]: a spring-damper stand-in for the actuator that honours its contract.
//! - [`valve_schedule`]: a piecewise-constant `valve.command` source that closes a system file.

pub mod actuator;
pub mod arm;
pub mod spring_damper;
pub mod valve_schedule;

use fmi_export::ModelInfo;

/// One FMU of this crate: its interface and the workspace package whose cdylib is its binary.
/// (Which FMUs the project ships, and where, the root manifest lists: see `packaging`.)
pub struct Fmu {
    pub info: &'static ModelInfo,
    pub package: &'static str,
    /// Whether its library also exports FMI 3.0 (`export_fmi3!`), for the tests that call it
    /// through FMI 3.0; the packaging reads the same from the built library's exports.
    pub fmi3: bool,
}

/// Every FMU whose adapter this crate holds, for the tests that drive each through its C API.
pub fn all() -> Vec<Fmu> {
    vec![
        Fmu {
            info: crate::actuator::info(),
            package: "PneumaticActuator",
            fmi3: true,
        },
        Fmu {
            info: crate::arm::info(),
            package: "FlexibleArm",
            fmi3: true,
        },
        Fmu {
            info: crate::valve_schedule::info(),
            package: "ValveSchedule",
            fmi3: false,
        },
        Fmu {
            info: crate::spring_damper::info(),
            package: "SpringDamperActuator",
            fmi3: true,
        },
    ]
}
