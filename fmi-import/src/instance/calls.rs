//! What the master calls on an instance, the same for every FMI version: each call returns the
//! version's status and the name of the function that gave it, for messages.

use std::ffi::c_void;

/// The outcome of one FMI function.
pub struct Call {
    /// FMI 2.0 and 3.0 number their statuses alike: 0 OK, 1 Warning, 2 Discard, 3 Error,
    /// 4 Fatal (2.0 also 5 Pending).
    pub status: u32,
    pub function: &'static str,
}

/// One instance's FMI functions. Value references are the master's (see
/// `description::Variable::vr`).
pub trait Calls {
    /// `fmi2` or `fmi3`, for status names.
    fn prefix(&self) -> &'static str;
    fn setup(&self, start: f64) -> Call;
    fn enter_initialization(&self) -> Call;
    fn exit_initialization(&self) -> Call;
    fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> Call;
    fn set_reals(&self, vrs: &[u32], values: &[f64]) -> Call;
    /// First derivatives of outputs.
    fn output_rates(&self, vrs: &[u32], out: &mut [f64]) -> Call;
    /// First derivatives of inputs over the next step.
    fn set_input_rates(&self, vrs: &[u32], values: &[f64]) -> Call;
    fn set_integer(&self, vr: u32, value: i32) -> Call;
    fn set_boolean(&self, vr: u32, value: bool) -> Call;
    fn do_step(&self, t: f64, h: f64) -> Call;
    /// `*state`: NULL for a new one, or one to overwrite.
    fn get_state(&self, state: &mut *mut c_void) -> Call;
    fn set_state(&self, state: *mut c_void) -> Call;
    fn free_state(&self, state: &mut *mut c_void) -> Call;
}
