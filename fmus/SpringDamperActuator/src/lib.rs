//! The SpringDamperActuator FMU's shared library: the FMI 2.0 co-simulation API over
//! [`fmus::spring_damper::SpringDamper`].
#![allow(non_snake_case)]

fmi_export::export_fmi2!(fmus::spring_damper::SpringDamper);
