//! The logger callbacks handed to `fmi2Instantiate` and `fmi3InstantiateCoSimulation`: they keep
//! every message of one instance.

use fmi_sys::fmi2 as sys;
use fmi_sys::fmi3 as sys3;
use std::ffi::{c_char, c_void, CStr};
use std::sync::Mutex;

/// Messages an instance sent: (status, category, text); the status numbers of FMI 2.0 and 3.0
/// agree from OK to Fatal.
#[derive(Default)]
pub struct Log(Mutex<Vec<(u32, String, String)>>);

impl Log {
    /// The latest message, empty when there is none.
    pub fn last(&self) -> String {
        self.0
            .lock()
            .map(|m| m.last().map(|(_, _, t)| t.clone()).unwrap_or_default())
            .unwrap_or_default()
    }

    /// Every message as `category: text`.
    pub fn messages(&self) -> Vec<String> {
        self.0
            .lock()
            .map(|m| m.iter().map(|(_, c, t)| format!("{c}: {t}")).collect())
            .unwrap_or_default()
    }
}

/// FMI 2.0 declares the logger variadic (a printf format and its arguments). Stable Rust cannot
/// define a variadic function; under the C calling convention of x86-64 and aarch64 Linux a
/// function that takes the five fixed arguments is called correctly and ignores the rest. The
/// message is kept as the format string, `%%` shown as `%`: FMUs that pass format arguments
/// (this project's do not) show their placeholders unexpanded.
unsafe extern "C" fn record(
    env: *mut c_void,
    _instance: sys::fmi2String,
    status: sys::fmi2Status,
    category: sys::fmi2String,
    message: sys::fmi2String,
) {
    // SAFETY: as in `keep`.
    unsafe { keep(env, status, category, message, true) }
}

/// The FMI 3.0 logger: a plain message, no format.
pub unsafe extern "C" fn record3(
    env: sys3::fmi3InstanceEnvironment,
    status: sys3::fmi3Status,
    category: sys3::fmi3String,
    message: sys3::fmi3String,
) {
    // SAFETY: as in `keep`.
    unsafe { keep(env, status, category, message, false) }
}

/// Stores one message in the `Log` at `env`.
///
/// # Safety
/// `env` is the `Log` the instance was given, alive for the instance's life; the strings are
/// NULL or NUL-terminated and valid for the call.
unsafe fn keep(
    env: *mut c_void,
    status: u32,
    category: *const c_char,
    message: *const c_char,
    format: bool,
) {
    let text = |p: *const c_char| {
        if p.is_null() {
            String::new()
        } else {
            // SAFETY: FMI strings are NUL-terminated and valid for the call.
            unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
        }
    };
    let message = text(message);
    let message = if format {
        message.replace("%%", "%")
    } else {
        message
    };
    // SAFETY: see the function's contract.
    let log = unsafe { &*(env as *const Log) };
    if let Ok(mut m) = log.0.lock() {
        m.push((status, text(category), message));
    }
}

/// Callback functions that record into `log` (which must stay at its address while in use).
pub fn callbacks(log: &Log) -> sys::fmi2CallbackFunctions {
    type Fixed = unsafe extern "C" fn(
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
    let logger = Some(unsafe { std::mem::transmute::<Fixed, Variadic>(record as Fixed) });
    sys::fmi2CallbackFunctions {
        logger,
        allocateMemory: None,
        freeMemory: None,
        stepFinished: None,
        componentEnvironment: log as *const Log as *mut c_void,
    }
}
