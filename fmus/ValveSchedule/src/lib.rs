//! The ValveSchedule FMU's shared library: the FMI 2.0 co-simulation API over
//! [`fmus::valve_schedule::ValveSchedule`].
#![allow(non_snake_case)]

fmi_export::export_fmi2!(fmus::valve_schedule::ValveSchedule);
