//! The FlexibleArm FMU's shared library: the FMI 2.0 co-simulation API over
//! [`flexarm::arm::fmu::FlexibleArmFmu`].
#![allow(non_snake_case)]

flexarm::export_fmi2!(flexarm::arm::fmu::FlexibleArmFmu);
