//! The FlexibleArm FMU's shared library: the FMI 2.0 and the FMI 3.0 co-simulation API over
//! [`fmus::arm::FlexibleArmFmu`], one binary for both (the two share no symbol).
#![allow(non_snake_case)]

fmi_export::export_fmi2!(fmus::arm::FlexibleArmFmu);
fmi_export::export_fmi3!(fmus::arm::FlexibleArmFmu);
