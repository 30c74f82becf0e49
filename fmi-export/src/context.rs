//! What the importer told an instance, handed to the model with each call that may use it:
//! the logger, the resource folder, the experiment the master set up, the current time.

use serde::{Deserialize, Serialize};
use std::path::Path;

/// How a model's message is reported: the category it goes to in the importer's log.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Severity {
    /// `logModel`, shown when the importer switched debug logging on for it.
    Info,
    /// `logStatusWarning`, always shown.
    Warning,
}

/// Where a model's messages go: the importer's logger, through the FMI version's callback.
pub trait Log {
    /// Reports `message` with `severity`.
    fn log(&self, severity: Severity, message: &str);
}

/// What the master set up before initialization (`fmi2SetupExperiment`,
/// `fmi3EnterInitializationMode`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Experiment {
    /// The relative tolerance the master asked the model's solvers for, if it gave one.
    pub tolerance: Option<f64>,
    /// The start time.
    pub start_time: f64,
    /// The time the master will not step beyond, if it gave one.
    pub stop_time: Option<f64>,
}

/// The context of one call into a [`Model`](crate::Model).
pub struct Context<'a> {
    log: &'a dyn Log,
    resources: Option<&'a Path>,
    experiment: Experiment,
    time: f64,
}

impl<'a> Context<'a> {
    /// The context of a call at `time`.
    pub fn new(
        log: &'a dyn Log,
        resources: Option<&'a Path>,
        experiment: Experiment,
        time: f64,
    ) -> Self {
        Context {
            log,
            resources,
            experiment,
            time,
        }
    }

    /// Reports a message in `logModel` (shown when the importer asked for it).
    pub fn info(&self, message: &str) {
        self.log.log(Severity::Info, message);
    }

    /// Reports a warning in `logStatusWarning`.
    pub fn warning(&self, message: &str) {
        self.log.log(Severity::Warning, message);
    }

    /// The FMU's `resources/` folder, when the importer gave its location.
    pub fn resources(&self) -> Option<&Path> {
        self.resources
    }

    /// What the master set up: tolerance, start and stop time.
    pub fn experiment(&self) -> Experiment {
        self.experiment
    }

    /// The current communication point (the step's start in `do_step`).
    pub fn time(&self) -> f64 {
        self.time
    }
}

/// A sink that drops every message: for calling a model outside an FMU (tests, tools).
pub struct Silent;

impl Log for Silent {
    fn log(&self, _severity: Severity, _message: &str) {}
}

impl Context<'static> {
    /// A context with no logger, no resources and no experiment, at `time`: for calling a model
    /// outside an FMU.
    pub fn detached(time: f64) -> Self {
        Context::new(&Silent, None, Experiment::default(), time)
    }
}
