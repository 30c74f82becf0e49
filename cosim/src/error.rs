//! What can go wrong in the master, the reference, the analyses and the identification: one
//! variant per failure, with the FMU, file, setting or value at fault, and the error it comes
//! from (the importer's, the physics', the solver's, io, TOML, drawing) as its
//! [`source`](std::error::Error::source). A variant's message is its own part only;
//! [`report`](crate::report) writes the whole chain, as the command and the Python package show it.

use std::path::PathBuf;

/// What went wrong, with enough context to act on it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// An FMU could not be loaded, or one of its calls failed (the importer's message).
    #[error(transparent)]
    Import(#[from] fmi_import::Error),
    /// An FMU lacks what the coupling needs (name, causality, type or unit).
    #[error("contract breach: {role} FMU {fmu} ({model}): {}", breaches.join("; "))]
    Contract {
        /// `actuator` or `arm`.
        role: &'static str,
        /// The file, as opened.
        fmu: String,
        /// Its modelName.
        model: String,
        /// Each variable that breaches, with what was expected.
        breaches: Vec<String>,
    },
    /// A scheme that rolls back on an FMU that cannot save its state.
    #[error(
        "contract breach: {fmu}: the {scheme} scheme rolls back with fmi2GetFMUstate/SetFMUstate, \
         but canGetAndSetFMUstate is not true"
    )]
    NoRollback {
        /// The file, as opened.
        fmu: String,
        /// The scheme's name.
        scheme: String,
    },
    /// Results without a column an analysis or figure needs.
    #[error("contract breach: results have no column `{0}`")]
    NoColumn(String),
    /// An FMU file that is not there.
    #[error("{role} FMU {} not found (build it with `bash scripts/build.sh`)", path.display())]
    FmuNotFound {
        /// `actuator` or `arm`.
        role: &'static str,
        /// Where it was looked for.
        path: PathBuf,
    },
    /// A file could not be read.
    #[error("cannot read {}", path.display())]
    Read {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// A file could not be written.
    #[error("cannot write {}", path.display())]
    Write {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// A folder could not be made.
    #[error("cannot create the folder {}", path.display())]
    CreateDir {
        /// The folder.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// A figure could not be drawn or written.
    #[error("cannot draw {}", path.display())]
    Plot {
        /// The PNG.
        path: PathBuf,
        /// What the plotting library said.
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A scenario that is no valid TOML or has keys or values a scenario has not.
    #[error("scenario: {origin}")]
    ParseScenario {
        /// The file, or what the text came from.
        origin: String,
        /// What the TOML reader said, with line and column.
        source: toml::de::Error,
    },
    /// A scenario whose settings do not hold together (the source says which).
    #[error("scenario: {context}")]
    Scenario {
        /// The file, or the setting changed (`macro step 0.1`).
        context: String,
        /// The setting refused.
        source: Box<Error>,
    },
    /// A time or tolerance of a scenario that is not finite and positive.
    #[error("{setting} = {value} must be finite and > 0")]
    NotPositive {
        /// The setting.
        setting: &'static str,
        /// Its value.
        value: f64,
    },
    /// A macro step longer than the run.
    #[error("macro_step = {macro_step} exceeds stop_time = {stop_time}")]
    StepExceedsStop {
        /// s
        macro_step: f64,
        /// s
        stop_time: f64,
    },
    /// A relative tolerance of the adaptive scheme that is negative or not finite.
    #[error("adaptive.relative_tolerance must be finite and >= 0")]
    RelativeTolerance,
    /// A largest adaptive step below the smallest.
    #[error("adaptive.max_step = {max} must be finite and >= adaptive.min_step = {min}")]
    MaxStep {
        /// s
        max: f64,
        /// s
        min: f64,
    },
    /// A valve schedule's time before 0 or before the previous one.
    #[error("valve.schedule[{entry}]: time {time} must be >= 0 and after the previous step")]
    ScheduleTime {
        /// The entry, from 0.
        entry: usize,
        /// Its time, s.
        time: f64,
    },
    /// A valve schedule's command outside the valve's range.
    #[error("valve.schedule[{entry}]: command {command} is outside -1..1")]
    ScheduleCommand {
        /// The entry, from 0.
        entry: usize,
        /// Its command.
        command: f64,
    },
    /// A scheme name that is none of [`Scheme::all`](crate::Scheme::all).
    #[error("unknown coupling scheme {name:?}; known: {}", known.join(", "))]
    UnknownScheme {
        /// The name given.
        name: String,
        /// The schemes' names.
        known: Vec<String>,
    },
    /// A parameter override refused (the source says why).
    #[error("scenario: [{fmu}.parameters] `{name}`")]
    Parameter {
        /// `actuator` or `arm`.
        fmu: String,
        /// The parameter.
        name: String,
        /// Why.
        source: Box<Error>,
    },
    /// An override of a variable the FMU does not declare.
    #[error("{fmu} has no such variable")]
    NoSuchVariable {
        /// The file, as opened.
        fmu: String,
    },
    /// An override of a variable that is no parameter.
    #[error("is a {causality}, not a parameter")]
    NotAParameter {
        /// Its causality.
        causality: String,
    },
    /// An integer override beyond FMI's 32 bits.
    #[error("{0} is out of range")]
    OutOfRange(i64),
    /// An enumeration override that names none of its items.
    #[error("no item {item:?}; known: {}", known.join(", "))]
    NoItem {
        /// The item given.
        item: String,
        /// The enumeration's items.
        known: Vec<String>,
    },
    /// An override whose TOML type does not fit the variable's.
    #[error("a {kind} cannot be set to the {} {value}", value.type_str())]
    WrongType {
        /// The variable's type.
        kind: &'static str,
        /// The value given.
        value: toml::Value,
    },
    /// An actuator override the reference's actuator refuses (a name it does not declare, a
    /// value not of its type).
    #[error("the reference's actuator refuses it")]
    ReferenceActuator(#[source] physics::actuator::types::SetError),
    /// An arm override the reference does not take.
    #[error("the reference comparison runs the default arm only")]
    ReferenceArm,
    /// The reference run of a scenario failed (the source says why).
    #[error("scenario: reference run")]
    ReferenceRun(#[source] Box<Error>),
    /// A reference's stop time that is not finite and positive.
    #[error("stop time must be finite and > 0, got {0}")]
    StopTime(f64),
    /// A reference's output interval that is not finite and positive.
    #[error("output interval must be finite and > 0, got {0}")]
    OutputInterval(f64),
    /// A reference's relative tolerance outside (0, 1).
    #[error("tolerance must be in (0, 1), got {0}")]
    Tolerance(f64),
    /// A reference schedule's time that is not finite or goes back.
    #[error("schedule entry {entry}: time {time} is not finite or goes back in time")]
    EntryTime {
        /// The entry, from 0.
        entry: usize,
        /// Its time, s.
        time: f64,
    },
    /// A reference schedule's command outside the valve's range.
    #[error("schedule entry {entry}: valve.command = {command} is outside -1..1")]
    EntryCommand {
        /// The entry, from 0.
        entry: usize,
        /// Its command.
        command: f64,
    },
    /// Reference sample times that do not increase from after 0.
    #[error("sample times must increase from after t = 0")]
    SampleTimes,
    /// A parameter the physics refuses (its message names it).
    #[error(transparent)]
    Physics(#[from] physics::Error),
    /// The reference's solver could not go on.
    #[error("reference")]
    Solver(#[source] solvers::SolverError),
    /// A run's time that the reference has no sample at.
    #[error(
        "scenario: no reference sample at t = {t} s (macro steps must be multiples of {interval} s)"
    )]
    NoReferenceSample {
        /// s
        t: f64,
        /// The reference's output interval, s.
        interval: f64,
    },
    /// An adaptive step discarded although it was as short as allowed.
    #[error(
        "scenario: adaptive: a step of {h} s from t = {t} s was discarded at adaptive.min_step"
    )]
    DiscardAtMinStep {
        /// Its start, s.
        t: f64,
        /// Its size, s.
        h: f64,
    },
    /// A gauge position off the arm.
    #[error("gauge.position[{gauge}] = {position} m is not on the arm (0…{length} m)")]
    GaugeOffArm {
        /// The gauge, from 1.
        gauge: usize,
        /// m from the root.
        position: f64,
        /// The arm's length, m.
        length: f64,
    },
    /// Gauge positions whose strains do not tell the modes apart.
    #[error(
        "the gauge positions cannot separate {modes} modes (singular values of G from {max:e} \
         down to {min:e})"
    )]
    GaugesInseparable {
        /// The number of modes.
        modes: usize,
        /// The largest singular value.
        max: f64,
        /// The smallest.
        min: f64,
    },
    /// A strain record that does not read (the source says where).
    #[error("{}", path.display())]
    StrainFile {
        /// The file.
        path: PathBuf,
        /// What is wrong in it.
        source: Box<Error>,
    },
    /// A strain record without a header.
    #[error("strain CSV is empty")]
    EmptyStrainCsv,
    /// A strain record without a column it needs.
    #[error("strain CSV has no column `{0}`")]
    NoStrainColumn(String),
    /// A strain record's row that is too short.
    #[error("line {line}: {cells} cells, column {column} missing")]
    MissingCell {
        /// The line, from 1.
        line: usize,
        /// The cells it has.
        cells: usize,
        /// The column missing, from 1.
        column: usize,
    },
    /// A strain record's cell that is no finite number.
    #[error("line {line}: `{cell}` is not a finite number")]
    NotANumber {
        /// The line, from 1.
        line: usize,
        /// The cell.
        cell: String,
    },
}

/// The master's result type.
pub type Result<T> = std::result::Result<T, Error>;
