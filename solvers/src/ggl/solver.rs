//! The public solver: state, adaptive stepping to an exact end time, accessors.

use super::dense::Dense;
use super::eval::{Layout, State};
use super::iteration::{IterationMatrices, Newton, NEWTON_MAX_ITER, THETA_REUSE};
use super::jacobian::Jacobian;
use super::radau::Radau5;
use super::step_control::{History, Internal};
use super::system::{GglSystem, Tolerances};
use super::work::Work;
use crate::{SolverError, Stats};
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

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

/// Radau IIA (order 5) integrator for the GGL system; see the module documentation.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct GglSolver {
    pub(super) lay: Layout,
    pub(super) tol: Tolerances,
    pub(super) internal: Internal,
    pub(super) t: f64,
    pub(super) s: State,
    /// ż: from the consistent-acceleration solve after each call, from the collocation
    /// polynomial between internal steps (there only used to linearize).
    pub(super) zdot: DVector<f64>,
    /// Proposed next step; 0 until the first call chooses one.
    pub(super) h: f64,
    pub(super) hist: History,
    pub(super) jac: Jacobian,
    /// The stored Jacobian may be used (else it is evaluated before the next attempt).
    pub(super) jac_valid: bool,
    /// The stored Jacobian was evaluated at the current point.
    pub(super) jac_current: bool,
    pub(super) iter: IterationMatrices,
    pub(super) dense: Dense,
    pub(super) stats: Stats,
    /// h(t, q, z) as the last consistent-acceleration solve saw it, with the inputs of then;
    /// valid while `settled` (until a step moves the state): the reference for input jumps.
    pub(super) settled_forces: DVector<f64>,
    pub(super) settled: bool,
    /// ∫ g dt since t0 of the system's quadrature integrands.
    pub(super) quad: DVector<f64>,
    #[serde(skip)]
    pub(super) quad_g: DVector<f64>,
    #[serde(skip)]
    pub(super) coef: Radau5,
    #[serde(skip)]
    pub(super) ws: Work,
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
        validate(lay, t0, &q0, &z0, tol)?;
        let s = State {
            q: q0,
            z: z0,
            lambda1: DVector::zeros(lay.m),
            lambda2: DVector::zeros(lay.m),
        };
        let mut solver = Self {
            lay,
            tol,
            internal: Internal::new(tol),
            t: t0,
            s,
            zdot: DVector::zeros(lay.n),
            h: 0.0,
            hist: History::new(),
            jac: Jacobian::new(lay),
            jac_valid: false,
            jac_current: false,
            iter: IterationMatrices::new(lay),
            dense: Dense::new(lay.size()),
            stats: Stats::default(),
            settled_forces: DVector::zeros(lay.n),
            settled: false,
            quad: DVector::zeros(sys.quadratures()),
            quad_g: DVector::zeros(sys.quadratures()),
            coef: Radau5::new(),
            ws: Work::new(lay),
        };
        solver.check_consistent(sys)?;
        solver.settle(sys)?;
        Ok(solver)
    }

    /// Integrates to exactly `t_end` with adaptive internal steps, the inputs of `sys` held as
    /// they are. On error the state stays at the last accepted internal step.
    pub fn advance_to(&mut self, sys: &mut impl GglSystem, t_end: f64) -> Result<(), SolverError> {
        if !t_end.is_finite() || t_end < self.t {
            return Err(SolverError::Invalid(format!(
                "t_end = {t_end} is not a finite time after t = {}",
                self.t
            )));
        }
        if t_end == self.t {
            return Ok(());
        }
        self.ensure_work();
        if self.h <= 0.0 {
            self.h = INITIAL_STEP_FRACTION * (t_end - self.t);
        }
        for _ in 0..MAX_STEPS_PER_CALL {
            if self.t >= t_end {
                return self.settle(sys);
            }
            self.step(sys, t_end)?;
        }
        Err(SolverError::StepLimit {
            t: self.t,
            steps: MAX_STEPS_PER_CALL,
        })
    }

    /// Forgets step-size history, Jacobian and predictor: call after the inputs of the system
    /// changed discontinuously. The step-size proposal is kept; a first rejection cuts it hard.
    pub fn reset_step_history(&mut self) {
        self.hist.reset();
        self.jac_valid = false;
        self.jac_current = false;
        self.iter.valid = false;
        self.dense.valid = false;
    }

    /// Recomputes ż and λ1 at the current state for the system's present inputs (e.g. after
    /// the caller changed them, before reading accelerations at t).
    pub fn update_accelerations(&mut self, sys: &mut impl GglSystem) -> Result<(), SolverError> {
        self.ensure_work();
        self.accelerations(sys)
    }

    pub fn t(&self) -> f64 {
        self.t
    }
    pub fn q(&self) -> &DVector<f64> {
        &self.s.q
    }
    pub fn z(&self) -> &DVector<f64> {
        &self.s.z
    }
    /// Constraint forces (paper eq. 23), consistent with (q, z) at t.
    pub fn lambda1(&self) -> &DVector<f64> {
        &self.s.lambda1
    }
    /// Velocity correction (paper eq. 22): zero on the exact solution, tolerance-sized here.
    pub fn lambda2(&self) -> &DVector<f64> {
        &self.s.lambda2
    }
    /// Accelerations ż at t (from the KKT system).
    pub fn zdot(&self) -> &DVector<f64> {
        &self.zdot
    }
    pub fn tolerances(&self) -> Tolerances {
        self.tol
    }
    /// (n, m): the numbers of coordinates and constraints it was built for.
    pub fn layout(&self) -> (usize, usize) {
        (self.lay.n, self.lay.m)
    }
    pub fn stats(&self) -> Stats {
        self.stats
    }
    /// ∫ g(t, q, z) dt from t0 to t of the system's quadrature integrands.
    pub fn quadratures(&self) -> &DVector<f64> {
        &self.quad
    }

    /// Scratch is not serialized: size it after deserialization.
    pub(super) fn ensure_work(&mut self) {
        if self.ws.lay != self.lay {
            self.ws = Work::new(self.lay);
        }
    }

    /// Largest step ≤ (1 + stretch)·proposal that divides the remaining interval evenly, so the
    /// last step lands on t_end and a steady proposal gives the same steps in every call.
    fn landing_step(&self, remaining: f64) -> f64 {
        let mut hp = self.h;
        if self.iter.valid && (1.0..=KEEP_STEP_MAX_RATIO).contains(&(hp / self.iter.h)) {
            hp = self.iter.h;
        }
        let pieces = (remaining / (hp * (1.0 + LANDING_STRETCH))).ceil().max(1.0);
        remaining / pieces
    }

    /// One accepted step (with as many rejected attempts as needed).
    fn step<S: GglSystem + ?Sized>(&mut self, sys: &mut S, t_end: f64) -> Result<(), SolverError> {
        let remaining = t_end - self.t;
        let mut h = self.landing_step(remaining);
        self.scale(sys)?;
        self.evaluate_start(sys)?;
        for _ in 0..MAX_ATTEMPTS {
            if h.is_nan() || h <= MIN_STEP_RELATIVE * self.t.abs() {
                return Err(SolverError::StepTooSmall { t: self.t, h });
            }
            self.prepare_matrices(sys, h)?;
            match self.newton(sys, h) {
                Newton::Failed(factor) => {
                    self.stats.newton_failures += 1;
                    self.hist.reject_last = true;
                    h *= factor;
                }
                Newton::Converged { iterations, theta } => {
                    let err = self.error_estimate(sys, h);
                    if err < 1.0 {
                        self.integrate_quadratures(sys, h);
                        let newh = self.hist.accepted(h, err, iterations, NEWTON_MAX_ITER);
                        self.accept(h, h == remaining, t_end, theta);
                        self.h = newh;
                        return Ok(());
                    }
                    self.stats.rejected_steps += 1;
                    h = self.hist.rejected(h, err, iterations, NEWTON_MAX_ITER);
                }
            }
            if !self.jac_current {
                self.jac_valid = false;
            }
        }
        Err(SolverError::Failed(format!(
            "no acceptable step after {MAX_ATTEMPTS} attempts at t = {}",
            self.t
        )))
    }

    /// Evaluates the Jacobian and factors the iteration matrices where needed for a step h.
    fn prepare_matrices<S: GglSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        h: f64,
    ) -> Result<(), SolverError> {
        if !self.jac_valid {
            let ws = &mut self.ws;
            self.jac
                .evaluate(sys, self.t, &self.s, &self.zdot, &mut ws.p, &mut ws.fd);
            self.stats.jacobian_evaluations += 1;
            self.jac_valid = true;
            self.jac_current = true;
            self.iter.valid = false;
        }
        if !self.iter.usable(h) {
            self.iter.factor(&self.jac, &self.coef, h)?;
            self.stats.factorizations += 1;
        }
        Ok(())
    }

    /// Moves to the end of the step: y1 = y0 + Z3 (c3 = 1), keeps the collocation polynomial.
    fn accept(&mut self, h: f64, last: bool, t_end: f64, theta: f64) {
        let n = self.lay.n;
        self.dense.update(&self.coef, &self.ws.zs, h);
        for i in 0..n {
            // ż at the end point from the collocation derivative (used to linearize only).
            let w = &self.coef.w;
            let zs = &self.ws.zs;
            self.zdot[i] =
                (w[(2, 0)] * zs[0][n + i] + w[(2, 1)] * zs[1][n + i] + w[(2, 2)] * zs[2][n + i])
                    / h;
        }
        let z3 = &self.ws.zs[2];
        let m = self.lay.m;
        self.s.q += z3.rows(0, n);
        self.s.z += z3.rows(n, n);
        self.s.lambda1 += z3.rows(2 * n, m);
        self.s.lambda2 += z3.rows(2 * n + m, m);
        self.ws.man.factored = false;
        self.settled = false;
        self.t = if last { t_end } else { self.t + h };
        self.stats.steps += 1;
        self.jac_current = false;
        self.jac_valid = theta <= THETA_REUSE;
    }

    /// `count` steps of constant size h without error control (for convergence-order tests).
    #[cfg(test)]
    pub(super) fn fixed_steps<S: GglSystem>(
        &mut self,
        sys: &mut S,
        h: f64,
        count: usize,
    ) -> Result<(), SolverError> {
        self.ensure_work();
        for _ in 0..count {
            self.scale(sys)?;
            self.evaluate_start(sys)?;
            self.prepare_matrices(sys, h)?;
            let mut outcome = self.newton(sys, h);
            if let Newton::Failed(_) = outcome {
                // As `step` does: retry once with a fresh Jacobian.
                self.jac_valid = false;
                self.prepare_matrices(sys, h)?;
                outcome = self.newton(sys, h);
            }
            match outcome {
                Newton::Converged { theta, .. } => {
                    self.integrate_quadratures(sys, h);
                    self.accept(h, false, 0.0, theta)
                }
                Newton::Failed(_) => {
                    return Err(SolverError::Failed(format!(
                        "Newton failed at t = {}",
                        self.t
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
        let omega = &mut self.ws.velocity_scales;
        sys.velocity_scales(&self.s.q, omega.as_mut_slice());
        if !omega.iter().all(|w| w.is_finite() && *w > 0.0) {
            return Err(SolverError::Failed(format!(
                "velocity scales must be finite and positive, got {:?}",
                omega.as_slice()
            )));
        }
        for i in 0..n {
            self.ws.scal[i] = atol + rtol * self.s.q[i].abs();
            self.ws.scal[n + i] = atol * omega[i] + rtol * self.s.z[i].abs();
        }
        Ok(())
    }
}

fn validate(
    lay: Layout,
    t0: f64,
    q0: &DVector<f64>,
    z0: &DVector<f64>,
    tol: Tolerances,
) -> Result<(), SolverError> {
    if lay.n == 0 || lay.m > lay.n {
        return Err(SolverError::Invalid(format!(
            "system sizes n = {}, m = {} (need n > 0, m ≤ n)",
            lay.n, lay.m
        )));
    }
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
    let ok = |v: f64| v.is_finite() && v > 0.0;
    if !ok(tol.rtol) || !ok(tol.atol) || tol.rtol >= 1.0 {
        return Err(SolverError::Invalid(format!(
            "tolerances rtol = {}, atol = {} (need 0 < rtol < 1, atol > 0)",
            tol.rtol, tol.atol
        )));
    }
    Ok(())
}
