//! The crate's one error type: why a model refused its parameters, inputs or state, or why a
//! step did not reach its end.

use crate::arm::types::name;
use solvers::SolverError;

/// Why a model could not be built, checked, or stepped. Its text is the message an importer
/// finally sees; [`std::error::Error::source`] gives the error underneath, where there is one
/// (the solver's, the encoder's, or the one a [`Error::Stopped`] step ran into).
#[derive(Clone, Debug, PartialEq)]
pub enum Error {
    /// A parameter outside its domain, by the name the model declares it under (`name[index]`
    /// for an element of an array): `"{name}[{index}] {reason}"`.
    InvalidParameter {
        /// The parameter's declared name.
        name: &'static str,
        /// The element (from 1) of an array parameter.
        index: Option<usize>,
        /// What is wrong with it, the value included.
        reason: String,
    },
    /// An input outside its domain, by its declared name: "`name` `reason`".
    InvalidInput {
        /// The input's declared name.
        name: &'static str,
        /// What is wrong with it, the value included.
        reason: String,
    },
    /// An argument of a call that is unusable (a step size, the rod force law); nothing changed.
    InvalidArgument(String),
    /// The driving linkage does not work where it must (it does not assemble, reaches a
    /// toggle, runs the wrong way, or a position is out of its reach).
    Linkage(String),
    /// The linkage cannot reach the piston position `x` (m), because of `source`.
    Unreachable {
        /// The piston position (m).
        x: f64,
        /// Why.
        source: Box<Error>,
    },
    /// The arm's locked modes cannot be computed from its parameters.
    Modes(&'static str),
    /// The arm's static equilibrium cannot be found.
    Statics(&'static str),
    /// The gas cannot follow the piston moving at `velocity` (m/s) over `h` (s).
    GasOverdrawn {
        /// The piston's velocity (m/s).
        velocity: f64,
        /// The step (s).
        h: f64,
    },
    /// A state (decoded from an FMU state) does not belong to the model its parameters build.
    StateMismatch(&'static str),
    /// The model's constants could not be encoded for a comparison.
    Encode(postcard::Error),
    /// A solver did not reach the end of its interval, or refused its arguments.
    Solver(SolverError),
    /// The arm's solver or its constrained response failed: `source`, and where the state
    /// shows why, `indefinite_at`, the modal coordinates at which the inertia matrix is no
    /// longer positive definite.
    Arm {
        /// What failed.
        source: Box<Error>,
        /// q_r at which M(q) is not positive definite, when it is not.
        indefinite_at: Option<Vec<f64>>,
    },
    /// A step stopped early at `reached` (between its start and its end), in a consistent state
    /// that can be read or restored; a caller may retry from there with a smaller step. Any
    /// other error of a step left the state as it was before the call.
    Stopped {
        /// The time the model reached, where its state is.
        reached: f64,
        /// Why it stopped.
        reason: Box<Error>,
    },
}

impl Error {
    /// [`Error::InvalidParameter`] for a scalar parameter.
    pub fn parameter(name: &'static str, reason: impl Into<String>) -> Self {
        Error::InvalidParameter {
            name,
            index: None,
            reason: reason.into(),
        }
    }

    /// [`Error::InvalidInput`].
    pub fn input(name: &'static str, reason: impl Into<String>) -> Self {
        Error::InvalidInput {
            name,
            reason: reason.into(),
        }
    }
}

impl std::fmt::Display for Error {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Error::InvalidParameter {
                name,
                index,
                reason,
            } => match index {
                Some(i) => write!(f, "{name}[{i}] {reason}"),
                None => write!(f, "{name} {reason}"),
            },
            Error::InvalidInput { name, reason } => write!(f, "{name} {reason}"),
            Error::InvalidArgument(m) | Error::Linkage(m) => f.write_str(m),
            Error::Unreachable { x, source } => write!(
                f,
                "the linkage cannot reach X = {x} m ({}, {}): {source}",
                name::CYLINDER_STROKE,
                name::MECHANISM_STROKE_MARGIN
            ),
            Error::Modes(m) => write!(f, "{}: {m}", name::ARM_MODES),
            Error::Statics(m) => write!(f, "static equilibrium: {m}"),
            Error::GasOverdrawn { velocity, h } => write!(
                f,
                "the gas cannot follow the piston at {velocity} m/s over {h} s: a chamber's \
                 pressure would not stay positive"
            ),
            Error::StateMismatch(m) => f.write_str(m),
            Error::Encode(e) => write!(f, "{e}"),
            Error::Solver(e) => write!(f, "{e}"),
            Error::Arm {
                source,
                indefinite_at,
            } => {
                write!(f, "arm: {source}")?;
                match indefinite_at {
                    Some(q) => write!(
                        f,
                        "; the inertia matrix M(q) is no longer positive definite at the \
                         deflection reached (q_r = {q:.3?}): the second-order model of paper \
                         eqs. 6-8 holds for small deflections only"
                    ),
                    None => Ok(()),
                }
            }
            Error::Stopped { reached, reason } => {
                write!(f, "{reason} (stopped at t = {reached})")
            }
        }
    }
}

impl std::error::Error for Error {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Error::Unreachable { source, .. } | Error::Arm { source, .. } => Some(source.as_ref()),
            Error::Stopped { reason, .. } => Some(reason.as_ref()),
            Error::Encode(e) => Some(e),
            Error::Solver(e) => Some(e),
            _ => None,
        }
    }
}

impl From<SolverError> for Error {
    fn from(e: SolverError) -> Self {
        Error::Solver(e)
    }
}

impl From<postcard::Error> for Error {
    fn from(e: postcard::Error) -> Self {
        Error::Encode(e)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::error::Error as _;

    #[test]
    fn a_stopped_arm_step_reads_as_before_and_chains_down_to_the_solver() {
        let solver = SolverError::StepTooSmall { t: 1.5, h: 1e-12 };
        let e = Error::Stopped {
            reached: 1.5,
            reason: Box::new(Error::Arm {
                source: Box::new(solver.clone().into()),
                indefinite_at: Some(vec![0.01234, -0.5]),
            }),
        };
        assert_eq!(
            e.to_string(),
            "arm: step size 1e-12 too small at t = 1.5; the inertia matrix M(q) is no longer \
             positive definite at the deflection reached (q_r = [0.012, -0.500]): the \
             second-order model of paper eqs. 6-8 holds for small deflections only (stopped at \
             t = 1.5)"
        );
        let arm = e.source().expect("the arm's error");
        let physics = arm.source().expect("the physics' error");
        let inner = physics.source().expect("the solver's error");
        assert_eq!(inner.downcast_ref::<SolverError>(), Some(&solver));
    }

    #[test]
    fn parameters_read_by_their_declared_names() {
        let gauge = Error::InvalidParameter {
            name: "gauge.position",
            index: Some(2),
            reason: "must lie on the arm".into(),
        };
        assert_eq!(gauge.to_string(), "gauge.position[2] must lie on the arm");
        let reach = Error::Unreachable {
            x: 0.3,
            source: Box::new(Error::Linkage("no theta6".into())),
        };
        assert_eq!(
            reach.to_string(),
            "the linkage cannot reach X = 0.3 m (cylinder.stroke, mechanism.strokeMargin): \
             no theta6"
        );
        assert!(reach.source().is_some() && gauge.source().is_none());
    }
}
