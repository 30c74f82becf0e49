//! The crate's one error type, [`Error`]: why a call of the importer's was refused or failed, a
//! variant per failure with its data and the model's error beneath as its source. The C ABI
//! writes it as the importer's log message with [`Error::report`].

use crate::probe::Refusal;
use crate::variables::{Causality, VarType, Variability, Variable};
use crate::{ModelError, StepError};

/// Why the instance refused or failed a call.
#[derive(Debug)]
#[non_exhaustive]
pub enum Error {
    /// `fmi2SetupExperiment`'s start time is not finite.
    StartTime(f64),
    /// The tolerance is not finite and positive.
    Tolerance(f64),
    /// The stop time is not finite or before the start time.
    StopTime {
        /// The stop time given.
        stop: f64,
        /// The start time given.
        start: f64,
    },
    /// A call that needs the model before Initialization Mode built it.
    NotInitialized,
    /// Input derivatives set before Initialization Mode built the model.
    InputDerivativesTooEarly,
    /// The model refused its parameters or inputs, or could not compute its outputs.
    Model(ModelError),
    /// A value reference the model does not have.
    UnknownReference(u32),
    /// A value reference of a variable of another type than the call's.
    WrongType {
        /// The variable's name.
        name: &'static str,
        /// Its value reference.
        vr: u32,
        /// Its type.
        is: VarType,
        /// The call's type.
        not: VarType,
    },
    /// A variable that cannot be set in the current state.
    NotSettable {
        /// The variable's name.
        name: &'static str,
        /// Its causality.
        causality: Causality,
        /// Its variability.
        variability: Variability,
    },
    /// A value outside its variable's declared range, or not a number.
    OutOfRange {
        /// The variable's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// Its declared minimum, if any.
        min: Option<f64>,
        /// Its declared maximum, if any.
        max: Option<f64>,
    },
    /// A value its variable's type does not allow (an Integer with a fraction, a Boolean not 0 or 1).
    NotOfType {
        /// The variable's name.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The variable's type.
        ty: VarType,
    },
    /// The model computed an output that is not finite.
    NotFinite {
        /// The output's name.
        name: &'static str,
        /// Its value.
        value: f64,
    },
    /// A communication step size that is not finite and positive.
    StepSize(f64),
    /// A step that does not start where the instance is.
    StepStart {
        /// The communication point given.
        t: f64,
        /// The instance's time.
        now: f64,
    },
    /// A step whose end no double holds: discarded at its start.
    BeyondDouble {
        /// The step's start.
        t: f64,
        /// Its size.
        h: f64,
    },
    /// A step the model discarded ([`StepError::Discard`]), from `t` to `end`.
    Discarded {
        /// The step's start.
        t: f64,
        /// The step's end.
        end: f64,
        /// The model's discard, at the time it reached.
        source: StepError,
    },
    /// A step from `t` that failed, the instance now in `Error`.
    StepFailed {
        /// The step's start.
        t: f64,
        /// Why.
        source: Box<Error>,
    },
    /// The model provides no directional derivatives.
    NoDirectionalDerivatives,
    /// The model provides no partial derivative of `unknown` with respect to `known`.
    NoPartialDerivative {
        /// The unknown's name.
        unknown: &'static str,
        /// The known's name.
        known: &'static str,
    },
    /// The model does not interpolate inputs (`canInterpolateInputs`).
    NoInputInterpolation,
    /// An input derivative of a variable that is not an input.
    NotAnInput(&'static str),
    /// An output derivative of a variable that is not an output.
    NotAnOutput(&'static str),
    /// An input derivative of an order below 1 or of a value not finite.
    InvalidInputDerivative {
        /// The input's name.
        name: &'static str,
        /// The order given.
        order: i32,
        /// The value given.
        value: f64,
    },
    /// An output derivative order outside 1 ..= `maxOutputDerivativeOrder`.
    OutputDerivativeOrder {
        /// The output's name.
        name: &'static str,
        /// The order asked for.
        order: i32,
        /// `maxOutputDerivativeOrder`.
        max: u32,
    },
    /// The model provides no derivative of this order of the output.
    NoOutputDerivative {
        /// The output's name.
        name: &'static str,
        /// The order asked for.
        order: i32,
    },
    /// An FMU state pointer this instance did not hand out, or one already freed.
    UnknownFmuState,
    /// The FMU state could not be encoded.
    FmuStateEncode(postcard::Error),
    /// Bytes to deserialize that do not begin with this model's header and GUID.
    NotAnFmuState,
    /// A serialized FMU state shorter than its digest.
    FmuStateTruncated,
    /// A serialized FMU state whose payload does not match its digest.
    FmuStateDigest,
    /// A serialized FMU state whose payload does not decode.
    FmuStateDecode(postcard::Error),
    /// A serialized FMU state with bytes after its end.
    FmuStateTrailing(usize),
    /// A decoded FMU state that is not one an instance may continue from.
    InvalidFmuState(Box<Error>),
    /// A decoded state with a value count other than the model's variables'.
    ValueCount {
        /// The values in the state.
        values: usize,
        /// The model's variables.
        variables: usize,
    },
    /// A decoded state with a number not finite or a matrix inconsistent, at its field's path.
    Probe(Refusal),
    /// A decoded state's time held that no step too short to integrate leaves.
    HeldTime(f64),
    /// The decoded state's parameters do not build the model.
    ParametersDoNotBuild(ModelError),
    /// The decoded model's dimensions are not those its parameters give.
    ShapeDiffers,
    /// A pointer argument that is NULL, by the argument's name.
    Null(&'static str),
    /// A string argument that is not UTF-8, by the argument's name.
    NotUtf8(&'static str),
    /// A value reference of a type no model variable has.
    UnknownTypedReference {
        /// The type's name in the standard.
        ty: &'static str,
        /// The value reference.
        vr: u32,
    },
    /// A function whose capability flag says it is not there: `what` it does.
    Unsupported(&'static str),
    /// The importer's buffer is smaller than the serialized FMU state.
    BufferTooSmall {
        /// The buffer's size (bytes).
        size: usize,
        /// The state's (bytes).
        needed: usize,
    },
    /// A resource location that is not a `file:` URI.
    NotFileUri(String),
    /// A resource location naming a remote host.
    RemoteHost(String),
    /// A percent escape cut short, in the path given.
    TruncatedEscape(String),
    /// A percent escape whose two characters are not hexadecimal digits, in the path given.
    BadEscape {
        /// The two characters after `%`.
        hex: String,
        /// The path.
        path: String,
    },
    /// A percent-encoded path that does not decode to UTF-8.
    PathNotUtf8(String),
    /// A log category the model does not declare.
    UnknownLogCategory {
        /// The category asked for.
        category: String,
        /// The model's.
        known: &'static [&'static str],
    },
    /// An FMI 2.0 `fmuType` other than co-simulation.
    NotCoSimulation {
        /// The model's name.
        model: &'static str,
        /// The `fmuType` given.
        fmu_type: u32,
    },
    /// A GUID (`fmuGUID`, `instantiationToken`) not this binary's.
    WrongGuid {
        /// The argument's name.
        argument: &'static str,
        /// The GUID given.
        given: String,
        /// This binary's.
        guid: &'static str,
    },
    /// FMI 3.0 Event Mode asked for (`eventModeUsed`).
    NoEventMode,
    /// FMI 3.0 intermediate variables asked for (`requiredIntermediateVariables`).
    NoIntermediateUpdate,
    /// FMI 3.0's `time` set or differentiated.
    TimeNotSettable,
    /// An FMI 3.0 value reference of another type than the call's, types by their FMI 3.0 names.
    WrongFmi3Type {
        /// The variable's name.
        name: &'static str,
        /// Its value reference.
        vr: u32,
        /// Its type.
        is: &'static str,
        /// The call's type.
        not: &'static str,
    },
    /// An FMI 3.0 `nValues` other than the number of scalars behind the value references.
    ValueCountMismatch {
        /// `nValues`.
        n_values: usize,
        /// The scalars behind the value references.
        found: usize,
    },
}

impl Error {
    /// The message for the importer's log: this error's text and that of every error beneath
    /// it ([`source`](std::error::Error::source)), joined by `: `, down to the model's error,
    /// whose text is whole (a model's error writes its own sources, as `physics::Error` does).
    pub fn report(&self) -> String {
        let mut text = String::new();
        let mut level: &(dyn std::error::Error + 'static) = self;
        loop {
            text.push_str(&level.to_string());
            let model = level.is::<ModelError>()
                || level.is::<StepError>()
                || matches!(level.downcast_ref::<Error>(), Some(Error::Model(_)));
            match level.source() {
                Some(beneath) if !model => {
                    text.push_str(": ");
                    level = beneath;
                }
                _ => return text,
            }
        }
    }

    /// Whether the call's status is a Discard rather than an Error.
    pub fn is_discard(&self) -> bool {
        matches!(self, Error::Discarded { .. } | Error::BeyondDouble { .. })
    }
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::StartTime(t) => write!(f, "startTime = {t} is not finite"),
            Error::Tolerance(tol) => write!(f, "tolerance = {tol} is not finite and positive"),
            Error::StopTime { stop, start } => write!(
                f,
                "stopTime = {stop} is not finite or before startTime = {start}"
            ),
            Error::NotInitialized => f.write_str("the model was never initialized"),
            Error::InputDerivativesTooEarly => f.write_str(
                "input derivatives apply to steps: set them after fmi2EnterInitializationMode",
            ),
            Error::Model(e) => e.fmt(f),
            Error::UnknownReference(vr) => write!(f, "unknown value reference {vr}"),
            Error::WrongType { name, vr, is, not } => {
                write!(f, "{name} (value reference {vr}) is {is:?}, not {not:?}")
            }
            Error::NotSettable {
                name,
                causality,
                variability,
            } => write!(
                f,
                "{name} ({causality:?}, {variability:?}) cannot be set now"
            ),
            Error::OutOfRange {
                name,
                value,
                min,
                max,
            } => {
                if !value.is_finite() {
                    return write!(f, "{name} = {value} is not a finite number");
                }
                let bound = |b: &Option<f64>, none: &str| b.map_or(none.into(), |m| m.to_string());
                write!(
                    f,
                    "{name} = {value} is outside its range [{}, {}]",
                    bound(min, "-inf"),
                    bound(max, "inf")
                )
            }
            Error::NotOfType { name, value, ty } => {
                write!(f, "{name} = {value} is not a valid {ty:?}")
            }
            Error::NotFinite { name, value } => write!(f, "the model computed {name} = {value}"),
            Error::StepSize(h) => write!(
                f,
                "communicationStepSize = {h:e} s: a step must be finite and positive"
            ),
            Error::StepStart { t, now } => write!(
                f,
                "currentCommunicationPoint = {t} but the instance is at t = {now}"
            ),
            Error::BeyondDouble { t, h } => write!(
                f,
                "step from t = {t:?} by h = {h:e} s discarded: it ends beyond the largest double \
                 (stopped at t = {t})"
            ),
            Error::Discarded { t, end, .. } => {
                write!(f, "step from t = {t:?} to {end:?} discarded")
            }
            Error::StepFailed { t, .. } => write!(f, "step from t = {t:?} failed"),
            Error::NoDirectionalDerivatives => {
                f.write_str("this model does not provide directional derivatives")
            }
            Error::NoPartialDerivative { unknown, known } => {
                write!(f, "no derivative of {unknown} with respect to {known}")
            }
            Error::NoInputInterpolation => {
                f.write_str("this model does not interpolate inputs (canInterpolateInputs)")
            }
            Error::NotAnInput(name) => write!(f, "{name} is not an input"),
            Error::NotAnOutput(name) => write!(f, "{name} is not an output"),
            Error::InvalidInputDerivative { name, order, value } => {
                write!(f, "derivative {order} of {name} = {value} is not valid")
            }
            Error::OutputDerivativeOrder { name, order, max } => write!(
                f,
                "derivative order {order} of {name} is outside 1..={max} (maxOutputDerivativeOrder)"
            ),
            Error::NoOutputDerivative { name, order } => {
                write!(f, "{name} provides no derivative of order {order}")
            }
            Error::UnknownFmuState => {
                f.write_str("the FMU state was not created by this instance or was already freed")
            }
            Error::FmuStateEncode(_) => f.write_str("cannot serialize the FMU state"),
            Error::NotAnFmuState => {
                f.write_str("these bytes are not a serialized FMU state of this model and version")
            }
            Error::FmuStateTruncated => f.write_str("the serialized FMU state is truncated"),
            Error::FmuStateDigest => f.write_str(
                "the serialized FMU state is corrupt (its SHA-256 digest does not match: \
                 changed, truncated or extended bytes)",
            ),
            Error::FmuStateDecode(_) => f.write_str("corrupt serialized FMU state"),
            Error::FmuStateTrailing(n) => {
                write!(f, "corrupt serialized FMU state: {n} bytes after its end")
            }
            Error::InvalidFmuState(_) => f.write_str("invalid serialized FMU state"),
            Error::ValueCount { values, variables } => {
                write!(f, "{values} values for {variables} variables")
            }
            Error::Probe(refusal) => refusal.fmt(f),
            Error::HeldTime(held) => write!(
                f,
                "the time held, {held} s, is not one a step too short to integrate leaves"
            ),
            Error::ParametersDoNotBuild(_) => f.write_str("its parameters do not build the model"),
            Error::ShapeDiffers => {
                f.write_str("the model's dimensions differ from those its parameters give")
            }
            Error::Null(what) => write!(f, "{what} is NULL"),
            Error::NotUtf8(what) => write!(f, "{what} is not UTF-8"),
            Error::UnknownTypedReference { ty, vr } => {
                write!(f, "unknown {ty} value reference {vr}")
            }
            Error::Unsupported(what) => {
                write!(f, "{what} is not supported (see the capability flags)")
            }
            Error::BufferTooSmall { size, needed } => {
                write!(f, "the buffer holds {size} bytes, the state needs {needed}")
            }
            Error::NotFileUri(uri) => write!(f, "resource location {uri:?} is not a file: URI"),
            Error::RemoteHost(uri) => write!(f, "resource location {uri:?} names a remote host"),
            Error::TruncatedEscape(path) => write!(f, "truncated escape in {path:?}"),
            Error::BadEscape { hex, path } => write!(f, "bad escape %{hex} in {path:?}"),
            Error::PathNotUtf8(path) => write!(f, "{path:?} does not decode to UTF-8"),
            Error::UnknownLogCategory { category, known } => write!(
                f,
                "unknown log category {category:?}; known: {}",
                known.join(", ")
            ),
            Error::NotCoSimulation { model, fmu_type } => write!(
                f,
                "{model} supports co-simulation only, not fmuType {fmu_type}"
            ),
            Error::WrongGuid {
                argument,
                given,
                guid,
            } => write!(
                f,
                "{argument} {given} does not match this binary's {guid} (is \
                 modelDescription.xml of another version?)"
            ),
            Error::NoEventMode => {
                f.write_str("eventModeUsed: this FMU has no Event Mode (hasEventMode=\"false\")")
            }
            Error::NoIntermediateUpdate => f.write_str(
                "requiredIntermediateVariables: this FMU provides no intermediate update \
                 (providesIntermediateUpdate=\"false\")",
            ),
            Error::TimeNotSettable => {
                f.write_str("time is the independent variable: it cannot be set or differentiated")
            }
            Error::WrongFmi3Type { name, vr, is, not } => {
                write!(f, "{name} (value reference {vr}) is {is}, not {not}")
            }
            Error::ValueCountMismatch { n_values, found } => write!(
                f,
                "nValues = {n_values}, but the value references have {found} values"
            ),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Model(e) => Some(e),
            Error::Discarded { source, .. } => Some(source),
            Error::StepFailed { source, .. } | Error::InvalidFmuState(source) => {
                Some(source.as_ref())
            }
            Error::FmuStateEncode(e) | Error::FmuStateDecode(e) => Some(e),
            Error::ParametersDoNotBuild(e) => Some(e),
            _ => None,
        }
    }
}

impl From<ModelError> for Error {
    fn from(e: ModelError) -> Self {
        Error::Model(e)
    }
}

// Here, not in variables.rs, which imports nothing of the errors (no module cycle).
impl Variable {
    /// Checks a value against the type and the declared bounds.
    pub fn check(&self, value: f64) -> Result<(), Error> {
        let below = self.min.is_some_and(|m| value < m);
        let above = self.max.is_some_and(|m| value > m);
        if !value.is_finite() || below || above {
            return Err(Error::OutOfRange {
                name: self.name,
                value,
                min: self.min,
                max: self.max,
            });
        }
        Ok(())
    }
}

impl From<Refusal> for Error {
    fn from(r: Refusal) -> Self {
        Error::Probe(r)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error as _;

    /// A model's error whose text already holds its source's, as `physics::Error`'s does.
    #[derive(Debug)]
    struct Stopped(std::num::ParseFloatError);

    impl std::fmt::Display for Stopped {
        fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "the gas cannot follow: {}", self.0)
        }
    }

    impl std::error::Error for Stopped {
        fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
            Some(&self.0)
        }
    }

    /// The layer's levels are joined, the model's text is written once, and the model's error
    /// is still there beneath.
    #[test]
    fn a_discarded_step_reports_the_chain_down_to_the_model_and_keeps_its_error() {
        let parse = "x".parse::<f64>().unwrap_err();
        let e = Error::Discarded {
            t: 1.0,
            end: 1.5,
            source: StepError::discard(1.25, Stopped(parse.clone())),
        };
        assert!(e.is_discard());
        assert_eq!(
            e.report(),
            format!(
                "step from t = 1.0 to 1.5 discarded: the gas cannot follow: {parse} (stopped at \
                 t = 1.25)"
            )
        );
        let model = e.source().and_then(|s| s.source()).and_then(|s| s.source());
        assert!(model.is_some_and(|m| m.is::<Stopped>()));
        let failed = Error::StepFailed {
            t: 2.0,
            source: Box::new(ModelError::from("rod.force = 7 N is too large").into()),
        };
        assert_eq!(
            failed.report(),
            "step from t = 2.0 failed: rod.force = 7 N is too large"
        );
    }
}
