//! The part of an instance that an FMU state saves besides the model: where it is in the call
//! sequence, its time, its values, what is out of date, and the experiment it was set up with.
//! Both the instance and the FMU states build on it.

use crate::state::State;
use crate::values::Values;
use crate::Experiment;

/// How much of the model is out of date after `fmi2Set…`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub(crate) enum Stale {
    Nothing,
    /// An input changed while running: outputs with direct feedthrough are recomputed.
    Inputs,
    /// Something changed in Initialization Mode: the model is built again.
    Everything,
}

/// What an FMU state holds besides the model itself.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub(crate) struct Core {
    pub state: State,
    pub time: f64,
    pub values: Values,
    pub stale: Stale,
    /// What `fmi2SetupExperiment` said: part of the state, as the model was built with it.
    pub experiment: Experiment,
}

impl Stale {
    /// Out of date after an input changed while running.
    pub(crate) fn max_with_inputs(self) -> Stale {
        if self == Stale::Everything {
            Stale::Everything
        } else {
            Stale::Inputs
        }
    }
}
