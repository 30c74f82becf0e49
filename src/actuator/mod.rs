//! placeholder until the physics lands
pub mod fmu;
