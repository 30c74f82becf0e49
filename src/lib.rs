//! The pneumatically driven flexible arm of the paper as FMI 2.0 co-simulation models.
//!
//! - [`fmi2`]: one FMI 2.0 co-simulation layer that turns any [`fmi2::Model`] into the C API.
//! - [`actuator`]: the pneumatic cylinder, valve and friction of paper section II-D.
//! - [`arm`]: the flexible bar by assumed modes (II-A to II-C) and the driving linkage (II-E).
//! - [`solvers`]: integrators, kept apart from the models.
//! - [`spring_damper`]: a spring-damper stand-in for the actuator that honours its contract.
//! - [`valve_schedule`]: a piecewise-constant `valve.command` source that closes a system file.

pub mod actuator;
pub mod arm;
pub mod fmi2;
pub mod fmus;
pub mod solvers;
pub mod spring_damper;
pub mod valve_schedule;
