//! placeholder
pub mod ggl;
