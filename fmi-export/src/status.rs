//! The status codes, the same C enum values in FMI 2.0 (`fmi2Status`) and FMI 3.0
//! (`fmi3Status`), checked at compile time.

use std::ffi::c_uint;

/// A status code: `fmi2Status` and `fmi3Status` are the same C enum values.
pub type Status = c_uint;
/// `fmi2OK`, `fmi3OK`.
pub const OK: Status = 0;
/// `fmi2Warning`, `fmi3Warning`.
pub const WARNING: Status = 1;
/// `fmi2Discard`, `fmi3Discard`.
pub const DISCARD: Status = 2;
/// `fmi2Error`, `fmi3Error`.
pub const ERROR: Status = 3;

const _: () = {
    use fmi_sys::{fmi2, fmi3};
    assert!(fmi2::fmi2Status_fmi2OK == OK && fmi3::fmi3Status_fmi3OK == OK);
    assert!(fmi2::fmi2Status_fmi2Warning == WARNING && fmi3::fmi3Status_fmi3Warning == WARNING);
    assert!(fmi2::fmi2Status_fmi2Discard == DISCARD && fmi3::fmi3Status_fmi3Discard == DISCARD);
    assert!(fmi2::fmi2Status_fmi2Error == ERROR && fmi3::fmi3Status_fmi3Error == ERROR);
};
