//! How a model's step can fail: stopped early at a consistent state, or refused.

/// Why a step did not reach its end.
#[derive(Clone, Debug, PartialEq)]
pub enum StepFailure {
    /// The model stopped at `reached` (between the step's start and end), in a consistent state
    /// it can be read or restored from; a caller may retry from there with a smaller step.
    Stopped {
        /// The time the model reached, where its state is.
        reached: f64,
        /// Why it stopped.
        reason: String,
    },
    /// The arguments were unusable; nothing changed.
    Invalid(String),
}

impl From<String> for StepFailure {
    fn from(message: String) -> Self {
        StepFailure::Invalid(message)
    }
}

impl std::fmt::Display for StepFailure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            StepFailure::Stopped { reached, reason } => {
                write!(f, "{reason} (stopped at t = {reached})")
            }
            StepFailure::Invalid(message) => f.write_str(message),
        }
    }
}
