//! What a model supplies to the exporter ([`Model`]) and how a step can fail ([`StepError`]).

use crate::{Context, ModelInfo, Values};
use serde::{de::DeserializeOwned, Serialize};

/// Any error a model keeps beneath a [`ModelError`] or [`StepError`].
pub type BoxError = Box<dyn std::error::Error + Send + Sync + 'static>;

/// Why `do_step` did not reach the end of the step: the model's error kept as its
/// [`source`](std::error::Error::source).
#[derive(Debug)]
pub enum StepError {
    /// The model stopped early, at `reached` (from `t` up to `t + h`), in a consistent state it
    /// can be read or restored from: `fmi2Discard`, `fmi2LastSuccessfulTime` = `reached`.
    Discard {
        /// The time the model reached, where its state and outputs are.
        reached: f64,
        /// Why it stopped, for the log.
        source: ModelError,
    },
    /// The inputs or the model are unusable; nothing changed: `fmi2Error`.
    Error(ModelError),
}

impl StepError {
    /// [`StepError::Discard`] at `reached`, because of `source` (any error, or a message).
    pub fn discard(reached: f64, source: impl Into<BoxError>) -> Self {
        StepError::Discard {
            reached,
            source: ModelError::new(source),
        }
    }
}

/// Why a model refused its parameters or inputs, or could not compute its outputs: an error
/// status for the call. The model's error is kept as its
/// [`source`](std::error::Error::source); its text, which should be complete (its own sources'
/// included), is the message in the importer's log.
#[derive(Debug)]
pub struct ModelError(pub BoxError);

impl ModelError {
    /// The model's error `e`: any error, or a message (`String`, `&str`).
    pub fn new(e: impl Into<BoxError>) -> Self {
        ModelError(e.into())
    }
}

impl From<String> for ModelError {
    fn from(message: String) -> Self {
        ModelError::new(message)
    }
}

impl From<&str> for ModelError {
    fn from(message: &str) -> Self {
        ModelError::new(message)
    }
}

impl From<ModelError> for StepError {
    fn from(e: ModelError) -> Self {
        StepError::Error(e)
    }
}

impl std::fmt::Display for ModelError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        self.0.fmt(f)
    }
}

impl std::error::Error for ModelError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(self.0.as_ref())
    }
}

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepError::Discard { reached, source } => {
                write!(f, "{source} (stopped at t = {reached})")
            }
            StepError::Error(source) => source.fmt(f),
        }
    }
}

impl std::error::Error for StepError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            StepError::Discard { source, .. } | StepError::Error(source) => Some(source),
        }
    }
}

/// What a model supplies; the FMI layer does the rest.
///
/// All values live in [`Values`], indexed by value reference, initialised from the start values of
/// the declaration. A model reads its parameters and inputs there and writes its outputs and
/// calculated parameters there.
pub trait Model: Clone + Serialize + DeserializeOwned + Send + 'static {
    /// The interface, generated from `modelDescription/<Model>.toml`.
    fn info() -> &'static ModelInfo;

    /// Builds the model from the parameters and inputs in `values` and writes every output and
    /// calculated parameter. Called in Initialization Mode, again whenever a value changed there.
    /// An error names the offending parameter. `ctx` holds the importer's logger, the resource
    /// folder and the experiment (tolerance, start and stop time).
    fn initialize(values: &mut Values, ctx: &Context) -> Result<Self, ModelError>;

    /// Checks the inputs in `values` as far as the declared ranges cannot (a range that depends
    /// on parameters), when they are set while stepping: a refused input is refused by
    /// `fmi2Set…` and not kept. The default accepts all.
    fn check_inputs(&self, _values: &Values) -> Result<(), ModelError> {
        Ok(())
    }

    /// Recomputes the outputs that depend directly on inputs, after an input changed.
    fn update_outputs(&mut self, values: &mut Values, ctx: &Context) -> Result<(), ModelError>;

    /// Advances from `t` to `t + h` with the inputs in `values` (values at `t`) and writes the outputs.
    /// On [`StepError::Error`] the model must leave `self` and the outputs as they were; on
    /// [`StepError::Discard`] it is at `reached` in a consistent state, its outputs written there.
    /// A [`StepError::Discard`] lets a master retry from a restored state with a smaller step.
    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        ctx: &Context,
    ) -> Result<(), StepError>;

    /// Checks a model decoded from a serialized FMU state against `fresh`, the model its
    /// parameters build, before the instance uses it (the layer has checked already that all
    /// numbers are finite and all dimensions equal `fresh`'s). A model whose parameters are
    /// copied into it checks here that they are the same.
    fn validate(&self, _fresh: &Self) -> Result<(), ModelError> {
        Ok(())
    }

    /// ∂unknown/∂known at the current point, for `fmi2GetDirectionalDerivative`; `None` when the
    /// model does not provide that derivative.
    fn partial_derivative(&self, _values: &Values, _unknown: u32, _known: u32) -> Option<f64> {
        None
    }

    /// d^order output / dt^order at the current point (1 ≤ order ≤ the declared
    /// `maxOutputDerivativeOrder`), for `fmi2GetRealOutputDerivatives`; `None` when the model
    /// does not provide it for this output (the layer then reports an error naming it).
    fn output_derivative(&self, _values: &Values, _output: u32, _order: u32) -> Option<f64> {
        None
    }

    /// `fmi2SetRealInputDerivatives`: the `order`-th time derivative of `input` at the start of
    /// the next step, which the model follows over that step only (it forgets it after the
    /// step). An error says which derivatives it takes.
    fn set_input_derivative(
        &mut self,
        _input: u32,
        _order: u32,
        _value: f64,
    ) -> Result<(), ModelError> {
        Err("this model does not interpolate inputs".into())
    }
}
