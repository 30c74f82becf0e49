//! Integrator for index-2 DAEs in Gear-Gupta-Leimkuhler (GGL) form, paper eqs. 22-25:
//!
//! ```text
//! M(q) q' = M(q) z - F(q)ᵀ λ2        (22)
//! M(q) z' = h(t, q, z) - F(q)ᵀ λ1    (23)
//! 0 = f(q)                           (24)
//! 0 = F(q) z                         (25)   (printed as Fᵀ z; F = ∂f/∂q is m x n)
//! ```
//!
//! # Method: Radau IIA, 3 stages, order 5
//!
//! Why this method:
//! - It is made for this problem class: for index-2 systems in Hessenberg form (GGL is one,
//!   with y = (q, z) and the multipliers (λ1, λ2)), Radau IIA converges with order 5 in q and z
//!   (Hairer, Lubich & Roche, *The Numerical Solution of Differential-Algebraic Systems by
//!   Runge-Kutta Methods*, LNM 1409, 1989; Hairer & Wanner, *Solving ODEs II*, sect. VII.4).
//! - It is L-stable: stiff elastic modes and end-stop contacts with ωh ≫ 1 are damped, not
//!   amplified; BDF above order 2 is not A-stable near the imaginary axis, where the arm's
//!   lightly damped modes live.
//! - It is a one-step method: the caller's inputs are piecewise constant on 1 ms macro steps,
//!   and every call must land exactly on its end time. Radau needs no multistep history to
//!   restart or rescale at a step-size change, so landing and discontinuities cost nothing.
//!
//! Implementation after RADAU5 (Hairer & Wanner, sect. IV.8): simplified Newton on the stage
//! equations decoupled by the eigen-transformation of A⁻¹ into one real and one complex
//! system (the latter factored in complex arithmetic), iteration matrices reused across steps
//! while Newton contracts well, the embedded error estimate with the multipliers left out of
//! the error test, the predictive (Gustafsson) step-size controller. The time-dependent mass
//! matrix B(q) = diag(M, M, 0, 0) enters the residuals exactly and the iteration matrix frozen.
//! One departure: the Newton starting guess (the extrapolated collocation polynomial) is
//! corrected at the first step of a call for the caller's changed inputs (see `start`).
//! After each call the state is projected onto f = 0, F z = 0 and λ1, ż are recomputed from the
//! KKT system (see `manifold`).
//! No allocation happens inside `advance_to` (all work space is sized with the method).
//!
//! # State and method
//!
//! The integration state is one value, [`GglState`], apart from the method, as diffsol keeps
//! its `BdfState`: everything the next step needs to continue bit for bit as the uninterrupted
//! run (including the Jacobian, which is kept across steps and calls while Newton contracts
//! well, and which iteration matrices were factored from it). The method, [`GglSolver`], adds
//! the tolerances, the factors and inverses of the iteration matrices (made again from the
//! state), the work space and the counters. A solver serializes as its tolerances and state.

mod complex_lu;
mod dense;
mod eval;
mod iteration;
mod jacobian;
mod lu;
mod manifold;
mod newton;
mod quadrature;
mod radau;
mod solver;
mod start;
mod state;
mod step_control;
mod stored;
mod system;
mod work;

#[cfg(test)]
mod tests;

pub use solver::GglSolver;
pub use state::GglState;
pub use system::{GglSystem, Tolerances};
