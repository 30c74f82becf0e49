//! The part of an instance that an FMU state saves besides the model: where it is in the call
//! sequence, its time, its values, what is out of date, and the experiment it was set up with.
//! Both the instance and the FMU states build on it.

use crate::state::State;
use crate::values::Values;
use crate::Experiment;

/// The shortest step (s) a model integrates: below it, the solvers' internal steps are lost in
/// the rounding of t. A shorter communication step is taken without calling the model.
const MIN_STEP: f64 = 1e-12;
/// ... and at late times, the shortest in units of t's relative precision (ε·|t|).
const MIN_STEP_ULPS: f64 = 1e3;

/// The shortest step (s) the model is asked to integrate from `t`.
pub(crate) fn resolution(t: f64) -> f64 {
    MIN_STEP.max(MIN_STEP_ULPS * f64::EPSILON * t.abs())
}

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
    /// The time (s) the instance advanced in steps too short to integrate: the model is at
    /// `time - held` and integrates it with the next step that is long enough.
    pub held: f64,
    pub values: Values,
    pub stale: Stale,
    /// What `fmi2SetupExperiment` said: part of the state, as the model was built with it.
    pub experiment: Experiment,
}

impl Core {
    /// The state after instantiation: at the start values, nothing built, t = 0.
    pub(crate) fn instantiated(values: Values) -> Core {
        Core {
            state: State::Instantiated,
            time: 0.0,
            held: 0.0,
            values,
            stale: Stale::Everything,
            experiment: Experiment::default(),
        }
    }

    /// Whether the time held is one an instance can hold: at least 0, below the resolution.
    pub(crate) fn held_is_valid(&self) -> bool {
        (0.0..resolution(self.time - self.held)).contains(&self.held)
    }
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
