//! The ValveSchedule FMU's shared library: the FMI 2.0 co-simulation API over
//! [`flexarm::valve_schedule::ValveSchedule`].
#![allow(non_snake_case)]

flexarm::export_fmi2!(flexarm::valve_schedule::ValveSchedule);
