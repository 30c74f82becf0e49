//! The public solver: the method (tolerances, caches, work space, counters) around its state,
//! adaptive stepping to an exact end time, accessors.

use super::eval::{Layout, Solution};
use super::iteration::{Factored, IterationMatrices, Newton, NEWTON_MAX_ITER, THETA_REUSE};
use super::jacobian::Age;
use super::radau::Radau5;
use super::state::GglState;
use super::step_control::Internal;
use super::system::{GglSystem, Tolerances};
use super::work::Work;
use crate::{SolverError, Stats};
use nalgebra::DVector;

/// First step as a fraction of the first call's interval (the controller takes over after it).
const INITIAL_STEP_FRACTION: f64 = 0.1;
/// A step may exceed the controller's proposal by this fraction to land on the end time
/// without a sliver step (the proposal already holds the safety factor 0.9).
const LANDING_STRETCH: f64 = 0.05;
/// The proposal is kept (with its factored matrices) while it grows by no more than this.
const KEEP_STEP_MAX_RATIO: f64 = 1.2;
/// Attempts at one step before giving up.
const MAX_ATTEMPTS: usize = 60;
/// Internal steps one call may take before it gives up: bounds the work of a call (a 1 ms
/// communication step of the arm takes a handful).
const MAX_STEPS_PER_CALL: usize = 100_000;
/// A step is too small when 0.1 h vanishes next to t in floating point (RADAU5's test).
const MIN_STEP_RELATIVE: f64 = 10.0 * f64::EPSILON;

/// Radau IIA (order 5) integrator for the GGL system; see the module documentation. Serializes
/// as its tolerances and its [`GglState`]; the rest is made again from them.
#[derive(Clone, Debug)]
pub struct GglSolver {
    pub(super) lay: Layout,
    pub(super) tol: Tolerances,
    pub(super) internal: Internal,
    pub(super) coef: Radau5,
    /// The factors (and inverses) of the iteration matrices `state.matrices` records.
    pub(super) iter: IterationMatrices,
    pub(super) ws: Work,
    pub(super) stats: Stats,
    pub(super) state: GglState,
}

impl GglSolver {
    /// A solver at (t0, q0, z0). The state must satisfy f(q0) = 0 and F(q0) z0 = 0 to within
    /// `tol.atol` (in the constraint's units); it is then projected to round-off, and ż and λ1
    /// are computed from the KKT system. λ2 starts at 0.
    pub fn new(
        sys: &mut impl GglSystem,
        t0: f64,
        q0: DVector<f64>,
        z0: DVector<f64>,
        tol: Tolerances,
    ) -> Result<Self, SolverError> {
        let lay = Layout {
            n: sys.dim(),
            m: sys.constraints(),
        };
        check_layout(lay)?;
        check_start(lay, t0, &q0, &z0)?;
        check_tolerances(tol)?;
        let y = Solution {
            q: q0,
            z: z0,
            lambda1: DVector::zeros(lay.m),
            lambda2: DVector::zeros(lay.m),
        };
        let mut solver = Self::around(GglState::new(t0, y, sys.quadratures()), tol);
        solver.check_consistent(sys)?;
        solver.settle(sys)?;
        Ok(solver)
    }

    /// A solver that continues from `state` exactly as the one it was taken from (with the
    /// same `tol`) would have: the iteration matrices are factored again from the state's
    /// Jacobian (not counted in [`Stats`], which start from zero).
    pub fn from_state(state: GglState, tol: Tolerances) -> Result<Self, SolverError> {
        check_layout(state.check()?)?;
        check_tolerances(tol)?;
        let mut solver = Self::around(state, tol);
        let s = &solver.state;
        solver.iter.restore(&s.jacobian, &solver.coef, s.matrices)?;
        Ok(solver)
    }

    /// The method for `tol` around `state`, its caches empty.
    fn around(state: GglState, tol: Tolerances) -> Self {
        let lay = state.layout();
        Self {
            lay,
            tol,
            internal: Internal::new(tol),
            coef: Radau5::new(),
            iter: IterationMatrices::new(lay),
            ws: Work::new(lay, state.quad.len()),
            stats: Stats::default(),
            state,
        }
    }

    /// Integrates to exactly `t_end` with adaptive internal steps, the inputs of `sys` held as
    /// they are. On error the state stays at the last accepted internal step.
    pub fn advance_to(&mut self, sys: &mut impl GglSystem, t_end: f64) -> Result<(), SolverError> {
        let t = self.state.t;
        if !t_end.is_finite() || t_end < t {
            return Err(SolverError::Invalid(format!(
                "t_end = {t_end} is not a finite time after t = {t}"
            )));
        }
        if t_end == t {
            return Ok(());
        }
        let first = INITIAL_STEP_FRACTION * (t_end - t);
        let mut proposal = *self.state.proposal.get_or_insert(first);
        for _ in 0..MAX_STEPS_PER_CALL {
            if self.state.t >= t_end {
                return self.settle(sys);
            }
            proposal = self.step(sys, t_end, proposal)?;
            self.state.proposal = Some(proposal);
        }
        Err(SolverError::StepLimit {
            t: self.state.t,
            steps: MAX_STEPS_PER_CALL,
        })
    }

    /// Forgets step-size history, Jacobian and predictor: call after the inputs of the system
    /// changed discontinuously. The step-size proposal is kept; a first rejection cuts it hard.
    pub fn reset_step_history(&mut self) {
        let s = &mut self.state;
        s.control.reset();
        s.jacobian.age = Age::Stale;
        s.matrices = Factored::NONE;
        s.predictor.forget();
    }

    /// Recomputes ż and λ1 at the current state for the system's present inputs (e.g. after
    /// the caller changed them, before reading accelerations at t).
    pub fn update_accelerations(&mut self, sys: &mut impl GglSystem) -> Result<(), SolverError> {
        self.accelerations(sys)
    }

    /// The integration state, to store and continue from ([`GglSolver::from_state`]).
    pub fn state(&self) -> &GglState {
        &self.state
    }
    pub fn t(&self) -> f64 {
        self.state.t
    }
    pub fn q(&self) -> &DVector<f64> {
        &self.state.y.q
    }
    pub fn z(&self) -> &DVector<f64> {
        &self.state.y.z
    }
    /// Constraint forces (paper eq. 23), consistent with (q, z) at t.
    pub fn lambda1(&self) -> &DVector<f64> {
        &self.state.y.lambda1
    }
    /// Velocity correction (paper eq. 22): zero on the exact solution, tolerance-sized here.
    pub fn lambda2(&self) -> &DVector<f64> {
        &self.state.y.lambda2
    }
    /// Accelerations ż at t (from the KKT system).
    pub fn zdot(&self) -> &DVector<f64> {
        &self.state.zdot
    }
    pub fn tolerances(&self) -> Tolerances {
        self.tol
    }
    /// (n, m): the numbers of coordinates and constraints it was built for.
    pub fn layout(&self) -> (usize, usize) {
        (self.lay.n, self.lay.m)
    }
    /// Work counters since construction (or since the state it continues from).
    pub fn stats(&self) -> Stats {
        self.stats
    }
    /// ∫ g(t, q, z) dt from t0 to t of the system's quadrature integrands.
    pub fn quadratures(&self) -> &DVector<f64> {
        &self.state.quad
    }

    /// Largest step ≤ (1 + stretch)·proposal that divides the remaining interval evenly, so the
    /// last step lands on t_end and a steady proposal gives the same steps in every call.
    fn landing_step(&self, proposal: f64, remaining: f64) -> f64 {
        let mut hp = proposal;
        if let Some(made) = self.state.matrices.h {
            if (1.0..=KEEP_STEP_MAX_RATIO).contains(&(hp / made)) {
                hp = made;
            }
        }
        let pieces = (remaining / (hp * (1.0 + LANDING_STRETCH))).ceil().max(1.0);
        remaining / pieces
    }

    /// One accepted step (with as many rejected attempts as needed) from the controller's
    /// `proposal`; returns its next proposal.
    fn step<S: GglSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t_end: f64,
        proposal: f64,
    ) -> Result<f64, SolverError> {
        let remaining = t_end - self.state.t;
        let mut h = self.landing_step(proposal, remaining);
        self.scale(sys)?;
        let jump = self.evaluate_start(sys)?;
        let mut retried = false;
        for _ in 0..MAX_ATTEMPTS {
            if h.is_nan() || h <= MIN_STEP_RELATIVE * self.state.t.abs() {
                return Err(SolverError::StepTooSmall { t: self.state.t, h });
            }
            self.prepare_matrices(sys, h)?;
            match self.newton(sys, h, jump) {
                Newton::Failed(factor) => {
                    self.stats.newton_failures += 1;
                    h *= factor;
                }
                Newton::Converged { iterations, theta } => {
                    let refine = retried || self.state.control.first();
                    let err = self.error_estimate(sys, h, refine);
                    if err < 1.0 {
                        self.integrate_quadratures(sys, h);
                        let control = &mut self.state.control;
                        let next = control.accepted(h, err, iterations, NEWTON_MAX_ITER, retried);
                        self.accept(h, h == remaining, t_end, theta);
                        return Ok(next);
                    }
                    self.stats.rejected_steps += 1;
                    h = self
                        .state
                        .control
                        .rejected(h, err, iterations, NEWTON_MAX_ITER);
                }
            }
            retried = true;
            if self.state.jacobian.age == Age::Earlier {
                self.state.jacobian.age = Age::Stale;
            }
        }
        Err(SolverError::Failed(format!(
            "no acceptable step after {MAX_ATTEMPTS} attempts at t = {}",
            self.state.t
        )))
    }

    /// Evaluates the Jacobian and factors the iteration matrices where needed for a step h.
    fn prepare_matrices<S: GglSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        h: f64,
    ) -> Result<(), SolverError> {
        let (ws, s) = (&mut self.ws, &mut self.state);
        if s.jacobian.age == Age::Stale {
            s.jacobian
                .evaluate(sys, s.t, &s.y, &s.zdot, &mut ws.p, &mut ws.fd);
            self.stats.jacobian_evaluations += 1;
            s.matrices = Factored::NONE;
        }
        if !s.matrices.usable(h) {
            self.iter
                .factor(&s.jacobian, &self.coef, h, &mut s.matrices)?;
            self.stats.factorizations += 1;
        }
        Ok(())
    }

    /// Moves to the end of the step: y1 = y0 + Z3 (c3 = 1), keeps the collocation polynomial.
    fn accept(&mut self, h: f64, last: bool, t_end: f64, theta: f64) {
        let (n, m) = (self.lay.n, self.lay.m);
        let (s, zs) = (&mut self.state, &self.ws.zs);
        s.predictor.update(&self.coef, zs, h);
        let w = &self.coef.w;
        for i in 0..n {
            // ż at the end point from the collocation derivative (used to linearize only).
            s.zdot[i] =
                (w[(2, 0)] * zs[0][n + i] + w[(2, 1)] * zs[1][n + i] + w[(2, 2)] * zs[2][n + i])
                    / h;
        }
        let z3 = &zs[2];
        s.y.q += z3.rows(0, n);
        s.y.z += z3.rows(n, n);
        s.y.lambda1 += z3.rows(2 * n, m);
        s.y.lambda2 += z3.rows(2 * n + m, m);
        s.reference.release();
        s.t = if last { t_end } else { s.t + h };
        s.jacobian.age = if theta <= THETA_REUSE {
            Age::Earlier
        } else {
            Age::Stale
        };
        self.ws.man.age = self.ws.man.age.moved();
        self.stats.steps += 1;
    }

    /// `count` steps of constant size h without error control (for convergence-order tests).
    #[cfg(test)]
    pub(super) fn fixed_steps<S: GglSystem>(
        &mut self,
        sys: &mut S,
        h: f64,
        count: usize,
    ) -> Result<(), SolverError> {
        for _ in 0..count {
            self.scale(sys)?;
            let jump = self.evaluate_start(sys)?;
            self.prepare_matrices(sys, h)?;
            let mut outcome = self.newton(sys, h, jump);
            if let Newton::Failed(_) = outcome {
                // As `step` does: retry once with a fresh Jacobian.
                self.state.jacobian.age = Age::Stale;
                self.prepare_matrices(sys, h)?;
                outcome = self.newton(sys, h, jump);
            }
            match outcome {
                Newton::Converged { theta, .. } => {
                    self.integrate_quadratures(sys, h);
                    self.accept(h, false, 0.0, theta)
                }
                Newton::Failed(_) => {
                    return Err(SolverError::Failed(format!(
                        "Newton failed at t = {}",
                        self.state.t
                    )))
                }
            }
        }
        self.settle(sys)
    }

    /// Error weights atol + rtol |q0| over q, atol ω + rtol |z0| over z with the system's
    /// velocity scales ω at q0.
    fn scale<S: GglSystem + ?Sized>(&mut self, sys: &mut S) -> Result<(), SolverError> {
        let n = self.lay.n;
        let Internal { rtol, atol, .. } = self.internal;
        let (ws, y) = (&mut self.ws, &self.state.y);
        let omega = &mut ws.velocity_scales;
        sys.velocity_scales(&y.q, omega.as_mut_slice());
        if !omega.iter().all(|w| w.is_finite() && *w > 0.0) {
            return Err(SolverError::Failed(format!(
                "velocity scales must be finite and positive, got {:?}",
                omega.as_slice()
            )));
        }
        for i in 0..n {
            ws.scal[i] = atol + rtol * y.q[i].abs();
            ws.scal[n + i] = atol * omega[i] + rtol * y.z[i].abs();
        }
        Ok(())
    }
}

/// n > 0 coordinates, m ≤ n constraints.
fn check_layout(lay: Layout) -> Result<(), SolverError> {
    if lay.n == 0 || lay.m > lay.n {
        return Err(SolverError::Invalid(format!(
            "system sizes n = {}, m = {} (need n > 0, m ≤ n)",
            lay.n, lay.m
        )));
    }
    Ok(())
}

/// (t0, q0, z0) finite, of the system's size.
fn check_start(
    lay: Layout,
    t0: f64,
    q0: &DVector<f64>,
    z0: &DVector<f64>,
) -> Result<(), SolverError> {
    if q0.len() != lay.n || z0.len() != lay.n {
        return Err(SolverError::Invalid(format!(
            "q0, z0 have {} and {} entries, the system {}",
            q0.len(),
            z0.len(),
            lay.n
        )));
    }
    if !t0.is_finite() || !q0.iter().chain(z0.iter()).all(|v| v.is_finite()) {
        return Err(SolverError::Invalid("t0, q0 and z0 must be finite".into()));
    }
    Ok(())
}

/// 0 < rtol < 1, atol > 0.
fn check_tolerances(tol: Tolerances) -> Result<(), SolverError> {
    let ok = |v: f64| v.is_finite() && v > 0.0;
    if !ok(tol.rtol) || !ok(tol.atol) || tol.rtol >= 1.0 {
        return Err(SolverError::Invalid(format!(
            "tolerances rtol = {}, atol = {} (need 0 < rtol < 1, atol > 0)",
            tol.rtol, tol.atol
        )));
    }
    Ok(())
}
