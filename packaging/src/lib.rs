//! The packaging tool's library side: the interface contract check of packaged FMUs, shared by
//! the packaging run (which checks what it wrote) and the `check-contract` command.

pub mod contract;
