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

/// Whether an FMU is one of the interface contract's two, a signal source that closes a system
/// file around them, or a stand-in that shows the contract lets one model
/// be swapped for another (both packaged apart, in `dist/extra/`, so `dist/*.fmu` is the contract's two).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    Contract,
    Source,
    SwapIn,
    /// A model of someone else's, exported with the same crates to show how (`examples/`).
    Example,
}

/// One FMU: its interface and the workspace package whose cdylib is its binary.
pub struct Fmu {
    pub info: &'static ModelInfo,
    pub package: &'static str,
    pub role: Role,
    /// Whether its library also exports FMI 3.0 (`export_fmi3!`), for the tests that call it
    /// through FMI 3.0; the packaging reads the same from the built library's exports.
    pub fmi3: bool,
}

/// Every FMU of the project, in packaging order.
pub fn all() -> Vec<Fmu> {
    vec![
        Fmu {
            info: crate::actuator::info(),
            package: "PneumaticActuator",
            role: Role::Contract,
            fmi3: true,
        },
        Fmu {
            info: crate::arm::info(),
            package: "FlexibleArm",
            role: Role::Contract,
            fmi3: true,
        },
        Fmu {
            info: crate::valve_schedule::info(),
            package: "ValveSchedule",
            role: Role::Source,
            fmi3: false,
        },
        Fmu {
            info: crate::spring_damper::info(),
            package: "SpringDamperActuator",
            role: Role::SwapIn,
            fmi3: true,
        },
    ]
}
