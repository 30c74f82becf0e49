//! Error norm, tolerance scaling and step-size selection, following RADAU5 (Hairer & Wanner,
//! *Solving ODEs II*, sect. IV.8: eq. 8.21 for the step-size rule, the predictive controller of
//! Gustafsson (1994) for accepted steps).

use super::system::Tolerances;
use serde::{Deserialize, Serialize};

/// Safety factor on the optimal step.
const SAFETY: f64 = 0.9;
/// The next step is at most this many times the current one ...
const MAX_GROWTH: f64 = 8.0;
/// ... and at least this fraction of it.
const MAX_SHRINK: f64 = 0.2;
/// Step reduction after a rejected first step (the estimate's scale is unknown there).
const FIRST_REJECT_FACTOR: f64 = 0.1;
/// Exponent of the error estimate: it is O(h⁴) (embedded order 3).
const ERROR_EXPONENT: f64 = 0.25;
/// Lower bound of the remembered error, so one very accurate step does not inflate the next.
const MIN_REMEMBERED_ERROR: f64 = 1e-2;
/// Smallest error used in the controller (avoids division by zero for exact steps).
pub(super) const MIN_ERROR: f64 = 1e-10;
/// Upper bound of the Newton stopping tolerance in the scaled norm.
const MAX_NEWTON_TOLERANCE: f64 = 0.03;

/// Tolerances as the method uses them. The embedded estimate is of order 3 while the method is
/// of order 5, so RADAU5 maps rtol to 0.1 rtol^(2/3) to make the global error roughly
/// proportional to the requested tolerance; the Newton tolerance is RADAU5's default.
#[derive(Clone, Copy, Debug)]
pub(super) struct Internal {
    pub rtol: f64,
    pub atol: f64,
    pub newton_tol: f64,
}

impl Internal {
    pub fn new(tol: Tolerances) -> Self {
        let rtol = 0.1 * tol.rtol.powf(2.0 / 3.0);
        let atol = rtol * tol.atol / tol.rtol;
        let newton_tol = (10.0 * f64::EPSILON / rtol).max(MAX_NEWTON_TOLERANCE.min(rtol.sqrt()));
        Self {
            rtol,
            atol,
            newton_tol,
        }
    }
}

/// What the controller remembers between steps (part of the state).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(super) struct History {
    /// Newton's contraction estimate θ/(1-θ), carried into the next step's first iteration.
    pub faccon: f64,
    /// The last accepted step, for the predictive controller; None since start or reset (a
    /// rejection then cuts h by `FIRST_REJECT_FACTOR`).
    last: Option<Accepted>,
}

/// An accepted step h and its (bounded) error.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
struct Accepted {
    h: f64,
    err: f64,
}

/// Step ratio h_old/h_new from the error and the Newton iterations used (RADAU5's rule: fewer
/// iterations allow a bolder step).
fn quotient(err: f64, newton_iterations: usize, max_iterations: usize) -> f64 {
    let cfac = SAFETY * (1 + 2 * max_iterations) as f64;
    let fac = SAFETY.min(cfac / (newton_iterations + 2 * max_iterations) as f64);
    (err.powf(ERROR_EXPONENT) / fac).clamp(1.0 / MAX_GROWTH, 1.0 / MAX_SHRINK)
}

impl History {
    pub fn new() -> Self {
        Self {
            faccon: 1.0,
            last: None,
        }
    }

    /// Forgets the smoothness seen so far (after a discontinuity of the inputs).
    pub fn reset(&mut self) {
        *self = Self::new();
    }

    /// No step accepted since start or reset: the error estimate's scale is unknown.
    pub fn first(&self) -> bool {
        self.last.is_none()
    }

    /// Next step after an accepted step h with error `err`; after a rejected attempt at this
    /// step (`retried`) it does not grow.
    pub fn accepted(
        &mut self,
        h: f64,
        err: f64,
        newt: usize,
        max_newt: usize,
        retried: bool,
    ) -> f64 {
        let mut quot = quotient(err, newt, max_newt);
        if let Some(last) = self.last {
            let gus = (last.h / h) * (err * err / last.err).powf(ERROR_EXPONENT) / SAFETY;
            quot = quot.max(gus.clamp(1.0 / MAX_GROWTH, 1.0 / MAX_SHRINK));
        }
        self.last = Some(Accepted {
            h,
            err: err.max(MIN_REMEMBERED_ERROR),
        });
        let mut h_new = h / quot;
        if retried {
            h_new = h_new.min(h);
        }
        // Finite even after a step near the largest double (the state must stay serializable).
        h_new.min(f64::MAX)
    }

    /// Next attempt after the error test rejected step h.
    pub fn rejected(&self, h: f64, err: f64, newt: usize, max_newt: usize) -> f64 {
        if self.first() {
            h * FIRST_REJECT_FACTOR
        } else {
            h / quotient(err, newt, max_newt)
        }
    }
}

/// Scaled RMS norm over the differential entries (the multipliers are left out: they are
/// index-2 variables whose local error is of lower order; HW VII.4).
pub(super) fn rms(v: &nalgebra::DVector<f64>, scal: &nalgebra::DVector<f64>) -> f64 {
    let nd = scal.len();
    let s: f64 = (0..nd).map(|i| (v[i] / scal[i]).powi(2)).sum();
    (s / nd.max(1) as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn controller_grows_on_small_errors_and_shrinks_on_large_ones() {
        let mut h = History::new();
        let grown = h.accepted(1e-3, 1e-6, 1, 7, false);
        assert!(grown > 1e-3 && grown <= MAX_GROWTH * 1e-3);
        let shrunk = h.rejected(1e-3, 10.0, 2, 7);
        // err = 10 → h·0.9/10^0.25 ≈ 0.51 h (within SAFETY and the clamp).
        assert!((MAX_SHRINK * 1e-3..1e-3).contains(&shrunk));
        assert!((shrunk - 1e-3 * 0.9 / 10f64.powf(0.25)).abs() < 1e-3 * 0.05);
    }

    /// A step above an eighth of the largest double, accepted with the smallest error, grows by
    /// the full factor 8 beyond it: the proposal stays the largest double (it is part of the
    /// FMU state, which holds finite numbers only).
    #[test]
    fn the_proposal_after_a_step_near_the_largest_double_is_finite() {
        let mut h = History::new();
        assert_eq!(h.accepted(f64::MAX / 2.0, MIN_ERROR, 1, 7, false), f64::MAX);
    }

    #[test]
    fn first_rejection_cuts_hard() {
        let h = History::new();
        assert_eq!(h.rejected(1.0, 2.0, 1, 7), FIRST_REJECT_FACTOR);
    }
}
