//! The SpringDamperActuator FMU's shared library: the FMI 2.0 co-simulation API over
//! [`flexarm::spring_damper::SpringDamper`].
#![allow(non_snake_case)]

flexarm::export_fmi2!(flexarm::spring_damper::SpringDamper);
