//! The FlexibleArm FMU's shared library: the FMI 2.0 co-simulation API over
//! [`fmus::arm::FlexibleArmFmu`].
#![allow(non_snake_case)]

fmi_export::export_fmi2!(fmus::arm::FlexibleArmFmu);
