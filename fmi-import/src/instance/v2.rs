//! The FMI 2.0 co-simulation calls.

use super::calls::{Call, Calls};
use crate::logger::{callbacks, Log};
use crate::Fmu;
use fmi_sys::fmi2::{self as sys, Fmi2Binding};
use std::ffi::{c_void, CString};

/// A live `fmi2Component`, with the callbacks it was given.
pub struct V2 {
    fmu: Fmu,
    c: sys::fmi2Component,
    _functions: Box<sys::fmi2CallbackFunctions>,
}

fn call(status: sys::fmi2Status, function: &'static str) -> Call {
    Call { status, function }
}

impl V2 {
    /// `fmi2Instantiate` as a co-simulation slave; `None` when the FMU returns NULL.
    pub fn new(fmu: &Fmu, name: &CString, log: &Log) -> Option<Self> {
        let functions = Box::new(callbacks(log));
        let guid = CString::new(fmu.description().guid.clone()).ok()?;
        let resources = CString::new(fmu.resources_uri()).ok()?;
        // SAFETY: all strings are valid C strings; the callbacks and the log are boxed and live
        // as long as the instance.
        let c = unsafe {
            fmu.v2()?.fmi2Instantiate(
                name.as_ptr(),
                sys::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                resources.as_ptr(),
                &*functions,
                0,
                0,
            )
        };
        (!c.is_null()).then(|| V2 {
            fmu: fmu.clone(),
            c,
            _functions: functions,
        })
    }

    fn b(&self) -> &Fmi2Binding {
        self.fmu
            .v2()
            .expect("an FMI 2.0 instance has an FMI 2.0 binding")
    }
}

// SAFETY (every call below): `c` is a live instance of this binding and every buffer holds the
// number of elements passed with it.
impl Calls for V2 {
    fn prefix(&self) -> &'static str {
        "fmi2"
    }
    fn setup(&self, start: f64) -> Call {
        let s = unsafe { self.b().fmi2SetupExperiment(self.c, 0, 0.0, start, 0, 0.0) };
        call(s, "fmi2SetupExperiment")
    }
    fn enter_initialization(&self) -> Call {
        let s = unsafe { self.b().fmi2EnterInitializationMode(self.c) };
        call(s, "fmi2EnterInitializationMode")
    }
    fn exit_initialization(&self) -> Call {
        let s = unsafe { self.b().fmi2ExitInitializationMode(self.c) };
        call(s, "fmi2ExitInitializationMode")
    }
    fn get_reals(&self, vrs: &[u32], out: &mut [f64]) -> Call {
        let s = unsafe {
            self.b()
                .fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        call(s, "fmi2GetReal")
    }
    fn set_reals(&self, vrs: &[u32], values: &[f64]) -> Call {
        let s = unsafe {
            self.b()
                .fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        };
        call(s, "fmi2SetReal")
    }
    fn output_rates(&self, vrs: &[u32], out: &mut [f64]) -> Call {
        let orders = vec![1; vrs.len()];
        let s = unsafe {
            self.b().fmi2GetRealOutputDerivatives(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                out.as_mut_ptr(),
            )
        };
        call(s, "fmi2GetRealOutputDerivatives")
    }
    fn set_input_rates(&self, vrs: &[u32], values: &[f64]) -> Call {
        let orders = vec![1; vrs.len()];
        let s = unsafe {
            self.b().fmi2SetRealInputDerivatives(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                orders.as_ptr(),
                values.as_ptr(),
            )
        };
        call(s, "fmi2SetRealInputDerivatives")
    }
    fn set_integer(&self, vr: u32, value: i32) -> Call {
        let s = unsafe { self.b().fmi2SetInteger(self.c, &vr, 1, &value) };
        call(s, "fmi2SetInteger")
    }
    fn set_boolean(&self, vr: u32, value: bool) -> Call {
        let v = sys::fmi2Boolean::from(value);
        let s = unsafe { self.b().fmi2SetBoolean(self.c, &vr, 1, &v) };
        call(s, "fmi2SetBoolean")
    }
    fn do_step(&self, t: f64, h: f64) -> Call {
        let s = unsafe { self.b().fmi2DoStep(self.c, t, h, 0) };
        call(s, "fmi2DoStep")
    }
    fn get_state(&self, state: &mut *mut c_void) -> Call {
        let s = unsafe { self.b().fmi2GetFMUstate(self.c, state) };
        call(s, "fmi2GetFMUstate")
    }
    fn set_state(&self, state: *mut c_void) -> Call {
        let s = unsafe { self.b().fmi2SetFMUstate(self.c, state) };
        call(s, "fmi2SetFMUstate")
    }
    fn free_state(&self, state: &mut *mut c_void) -> Call {
        let s = unsafe { self.b().fmi2FreeFMUstate(self.c, state) };
        call(s, "fmi2FreeFMUstate")
    }
}

impl Drop for V2 {
    fn drop(&mut self) {
        // SAFETY: `c` is live and freed once; the binding outlives it (the `Fmu` is held).
        unsafe { self.b().fmi2FreeInstance(self.c) }
    }
}
