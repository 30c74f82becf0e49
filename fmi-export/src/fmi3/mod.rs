//! FMI 3.0 co-simulation over any [`Model`](crate::Model), from the same declaration and the
//! same [`Instance`](crate::Instance) as FMI 2.0.
//!
//! The C ABI ([`export_fmi3!`](crate::export_fmi3)), the FMI 3.0 call-sequence table
//! ([`state`]), and the mapping of FMI 3.0's value references, arrays and types onto the
//! model's scalars ([`ffi`]).

mod export;
pub mod ffi;
pub mod state;
