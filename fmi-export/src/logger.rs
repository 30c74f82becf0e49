//! Messages to the importer's logger callback (FMI 2.0's or FMI 3.0's), with its environment.

use crate::context::{Log, Severity};
use crate::status::{Status, DISCARD, ERROR, OK, WARNING};
use fmi_sys::{fmi2, fmi3};
use std::ffi::CString;

/// Positions in [`ModelInfo::log_categories`](crate::ModelInfo::log_categories).
const ERROR_CATEGORY: usize = 0;
const WARNING_CATEGORY: usize = 1;
const CALLS: usize = 2;
const MODEL: usize = 3;

/// The importer's callback, as the FMI version defines it (either may be NULL: then nothing is
/// reported).
enum Callback {
    /// `fmi2CallbackLogger`: printf-like, with the instance's name.
    Fmi2(fmi2::fmi2CallbackLogger, fmi2::fmi2ComponentEnvironment),
    /// `fmi3LogMessageCallback`: the message as it is.
    Fmi3(fmi3::fmi3LogMessageCallback, fmi3::fmi3InstanceEnvironment),
}

/// The importer's logger and what it asked to see.
pub struct Logger {
    callback: Callback,
    instance_name: CString,
    /// The model's declared categories.
    categories: &'static [&'static str; 4],
    /// `logCalls` and `logModel` are reported only when debug logging is on for them.
    calls_enabled: bool,
    model_enabled: bool,
}

// The callback and environment belong to the importer, which calls this instance from one thread
// at a time (FMI 2.0 section 2.1.5, FMI 3.0 section 2.2.2); the logger holds nothing shared with other instances.
unsafe impl Send for Logger {}

impl Logger {
    /// A logger for the FMI 2.0 instance `instance_name`, reporting through `callback` (may be
    /// NULL: then nothing is reported).
    pub fn new(
        callback: fmi2::fmi2CallbackLogger,
        environment: fmi2::fmi2ComponentEnvironment,
        instance_name: &str,
        categories: &'static [&'static str; 4],
    ) -> Self {
        Self::with(
            Callback::Fmi2(callback, environment),
            instance_name,
            categories,
        )
    }

    /// A logger for the FMI 3.0 instance `instance_name`, reporting through `callback` (may be
    /// NULL: then nothing is reported).
    pub fn fmi3(
        callback: fmi3::fmi3LogMessageCallback,
        environment: fmi3::fmi3InstanceEnvironment,
        instance_name: &str,
        categories: &'static [&'static str; 4],
    ) -> Self {
        Self::with(
            Callback::Fmi3(callback, environment),
            instance_name,
            categories,
        )
    }

    fn with(
        callback: Callback,
        instance_name: &str,
        categories: &'static [&'static str; 4],
    ) -> Self {
        Logger {
            callback,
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

    /// `fmi2SetDebugLogging`, `fmi3SetDebugLogging`: no categories means all of them.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), crate::Error> {
        if let Some(bad) = categories.iter().find(|c| !self.categories.contains(c)) {
            return Err(crate::Error::UnknownLogCategory {
                category: bad.to_string(),
                known: self.categories,
            });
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
        self.send(ERROR, ERROR_CATEGORY, message);
    }

    /// A warning, category `logStatusWarning`.
    pub fn warning(&self, message: &str) {
        self.send(WARNING, WARNING_CATEGORY, message);
    }

    /// A step that stopped early (`fmi2Discard`, `fmi3Discard`), in the warning category.
    pub fn discard(&self, message: &str) {
        self.send(DISCARD, WARNING_CATEGORY, message);
    }

    /// A trace of a call, when the importer switched `logCalls` on.
    pub fn call(&self, message: impl FnOnce() -> String) {
        if self.calls_enabled {
            self.send(OK, CALLS, &message());
        }
    }

    /// Sends `message`; for FMI 2.0 `%` is escaped, as its callback treats the message as a
    /// format.
    fn send(&self, status: Status, category: usize, message: &str) {
        let category = c_string(self.categories[category]);
        // SAFETY: the importer gave us this callback for this purpose; all strings are valid and
        // NUL-terminated for the duration of the call.
        match self.callback {
            Callback::Fmi2(Some(callback), environment) => unsafe {
                let message = c_string(&message.replace('%', "%%"));
                callback(
                    environment,
                    self.instance_name.as_ptr(),
                    status,
                    category.as_ptr(),
                    message.as_ptr(),
                )
            },
            Callback::Fmi3(Some(callback), environment) => unsafe {
                let message = c_string(message);
                callback(environment, status, category.as_ptr(), message.as_ptr())
            },
            Callback::Fmi2(None, _) | Callback::Fmi3(None, _) => {}
        }
    }
}

impl Log for Logger {
    fn log(&self, severity: Severity, message: &str) {
        match severity {
            Severity::Info if self.model_enabled => self.send(OK, MODEL, message),
            Severity::Info => {}
            Severity::Warning => self.warning(message),
        }
    }
}

/// A C string, with any interior NUL replaced so that nothing is lost silently.
pub fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\u{FFFD}")).unwrap_or_default()
}
