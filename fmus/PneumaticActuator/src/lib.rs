//! The PneumaticActuator FMU's shared library: the FMI 2.0 co-simulation API over
//! [`flexarm::actuator::fmu::PneumaticActuator`].
#![allow(non_snake_case)]

flexarm::export_fmi2!(flexarm::actuator::fmu::PneumaticActuator);
