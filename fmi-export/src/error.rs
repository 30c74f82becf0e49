//! The crate's one error type, [`Error`]: why a call of the importer's was refused or failed, a
//! variant per failure with its data and the model's error beneath as its source. The C ABI
//! writes it as the importer's log message with [`Error::report`].

use crate::variables::{Causality, VarType, Variability};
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
    /// A refusal of the layer's not (yet) given a variant of its own, as its message.
    Message(String),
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
            Error::Message(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Model(e) => Some(e),
            Error::Discarded { source, .. } => Some(source),
            Error::StepFailed { source, .. } => Some(source.as_ref()),
            _ => None,
        }
    }
}

impl From<ModelError> for Error {
    fn from(e: ModelError) -> Self {
        Error::Model(e)
    }
}

impl From<String> for Error {
    fn from(message: String) -> Self {
        Error::Message(message)
    }
}
