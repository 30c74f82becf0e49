//! Drives an FMU's shared library only through the FMI 3.0 C API (libloading via `fmi-sys`).

use super::{library, library_in, Driver, Log, OK};
use fmi_export::{Fmi3Variable, ModelInfo, VarType};
use fmi_sys::fmi3::{self as sys, Fmi3Binding};
use std::cell::Cell;
use std::ffi::{c_void, CString};
use std::path::PathBuf;

/// The FMI 3.0 logger callback: not variadic, the message as it is.
pub unsafe extern "C" fn record(
    env: *mut c_void,
    status: sys::fmi3Status,
    category: sys::fmi3String,
    message: sys::fmi3String,
) {
    unsafe { Log::record(env, status, category, message) }
}

/// One loaded FMU binary, through its FMI 3.0 symbols.
pub struct Fmu3 {
    pub lib: Fmi3Binding,
    pub info: &'static ModelInfo,
}

impl Fmu3 {
    pub fn load(package: &str, info: &'static ModelInfo) -> Fmu3 {
        Self::load_from(library(package), info)
    }

    /// The release build of the FMU, whatever profile the test runs in.
    pub fn load_release(package: &str, info: &'static ModelInfo) -> Fmu3 {
        Self::load_from(library_in(package, false), info)
    }

    fn load_from(path: PathBuf, info: &'static ModelInfo) -> Fmu3 {
        // SAFETY: the library is this project's FMU.
        let lib = unsafe { Fmi3Binding::new(path) }.expect("the FMU library loads");
        Fmu3 { lib, info }
    }

    /// A new co-simulation instance with the model's token; panics if it is refused.
    pub fn instantiate(&self, name: &str) -> Instance3<'_> {
        self.instantiate_with(name, self.info.guid, false)
            .expect("instantiates")
    }

    /// A new instance with `token` and `event_mode_used`; `None` when refused.
    pub fn instantiate_with(
        &self,
        name: &str,
        token: &str,
        event_mode_used: bool,
    ) -> Option<Instance3<'_>> {
        let log = Box::new(Log::default());
        let name = CString::new(name).unwrap();
        let token = CString::new(token).unwrap();
        let resources = CString::new("/tmp/no such/resources/").unwrap();
        let c = unsafe {
            self.lib.fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                resources.as_ptr(),
                false,
                false,
                event_mode_used,
                false,
                std::ptr::null(),
                0,
                &*log as *const Log as *mut c_void,
                Some(record),
                None,
            )
        };
        (!c.is_null()).then(|| Instance3 {
            fmu: self,
            c,
            log,
            start: Cell::new(0.0),
        })
    }

    /// Instantiates with a recording logger and returns what it logged (for refused arguments).
    pub fn refused_log(&self, token: &str, event_mode_used: bool) -> Vec<String> {
        let log = Log::default();
        let name = CString::new("refused").unwrap();
        let token = CString::new(token).unwrap();
        let c = unsafe {
            self.lib.fmi3InstantiateCoSimulation(
                name.as_ptr(),
                token.as_ptr(),
                std::ptr::null(),
                false,
                false,
                event_mode_used,
                false,
                std::ptr::null(),
                0,
                &log as *const Log as *mut c_void,
                Some(record),
                None,
            )
        };
        assert!(c.is_null(), "instantiated with refused arguments");
        log.messages()
    }
}

pub struct Instance3<'a> {
    pub fmu: &'a Fmu3,
    pub c: sys::fmi3Instance,
    pub log: Box<Log>,
    /// The start time `Driver::setup` sets, for `fmi3EnterInitializationMode`.
    start: Cell<f64>,
}

impl Instance3<'_> {
    pub fn lib(&self) -> &Fmi3Binding {
        &self.fmu.lib
    }

    /// The FMI 3.0 variable named `name`.
    pub fn var(&self, name: &str) -> &'static Fmi3Variable {
        self.fmu
            .info
            .fmi3_variables
            .iter()
            .find(|v| v.name == name)
            .unwrap_or_else(|| panic!("no FMI 3.0 variable {name}"))
    }

    /// How many values `vrs` stand for (unknown ones: 1).
    pub fn count(&self, vrs: &[u32]) -> usize {
        let len = |vr: u32| {
            self.fmu
                .info
                .fmi3_variable(vr)
                .map_or(1, |v| v.scalars().len())
        };
        vrs.iter().map(|&vr| len(vr)).sum()
    }

    pub fn get_f64(&self, vrs: &[u32], n_values: usize) -> (sys::fmi3Status, Vec<f64>) {
        let mut v = vec![f64::NAN; n_values];
        let s = unsafe {
            self.lib()
                .fmi3GetFloat64(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), n_values)
        };
        (s, v)
    }

    /// The values of the variables named, all asserted OK.
    pub fn get(&self, names: &[&str]) -> Vec<f64> {
        let vrs: Vec<u32> = names.iter().map(|n| self.var(n).vr).collect();
        let (s, v) = self.get_f64(&vrs, self.count(&vrs));
        assert_eq!(s, OK, "fmi3GetFloat64 {names:?}: {}", self.log.last());
        v
    }

    pub fn set_f64(&self, vrs: &[u32], values: &[f64]) -> sys::fmi3Status {
        unsafe {
            self.lib().fmi3SetFloat64(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    /// `fmi3DoStep`: the status, `lastSuccessfulTime` and `earlyReturn`.
    pub fn step(&self, t: f64, h: f64) -> (sys::fmi3Status, f64, bool) {
        let (mut event, mut terminate, mut early, mut last) = (true, true, true, f64::NAN);
        let s = unsafe {
            self.lib().fmi3DoStep(
                self.c,
                t,
                h,
                true,
                &mut event,
                &mut terminate,
                &mut early,
                &mut last,
            )
        };
        if s == OK || s == super::DISCARD {
            assert!(!event && !terminate, "no event, no termination");
        }
        (s, last, early)
    }

    /// enter (at the start time set) and exit Initialization Mode, asserted OK.
    pub fn initialize(&self) {
        assert_eq!(self.enter_init(), OK, "{}", self.log.last());
        assert_eq!(self.exit_init(), OK, "{}", self.log.last());
    }
}

impl Driver for Instance3<'_> {
    fn setup(&self, start: f64) -> u32 {
        self.start.set(start);
        OK
    }
    fn enter_init(&self) -> u32 {
        let start = self.start.get();
        unsafe {
            self.lib()
                .fmi3EnterInitializationMode(self.c, false, 0.0, start, false, 0.0)
        }
    }
    fn exit_init(&self) -> u32 {
        unsafe { self.lib().fmi3ExitInitializationMode(self.c) }
    }
    fn now(&self) -> f64 {
        self.get_f64(&[self.fmu.info.fmi3_time_vr], 1).1[0]
    }
    fn do_step(&self, t: f64, h: f64) -> u32 {
        self.step(t, h).0
    }
    /// Sets every element of the variable `vr` (an array: all to `value`).
    fn set_real(&self, vr: u32, value: f64) -> u32 {
        self.set_f64(&[vr], &vec![value; self.count(&[vr])])
    }
    /// `fmi3SetInt64` for an enumeration (as FMI 3.0 sets them), `fmi3SetInt32` otherwise.
    fn set_integer(&self, vr: u32, value: i32) -> u32 {
        let n = self.count(&[vr]);
        let info = self.fmu.info;
        let ty = info
            .fmi3_variable(vr)
            .map(|v| info.variables[v.first as usize].ty);
        let enumeration = ty == Some(VarType::Enumeration);
        unsafe {
            if enumeration {
                let values = vec![i64::from(value); n];
                self.lib().fmi3SetInt64(self.c, &vr, 1, values.as_ptr(), n)
            } else {
                let values = vec![value; n];
                self.lib().fmi3SetInt32(self.c, &vr, 1, values.as_ptr(), n)
            }
        }
    }
    fn try_get_reals(&self, vrs: &[u32]) -> (u32, Vec<f64>) {
        self.get_f64(vrs, self.count(vrs))
    }
    fn outputs(&self) -> Vec<u32> {
        let info = self.fmu.info;
        let output = |v: &&Fmi3Variable| {
            info.variables[v.first as usize].causality == fmi_export::Causality::Output
        };
        info.fmi3_variables
            .iter()
            .filter(output)
            .map(|v| v.vr)
            .collect()
    }
    fn get_state(&self, s: &mut *mut c_void) -> u32 {
        unsafe { self.lib().fmi3GetFMUState(self.c, s) }
    }
    fn set_state(&self, s: *mut c_void) -> u32 {
        unsafe { self.lib().fmi3SetFMUState(self.c, s) }
    }
    fn free_state(&self, s: &mut *mut c_void) -> u32 {
        unsafe { self.lib().fmi3FreeFMUState(self.c, s) }
    }
    fn serialized(&self, s: *mut c_void) -> Option<Vec<u8>> {
        let mut size = 0usize;
        if unsafe { self.lib().fmi3SerializedFMUStateSize(self.c, s, &mut size) } != OK {
            return None;
        }
        let mut bytes = vec![0u8; size];
        let status = unsafe {
            self.lib()
                .fmi3SerializeFMUState(self.c, s, bytes.as_mut_ptr(), size)
        };
        (status == OK).then_some(bytes)
    }
    fn deserialize(&self, bytes: &[u8]) -> Result<*mut c_void, u32> {
        let mut s: sys::fmi3FMUState = std::ptr::null_mut();
        match unsafe {
            self.lib()
                .fmi3DeserializeFMUState(self.c, bytes.as_ptr(), bytes.len(), &mut s)
        } {
            OK => Ok(s),
            status => Err(status),
        }
    }
    fn derivative(&self, unknown: u32, known: u32) -> (u32, f64) {
        let (seed, mut out) = (1.0, f64::NAN);
        let s = unsafe {
            self.lib()
                .fmi3GetDirectionalDerivative(self.c, &unknown, 1, &known, 1, &seed, 1, &mut out, 1)
        };
        (s, out)
    }
    fn terminate(&self) -> u32 {
        unsafe { self.lib().fmi3Terminate(self.c) }
    }
    fn reset(&self) -> u32 {
        unsafe { self.lib().fmi3Reset(self.c) }
    }
    fn last_log(&self) -> String {
        self.log.last()
    }
}

impl Drop for Instance3<'_> {
    fn drop(&mut self) {
        unsafe { self.fmu.lib.fmi3FreeInstance(self.c) }
    }
}
