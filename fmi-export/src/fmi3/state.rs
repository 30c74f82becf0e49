//! The FMI 3.0 co-simulation state machine: which function each state allows (FMI 3.0
//! standard, section 4.3, the state machine of co-simulation), for an FMU without Event Mode,
//! Configuration Mode, clocks or intermediate updates (`hasEventMode="false"`): Initialization
//! Mode leads straight to Step Mode ([`State::StepComplete`]).

pub use crate::state::State;

/// Every FMI 3.0 function that takes an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    /// `fmi3SetDebugLogging`.
    SetDebugLogging,
    /// `fmi3FreeInstance`.
    FreeInstance,
    /// `fmi3EnterInitializationMode`.
    EnterInitializationMode,
    /// `fmi3ExitInitializationMode`.
    ExitInitializationMode,
    /// `fmi3Terminate`.
    Terminate,
    /// `fmi3Reset`.
    Reset,
    /// `fmi3Get<Type>` for the type named.
    Get(&'static str),
    /// `fmi3Set<Type>` for the type named.
    Set(&'static str),
    /// `fmi3GetFMUState` and the other FMU-state functions.
    FmuState,
    /// `fmi3GetDirectionalDerivative`.
    GetDirectionalDerivative,
    /// `fmi3GetOutputDerivatives`.
    GetOutputDerivatives,
    /// `fmi3DoStep`.
    DoStep,
    /// `fmi3EnterStepMode`: from Event Mode only, which this FMU does not have.
    EnterStepMode,
    /// A function of a capability the FMU does not declare (Event Mode, Configuration Mode,
    /// clocks, adjoint derivatives, per-element dependencies): an error in any state.
    Unsupported(&'static str),
}

impl crate::abi::ApiCall for Call {
    const PREFIX: &'static str = "fmi3";

    fn allowed_in(self, state: State) -> bool {
        use State::*;
        match self {
            Call::SetDebugLogging | Call::FreeInstance | Call::Reset | Call::FmuState => true,
            Call::Unsupported(_) => true,
            Call::EnterInitializationMode => state == Instantiated,
            Call::ExitInitializationMode => state == InitializationMode,
            Call::Terminate => matches!(state, StepComplete | StepFailed),
            Call::Get(_) | Call::GetDirectionalDerivative => state != Instantiated,
            Call::Set(_) => matches!(state, Instantiated | InitializationMode | StepComplete),
            Call::GetOutputDerivatives => {
                matches!(state, StepComplete | StepFailed | Terminated | Error)
            }
            Call::DoStep => state == StepComplete,
            Call::EnterStepMode => false,
        }
    }

    fn name(self) -> String {
        match self {
            Call::Get(ty) => format!("Get{ty}"),
            Call::Set(ty) => format!("Set{ty}"),
            Call::Unsupported(name) => name.to_string(),
            _ => format!("{self:?}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::abi::ApiCall;

    #[test]
    fn the_normal_sequence_is_allowed_and_shortcuts_are_not() {
        assert!(Call::Set("Float64").allowed_in(State::Instantiated));
        assert!(!Call::Get("Float64").allowed_in(State::Instantiated));
        assert!(Call::EnterInitializationMode.allowed_in(State::Instantiated));
        assert!(!Call::DoStep.allowed_in(State::InitializationMode));
        assert!(Call::Get("Float64").allowed_in(State::InitializationMode));
        assert!(Call::DoStep.allowed_in(State::StepComplete));
        assert!(!Call::EnterInitializationMode.allowed_in(State::StepComplete));
        assert!(!Call::Set("Int32").allowed_in(State::Terminated));
        assert!(!Call::Set("Boolean").allowed_in(State::Error));
        assert!(Call::Get("Int64").allowed_in(State::Error));
        assert!(Call::Reset.allowed_in(State::Error));
        assert!(!Call::Terminate.allowed_in(State::Terminated));
    }

    /// Without Event Mode, fmi3EnterStepMode has no state to be called from.
    #[test]
    fn step_mode_is_entered_by_exiting_initialization_only() {
        for state in [
            State::Instantiated,
            State::InitializationMode,
            State::StepComplete,
            State::StepFailed,
            State::Terminated,
            State::Error,
        ] {
            assert!(!Call::EnterStepMode.allowed_in(state), "{state:?}");
        }
    }

    /// After fmi3Discard the importer may read values, restore a state, reset or terminate,
    /// but neither step on nor set inputs: the instance is at `lastSuccessfulTime`.
    #[test]
    fn after_a_discard_only_reading_restoring_and_ending_are_allowed() {
        let failed = State::StepFailed;
        for call in [
            Call::Get("Float64"),
            Call::FmuState,
            Call::Terminate,
            Call::Reset,
            Call::FreeInstance,
            Call::GetOutputDerivatives,
        ] {
            assert!(call.allowed_in(failed), "{call:?}");
        }
        for call in [Call::DoStep, Call::Set("Float64")] {
            assert!(!call.allowed_in(failed), "{call:?}");
        }
    }

    #[test]
    fn messages_name_the_function() {
        assert_eq!(Call::Get("Float64").name(), "GetFloat64");
        assert_eq!(Call::DoStep.name(), "DoStep");
        assert_eq!(Call::Unsupported("GetClock").name(), "GetClock");
    }
}
