//! The FMI 2.0 co-simulation state machine: which function each state allows
//! (FMI 2.0.4 standard, section 4.2.4, the table of allowed calling sequences).

pub use crate::state::State;

/// Every FMI function that takes an instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Call {
    /// `fmi2SetDebugLogging`.
    SetDebugLogging,
    /// `fmi2FreeInstance`.
    FreeInstance,
    /// `fmi2SetupExperiment`.
    SetupExperiment,
    /// `fmi2EnterInitializationMode`.
    EnterInitializationMode,
    /// `fmi2ExitInitializationMode`.
    ExitInitializationMode,
    /// `fmi2Terminate`.
    Terminate,
    /// `fmi2Reset`.
    Reset,
    /// `fmi2GetReal`, `…Integer`, `…Boolean`, `…String`.
    Get,
    /// `fmi2SetReal`, `…Integer`, `…Boolean`, `…String`.
    Set,
    /// `fmi2GetFMUstate` and the other FMU-state functions.
    FmuState,
    /// `fmi2GetDirectionalDerivative`.
    GetDirectionalDerivative,
    /// `fmi2SetRealInputDerivatives`.
    SetRealInputDerivatives,
    /// `fmi2GetRealOutputDerivatives`.
    GetRealOutputDerivatives,
    /// `fmi2DoStep`.
    DoStep,
    /// `fmi2CancelStep`.
    CancelStep,
    /// `fmi2GetStatus` and its typed variants.
    GetStatus,
}

impl crate::abi::ApiCall for Call {
    const PREFIX: &'static str = "fmi2";

    fn allowed_in(self, state: State) -> bool {
        use State::*;
        match self {
            Call::SetDebugLogging | Call::FreeInstance | Call::Reset | Call::FmuState => true,
            Call::SetupExperiment | Call::EnterInitializationMode => state == Instantiated,
            Call::ExitInitializationMode => state == InitializationMode,
            Call::Terminate => matches!(state, StepComplete | StepFailed),
            Call::Get | Call::GetDirectionalDerivative => state != Instantiated,
            Call::Set | Call::SetRealInputDerivatives => {
                matches!(state, Instantiated | InitializationMode | StepComplete)
            }
            Call::GetRealOutputDerivatives => {
                matches!(state, StepComplete | StepFailed | Terminated | Error)
            }
            Call::DoStep => state == StepComplete,
            Call::CancelStep => false,
            Call::GetStatus => matches!(state, StepComplete | StepFailed | Terminated),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::abi::ApiCall;

    #[test]
    fn the_normal_sequence_is_allowed_and_shortcuts_are_not() {
        assert!(Call::SetupExperiment.allowed_in(State::Instantiated));
        assert!(Call::Set.allowed_in(State::Instantiated));
        assert!(!Call::Get.allowed_in(State::Instantiated));
        assert!(!Call::DoStep.allowed_in(State::Instantiated));
        assert!(!Call::DoStep.allowed_in(State::InitializationMode));
        assert!(Call::Get.allowed_in(State::InitializationMode));
        assert!(Call::DoStep.allowed_in(State::StepComplete));
        assert!(!Call::EnterInitializationMode.allowed_in(State::StepComplete));
        assert!(!Call::Set.allowed_in(State::Terminated));
        assert!(!Call::Set.allowed_in(State::Error));
        assert!(Call::Get.allowed_in(State::Error));
        assert!(Call::Reset.allowed_in(State::Error));
        assert!(!Call::Terminate.allowed_in(State::Terminated));
        assert!(!Call::CancelStep.allowed_in(State::StepComplete));
    }

    /// FMI 2.0.4 section 4.2.4: after fmi2Discard the master may read values and status,
    /// restore a state, reset or terminate, but neither step nor set inputs.
    #[test]
    fn after_a_discard_only_reading_restoring_and_ending_are_allowed() {
        let failed = State::StepFailed;
        for call in [
            Call::Get,
            Call::GetStatus,
            Call::FmuState,
            Call::Terminate,
            Call::Reset,
            Call::FreeInstance,
            Call::GetRealOutputDerivatives,
        ] {
            assert!(call.allowed_in(failed), "{call:?}");
        }
        for call in [Call::DoStep, Call::Set, Call::SetRealInputDerivatives] {
            assert!(!call.allowed_in(failed), "{call:?}");
        }
    }
}
