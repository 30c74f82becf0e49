//! Where an instance is in its call sequence, shared by FMI 2.0 and FMI 3.0 co-simulation; each
//! API's table of allowed calls (`fmi2::state`, `fmi3::state`) reads it.

use serde::{Deserialize, Serialize};

/// The states of a co-simulation instance (`startAndEnd` is "no instance"), by their FMI 2.0
/// names; FMI 3.0's Step Mode is [`State::StepComplete`], and a step it discarded leaves the
/// instance in [`State::StepFailed`] as in FMI 2.0. `stepInProgress` and `stepCanceled` never
/// occur: the step is synchronous.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    /// After `fmi2Instantiate` (or `fmi2Reset`).
    Instantiated,
    /// Between `fmi2EnterInitializationMode` and `fmi2ExitInitializationMode`.
    InitializationMode,
    /// Ready for the next `fmi2DoStep`.
    StepComplete,
    /// A step ended with `fmi2Discard`: the importer may inspect, restore a state or terminate.
    StepFailed,
    /// After `fmi2Terminate`.
    Terminated,
    /// After an error: only inspection, reset and freeing are allowed.
    Error,
}
