//! Messages to the importer's logger callback, with its `componentEnvironment`.

use crate::context::{Log, Severity};
use fmi_sys::fmi2 as sys;
use std::ffi::CString;

/// Positions in [`ModelInfo::log_categories`](crate::ModelInfo::log_categories).
const ERROR: usize = 0;
const WARNING: usize = 1;
const CALLS: usize = 2;
const MODEL: usize = 3;

/// The importer's logger and what it asked to see.
pub struct Logger {
    callback: sys::fmi2CallbackLogger,
    environment: sys::fmi2ComponentEnvironment,
    instance_name: CString,
    /// The model's declared categories.
    categories: &'static [&'static str; 4],
    /// `logCalls` and `logModel` are reported only when debug logging is on for them.
    calls_enabled: bool,
    model_enabled: bool,
}

// The callback and environment belong to the importer, which calls this instance from one thread
// at a time (FMI 2.0 section 2.1.5); the logger holds nothing shared with other instances.
unsafe impl Send for Logger {}

impl Logger {
    /// A logger for the instance `instance_name`, reporting through `callback` (may be NULL:
    /// then nothing is reported).
    pub fn new(
        callback: sys::fmi2CallbackLogger,
        environment: sys::fmi2ComponentEnvironment,
        instance_name: &str,
        categories: &'static [&'static str; 4],
    ) -> Self {
        Logger {
            callback,
            environment,
            instance_name: c_string(instance_name),
            categories,
            calls_enabled: false,
            model_enabled: false,
        }
    }

    /// The name the importer gave the instance.
    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// `fmi2SetDebugLogging`: no categories means all of them.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        if let Some(bad) = categories.iter().find(|c| !self.categories.contains(c)) {
            return Err(format!(
                "unknown log category {bad:?}; known: {}",
                self.categories.join(", ")
            ));
        }
        let asked = |i: usize| categories.is_empty() || categories.contains(&self.categories[i]);
        if asked(CALLS) {
            self.calls_enabled = on;
        }
        if asked(MODEL) {
            self.model_enabled = on;
        }
        Ok(())
    }

    /// An error, category `logStatusError`.
    pub fn error(&self, message: &str) {
        self.send(sys::fmi2Status_fmi2Error, ERROR, message);
    }

    /// A warning, category `logStatusWarning`.
    pub fn warning(&self, message: &str) {
        self.send(sys::fmi2Status_fmi2Warning, WARNING, message);
    }

    /// A step that stopped early (`fmi2Discard`), in the warning category.
    pub fn discard(&self, message: &str) {
        self.send(sys::fmi2Status_fmi2Discard, WARNING, message);
    }

    /// A trace of a call, when the importer switched `logCalls` on.
    pub fn call(&self, message: impl FnOnce() -> String) {
        if self.calls_enabled {
            self.send(sys::fmi2Status_fmi2OK, CALLS, &message());
        }
    }

    /// The message is formatted here; `%` is escaped because the callback treats it as a format.
    fn send(&self, status: sys::fmi2Status, category: usize, message: &str) {
        let Some(callback) = self.callback else {
            return;
        };
        let category = c_string(self.categories[category]);
        let message = c_string(&message.replace('%', "%%"));
        // SAFETY: the importer gave us this callback for this purpose; all strings are valid and
        // NUL-terminated for the duration of the call.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                status,
                category.as_ptr(),
                message.as_ptr(),
            )
        };
    }
}

impl Log for Logger {
    fn log(&self, severity: Severity, message: &str) {
        match severity {
            Severity::Info if self.model_enabled => {
                self.send(sys::fmi2Status_fmi2OK, MODEL, message)
            }
            Severity::Info => {}
            Severity::Warning => self.warning(message),
        }
    }
}

/// A C string, with any interior NUL replaced so that nothing is lost silently.
pub fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{FFFD}")).unwrap_or_default()
}
