//! The coupled system of the paper: a co-simulation master over the FMI 2.0 C API, the
//! monolithic reference, and the strain-gauge identification of paper III-B.
pub mod identify;
pub mod reference;
