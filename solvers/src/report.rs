//! The vocabulary every solver of the crate shares: its work counters ([`Stats`]) and why it
//! stopped ([`SolverError`]).

use serde::{Deserialize, Serialize};

/// Work counters: since construction (Radau IIA) or of one call (TR-BDF2).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Stats {
    /// Accepted steps.
    pub steps: u64,
    /// Steps rejected by the error test or because Newton did not converge.
    pub rejected_steps: u64,
    /// Of those, the steps retried because Newton did not converge.
    pub newton_failures: u64,
    /// Newton iterations (Radau IIA; TR-BDF2 does not count them).
    pub newton_iterations: u64,
    /// Right-hand side evaluations, those for Jacobians excluded (TR-BDF2; Radau IIA does not
    /// count them).
    pub rhs_evaluations: u64,
    /// Jacobian evaluations.
    pub jacobian_evaluations: u64,
    /// LU factorizations of iteration matrices (Radau IIA; TR-BDF2 does not count them).
    pub factorizations: u64,
}

/// Why a solver did not reach the end of its interval. Its state is then the last one it
/// accepted (or the start).
#[derive(Clone, Debug, PartialEq)]
pub enum SolverError {
    /// The arguments or the start values are unusable (not finite, an empty interval, outside
    /// the model's domain).
    Invalid(String),
    /// No step above the floor passed the error test and Newton, at `t`: the problem is stiffer
    /// or rougher there than the tolerances allow (or the model is at a singularity).
    StepTooSmall {
        /// Where the solver stopped.
        t: f64,
        /// The step it could not take.
        h: f64,
    },
    /// One call's limit of steps was reached at `t`: bounds the work of any call.
    StepLimit {
        /// Where the solver stopped.
        t: f64,
        /// The limit.
        steps: usize,
    },
    /// A matrix the method must factor has a zero or non-finite pivot.
    Singular {
        /// Which matrix.
        what: &'static str,
        /// The column of the pivot.
        column: usize,
    },
    /// The model or a linear system failed (values not finite, no acceptable step).
    Failed(String),
}

impl std::fmt::Display for SolverError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SolverError::Invalid(m) | SolverError::Failed(m) => f.write_str(m),
            SolverError::Singular { what, column } => {
                write!(f, "{what} is singular or not finite (column {column})")
            }
            SolverError::StepTooSmall { t, h } => write!(f, "step size {h:e} too small at t = {t}"),
            SolverError::StepLimit { t, steps } => {
                write!(
                    f,
                    "{steps} internal steps did not reach the end (at t = {t})"
                )
            }
        }
    }
}

impl std::error::Error for SolverError {}
