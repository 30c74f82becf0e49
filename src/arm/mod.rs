//! placeholder
pub mod mechanism;
