//! Drives an FMU's shared library only through the FMI 2.0 C API (libloading via `fmi-sys`), or
//! through the FMI 3.0 one ([`fmi3`]); [`Driver`] is what both offer a test.
#![allow(dead_code)]

pub mod fmi3;

use fmi_sys::fmi2::{self as sys, Fmi2Binding};
use std::ffi::{c_char, c_void, CStr, CString};
use std::path::PathBuf;
use std::sync::{mpsc, Mutex, OnceLock};
use std::time::Duration;

pub const OK: sys::fmi2Status = sys::fmi2Status_fmi2OK;
pub const ERROR: sys::fmi2Status = sys::fmi2Status_fmi2Error;
pub const DISCARD: sys::fmi2Status = sys::fmi2Status_fmi2Discard;

/// Builds the workspace package's cdylib once per process and returns its path: debug for tests,
/// release for benchmarks (the profile this code itself was built with).
pub fn library(package: &str) -> PathBuf {
    library_in(package, cfg!(debug_assertions))
}

/// As [`library`], in the profile asked for (release: for tests that need many calls).
pub fn library_in(package: &str, debug: bool) -> PathBuf {
    let profile = if debug { "debug" } else { "release" };
    static BUILT: OnceLock<Mutex<Vec<String>>> = OnceLock::new();
    let built = BUILT.get_or_init(Default::default);
    let mut built = built.lock().unwrap();
    let key = format!("{package} {profile}");
    if !built.contains(&key) {
        let status = std::process::Command::new(env!("CARGO"))
            .args(["build", "-q", "-p", package])
            .args((profile == "release").then_some("--release"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .status()
            .expect("cargo runs");
        assert!(status.success(), "building {package} failed");
        built.push(key);
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../target"));
    let host = fmi_platform::Platform::host().unwrap();
    target.join(profile).join(host.cdylib(package))
}

/// What the FMU sent to the logger of one instance.
#[derive(Default)]
pub struct Log(pub Mutex<Vec<(sys::fmi2Status, String, String)>>);

impl Log {
    pub fn messages(&self) -> Vec<String> {
        self.0
            .lock()
            .unwrap()
            .iter()
            .map(|(_, _, m)| m.clone())
            .collect()
    }
    pub fn errors(&self) -> usize {
        self.0
            .lock()
            .unwrap()
            .iter()
            .filter(|(s, _, _)| *s == ERROR)
            .count()
    }
    pub fn last(&self) -> String {
        self.messages().last().cloned().unwrap_or_default()
    }

    /// What a logger callback of either version was given, kept in the `Log` at `env`.
    ///
    /// # Safety
    /// `env` is a `Log`; `category` and `message` are C strings.
    pub unsafe fn record(
        env: *mut c_void,
        status: u32,
        category: *const c_char,
        message: *const c_char,
    ) {
        let log = unsafe { &*(env as *const Log) };
        let text = |p: *const c_char| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned();
        log.0
            .lock()
            .unwrap()
            .push((status, text(category), text(message)));
    }
}

/// The logger callback. FMI declares it variadic; stable Rust cannot define a variadic function,
/// and the FMUs of this project never pass variadic arguments (they format in Rust), so a
/// five-argument function is called correctly under the C calling convention of this platform.
unsafe extern "C" fn record(
    env: *mut c_void,
    _name: sys::fmi2String,
    status: sys::fmi2Status,
    category: sys::fmi2String,
    message: sys::fmi2String,
) {
    unsafe { Log::record(env, status, category, message) }
}

pub fn callbacks(log: &Log) -> sys::fmi2CallbackFunctions {
    type Plain = unsafe extern "C" fn(
        *mut c_void,
        sys::fmi2String,
        sys::fmi2Status,
        sys::fmi2String,
        sys::fmi2String,
    );
    type Variadic = unsafe extern "C" fn(
        *mut c_void,
        sys::fmi2String,
        sys::fmi2Status,
        sys::fmi2String,
        sys::fmi2String,
        ...
    );
    // SAFETY: see `record`.
    let logger: sys::fmi2CallbackLogger =
        Some(unsafe { std::mem::transmute::<Plain, Variadic>(record as Plain) });
    sys::fmi2CallbackFunctions {
        logger,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}

/// One loaded FMU binary.
pub struct Fmu {
    pub lib: Fmi2Binding,
    pub guid: String,
}

impl Fmu {
    pub fn load(package: &str, guid: &str) -> Fmu {
        Self::load_from(library(package), guid)
    }

    /// The release build of the FMU, whatever profile the test runs in.
    pub fn load_release(package: &str, guid: &str) -> Fmu {
        Self::load_from(library_in(package, false), guid)
    }

    pub fn load_from(path: PathBuf, guid: &str) -> Fmu {
        // SAFETY: the library is this project's FMU.
        let lib = unsafe { Fmi2Binding::new(path) }.expect("the FMU library loads");
        Fmu {
            lib,
            guid: guid.to_string(),
        }
    }

    /// A new instance; the `Log` and callbacks are boxed so that their addresses stay put.
    pub fn instantiate(&self, name: &str) -> Instance<'_> {
        self.instantiate_with_guid(name, &self.guid.clone())
            .expect("instantiates")
    }

    pub fn instantiate_with_guid(&self, name: &str, guid: &str) -> Option<Instance<'_>> {
        let log = Box::new(Log::default());
        let functions = Box::new(callbacks(&log));
        let name = CString::new(name).unwrap();
        let guid = CString::new(guid).unwrap();
        let resources = CString::new("file:///tmp/no%20such/resources").unwrap();
        let c = unsafe {
            self.lib.fmi2Instantiate(
                name.as_ptr(),
                sys::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                resources.as_ptr(),
                &*functions,
                0,
                0,
            )
        };
        (!c.is_null()).then(|| Instance {
            fmu: self,
            c,
            log,
            _functions: functions,
        })
    }
}

pub struct Instance<'a> {
    pub fmu: &'a Fmu,
    pub c: sys::fmi2Component,
    pub log: Box<Log>,
    _functions: Box<sys::fmi2CallbackFunctions>,
}

impl Instance<'_> {
    fn lib(&self) -> &Fmi2Binding {
        &self.fmu.lib
    }

    pub fn setup(&self, start: f64) -> sys::fmi2Status {
        unsafe {
            self.lib()
                .fmi2SetupExperiment(self.c, 0, 0.0, start, 0, 0.0)
        }
    }
    pub fn enter_init(&self) -> sys::fmi2Status {
        unsafe { self.lib().fmi2EnterInitializationMode(self.c) }
    }
    pub fn exit_init(&self) -> sys::fmi2Status {
        unsafe { self.lib().fmi2ExitInitializationMode(self.c) }
    }
    /// setup, enter and exit Initialization Mode, all asserted OK.
    pub fn initialize(&self) {
        assert_eq!(self.setup(0.0), OK);
        assert_eq!(self.enter_init(), OK, "{}", self.log.last());
        assert_eq!(self.exit_init(), OK, "{}", self.log.last());
    }
    pub fn set_real(&self, vr: u32, value: f64) -> sys::fmi2Status {
        unsafe { self.lib().fmi2SetReal(self.c, &vr, 1, &value) }
    }
    pub fn set_reals(&self, vrs: &[u32], values: &[f64]) -> sys::fmi2Status {
        unsafe {
            self.lib()
                .fmi2SetReal(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr())
        }
    }
    pub fn set_integer(&self, vr: u32, value: i32) -> sys::fmi2Status {
        unsafe { self.lib().fmi2SetInteger(self.c, &vr, 1, &value) }
    }
    pub fn get_real(&self, vr: u32) -> f64 {
        let mut v = f64::NAN;
        let status = unsafe { self.lib().fmi2GetReal(self.c, &vr, 1, &mut v) };
        assert_eq!(status, OK, "fmi2GetReal({vr}): {}", self.log.last());
        v
    }
    pub fn get_reals(&self, vrs: &[u32]) -> Vec<f64> {
        let mut v = vec![f64::NAN; vrs.len()];
        let status = unsafe {
            self.lib()
                .fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        assert_eq!(status, OK, "fmi2GetReal: {}", self.log.last());
        v
    }
    pub fn do_step(&self, t: f64, h: f64) -> sys::fmi2Status {
        unsafe { self.lib().fmi2DoStep(self.c, t, h, 1) }
    }
    pub fn get_state(&self) -> sys::fmi2FMUstate {
        let mut s: sys::fmi2FMUstate = std::ptr::null_mut();
        assert_eq!(unsafe { self.lib().fmi2GetFMUstate(self.c, &mut s) }, OK);
        s
    }
    pub fn set_state(&self, s: sys::fmi2FMUstate) -> sys::fmi2Status {
        unsafe { self.lib().fmi2SetFMUstate(self.c, s) }
    }
    pub fn free_state(&self, mut s: sys::fmi2FMUstate) -> sys::fmi2Status {
        unsafe { self.lib().fmi2FreeFMUstate(self.c, &mut s) }
    }
    pub fn serialize(&self, s: sys::fmi2FMUstate) -> Vec<u8> {
        let mut size = 0usize;
        assert_eq!(
            unsafe { self.lib().fmi2SerializedFMUstateSize(self.c, s, &mut size) },
            OK
        );
        let mut bytes = vec![0u8; size];
        assert_eq!(
            unsafe {
                self.lib()
                    .fmi2SerializeFMUstate(self.c, s, bytes.as_mut_ptr().cast(), size)
            },
            OK
        );
        bytes
    }
    pub fn deserialize(&self, bytes: &[u8]) -> Result<sys::fmi2FMUstate, sys::fmi2Status> {
        let mut s: sys::fmi2FMUstate = std::ptr::null_mut();
        match unsafe {
            self.lib()
                .fmi2DeSerializeFMUstate(self.c, bytes.as_ptr().cast(), bytes.len(), &mut s)
        } {
            OK => Ok(s),
            status => Err(status),
        }
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        unsafe { self.fmu.lib.fmi2FreeInstance(self.c) }
    }
}

/// The calls a test makes through either FMI version's symbols (the status codes are the same
/// numbers in both; FMU states are opaque pointers in both).
pub trait Driver {
    /// FMI 2.0 `fmi2SetupExperiment`; FMI 3.0 keeps `start` for `fmi3EnterInitializationMode`.
    fn setup(&self, start: f64) -> u32;
    fn enter_init(&self) -> u32;
    fn exit_init(&self) -> u32;
    /// The instance's time (`fmi2LastSuccessfulTime`, FMI 3.0's `time` variable).
    fn now(&self) -> f64;
    fn do_step(&self, t: f64, h: f64) -> u32;
    fn set_real(&self, vr: u32, value: f64) -> u32;
    fn set_integer(&self, vr: u32, value: i32) -> u32;
    /// The status and values of a read of `vrs` (FMI 3.0: all elements of each).
    fn try_get_reals(&self, vrs: &[u32]) -> (u32, Vec<f64>);
    /// The value references of every output, in this API's numbering.
    fn outputs(&self) -> Vec<u32>;
    fn get_state(&self, s: &mut *mut c_void) -> u32;
    fn set_state(&self, s: *mut c_void) -> u32;
    fn free_state(&self, s: &mut *mut c_void) -> u32;
    /// The serialized state, `None` if the FMU refuses.
    fn serialized(&self, s: *mut c_void) -> Option<Vec<u8>>;
    fn deserialize(&self, bytes: &[u8]) -> Result<*mut c_void, u32>;
    /// d unknown / d known, with its status.
    fn derivative(&self, unknown: u32, known: u32) -> (u32, f64);
    fn terminate(&self) -> u32;
    fn reset(&self) -> u32;
    /// The last message the FMU logged.
    fn last_log(&self) -> String;
}

impl Driver for Instance<'_> {
    fn setup(&self, start: f64) -> u32 {
        Instance::setup(self, start)
    }
    fn enter_init(&self) -> u32 {
        Instance::enter_init(self)
    }
    fn exit_init(&self) -> u32 {
        Instance::exit_init(self)
    }
    fn now(&self) -> f64 {
        let mut now = f64::NAN;
        let kind = sys::fmi2StatusKind_fmi2LastSuccessfulTime;
        unsafe { self.lib().fmi2GetRealStatus(self.c, kind, &mut now) };
        now
    }
    fn do_step(&self, t: f64, h: f64) -> u32 {
        Instance::do_step(self, t, h)
    }
    fn set_real(&self, vr: u32, value: f64) -> u32 {
        Instance::set_real(self, vr, value)
    }
    fn set_integer(&self, vr: u32, value: i32) -> u32 {
        Instance::set_integer(self, vr, value)
    }
    fn try_get_reals(&self, vrs: &[u32]) -> (u32, Vec<f64>) {
        let mut v = vec![f64::NAN; vrs.len()];
        let s = unsafe {
            self.lib()
                .fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
        };
        (s, v)
    }
    fn outputs(&self) -> Vec<u32> {
        let fmu = fmus::all()
            .into_iter()
            .find(|f| f.info.guid == self.fmu.guid);
        fmu.map(|f| outputs(f.info)).unwrap_or_default()
    }
    fn get_state(&self, s: &mut *mut c_void) -> u32 {
        unsafe { self.lib().fmi2GetFMUstate(self.c, s) }
    }
    fn set_state(&self, s: *mut c_void) -> u32 {
        Instance::set_state(self, s)
    }
    fn free_state(&self, s: &mut *mut c_void) -> u32 {
        unsafe { self.lib().fmi2FreeFMUstate(self.c, s) }
    }
    fn serialized(&self, s: *mut c_void) -> Option<Vec<u8>> {
        let mut size = 0;
        let status = unsafe { self.lib().fmi2SerializedFMUstateSize(self.c, s, &mut size) };
        (status == OK).then(|| self.serialize(s))
    }
    fn deserialize(&self, bytes: &[u8]) -> Result<*mut c_void, u32> {
        Instance::deserialize(self, bytes)
    }
    fn derivative(&self, unknown: u32, known: u32) -> (u32, f64) {
        let (dk, mut du) = (1.0, f64::NAN);
        let s = unsafe {
            self.lib()
                .fmi2GetDirectionalDerivative(self.c, &unknown, 1, &known, 1, &dk, &mut du)
        };
        (s, du)
    }
    fn terminate(&self) -> u32 {
        unsafe { self.lib().fmi2Terminate(self.c) }
    }
    fn reset(&self) -> u32 {
        unsafe { self.lib().fmi2Reset(self.c) }
    }
    fn last_log(&self) -> String {
        self.log.last()
    }
}

/// Value reference of `name` in the generated table of the model.
pub fn vr(info: &fmi_export::ModelInfo, name: &str) -> u32 {
    info.by_name(name)
        .unwrap_or_else(|| panic!("no variable {name}"))
        .vr
}

/// Value references of every output of the model.
pub fn outputs(info: &fmi_export::ModelInfo) -> Vec<u32> {
    info.variables
        .iter()
        .filter(|v| v.causality == fmi_export::Causality::Output)
        .map(|v| v.vr)
        .collect()
}

/// Runs `f` on its own thread and fails the test if it does not return within `seconds`
/// (a hang then fails instead of blocking the test run); a panic of `f` is the test's.
pub fn within<T: Send + 'static>(seconds: u64, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    let worker = std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    match rx.recv_timeout(Duration::from_secs(seconds)) {
        Ok(v) => v,
        Err(mpsc::RecvTimeoutError::Disconnected) => {
            std::panic::resume_unwind(worker.join().expect_err("f panicked"))
        }
        Err(mpsc::RecvTimeoutError::Timeout) => panic!("no answer within {seconds} s"),
    }
}
