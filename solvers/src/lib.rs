//! Integrators, kept apart from the models: they see only the small ODE trait [`StiffOde`].
//!
//! - [`ode`]: the trait a model implements (right-hand side, optional Jacobian, quadratures).
//! - [`trbdf2`]: TR-BDF2, an L-stable, stiffly accurate ESDIRK of order 2 with an embedded
//!   order-3 error estimate and step control, for stiff systems of a few states.
//! - [`ggl`]: Radau IIA for index-2 DAEs in the Gear-Gupta-Leimkuhler form (the arm).
//! - [`chebyshev`]: piecewise Chebyshev interpolation with derivatives (the arm's linkage).
//!
//! Both integrators speak one vocabulary: [`Stats`] for their work, [`SolverError`] for why they
//! stopped, tolerances as `rtol` with `atol`.

pub mod chebyshev;
pub mod ggl;
pub mod ode;
mod report;
pub mod trbdf2;

pub use ode::StiffOde;
pub use report::{SolverError, Stats};
pub use trbdf2::{integrate, StepReport, Tolerances};
