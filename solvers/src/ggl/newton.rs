//! One Radau IIA step: the simplified Newton iteration on the stage equations, decoupled by
//! the eigen-transformation of A⁻¹ into one real and one complex linear system (HW IV.8,
//! eqs. 8.16-8.18), and the embedded error estimate (eqs. 8.19-8.20).

use super::eval::subtract_inertia;
use super::iteration::{Newton, NEWTON_MAX_ITER, THETA_REUSE};
use super::solver::GglSolver;
use super::step_control::{rms, MIN_ERROR};
use super::system::GglSystem;

/// Contraction rate at which the iteration counts as diverging.
const THETA_DIVERGE: f64 = 0.99;
/// Step reduction after a diverging or non-finite iteration.
const NEWTON_FAIL_FACTOR: f64 = 0.5;
/// Bounds of the predicted Newton overshoot used to choose the retry step (RADAU5).
const OVERSHOOT_MIN: f64 = 1e-4;
const OVERSHOOT_MAX: f64 = 20.0;
/// Safety of the retry step after a predicted Newton failure.
const OVERSHOOT_SAFETY: f64 = 0.8;

impl GglSolver {
    /// Stage derivative K_i = (1/h) Σ_j W_ij Z_j (differential part) into `work.k`.
    fn stage_derivative(&mut self, i: usize, h: f64) {
        let nd = self.lay.nd();
        let (w, zs, k) = (&self.coef.w, &self.ws.zs, &mut self.ws.k);
        for d in 0..nd {
            k[d] = (w[(i, 0)] * zs[0][d] + w[(i, 1)] * zs[1][d] + w[(i, 2)] * zs[2][d]) / h;
        }
    }

    /// ψ at the three stages for the current Z; false if the system returned non-finite values.
    fn stage_values<S: GglSystem + ?Sized>(&mut self, sys: &mut S, h: f64) -> bool {
        for i in 0..3 {
            self.stage_derivative(i, h);
            let ws = &mut self.ws;
            ws.p.set(&self.state.y, Some(&ws.zs[i]));
            ws.p.psi(
                sys,
                self.state.t + self.coef.c[i] * h,
                &ws.k,
                true,
                &mut ws.psi[i],
            );
            if !ws.psi[i].iter().all(|v| v.is_finite()) {
                return false;
            }
        }
        true
    }

    /// Solves the transformed linear systems for the corrections ΔZ (left in `psi`), returns
    /// their scaled norm.
    fn corrections(&mut self) -> f64 {
        let size = self.lay.size();
        let (ti, t) = (&self.coef.ti, &self.coef.t);
        let ws = &mut self.ws;
        for e in 0..size {
            let p = [ws.psi[0][e], ws.psi[1][e], ws.psi[2][e]];
            let tr = |row: usize| ti[(row, 0)] * p[0] + ti[(row, 1)] * p[1] + ti[(row, 2)] * p[2];
            ws.r1[e] = tr(0);
            ws.r2[e] = tr(1);
            ws.r2i[e] = tr(2);
        }
        let (ws, used) = (&mut self.ws, &mut self.state.matrices);
        self.iter.solve_real(used, &mut ws.r1);
        self.iter.solve_pair(used, &mut ws.r2, &mut ws.r2i);
        let mut sum = 0.0;
        for e in 0..size {
            let dw = [ws.r1[e], ws.r2[e], ws.r2i[e]];
            for i in 0..3 {
                let dz = t[(i, 0)] * dw[0] + t[(i, 1)] * dw[1] + t[(i, 2)] * dw[2];
                ws.psi[i][e] = dz;
                if e < ws.scal.len() {
                    sum += (dz / ws.scal[e]).powi(2);
                }
            }
        }
        (sum / (3 * ws.scal.len()).max(1) as f64).sqrt()
    }

    /// Simplified Newton iteration for the stage increments of a step h (RADAU5's stopping and
    /// divergence rules: stop when θ/(1-θ)·‖ΔZ‖ ≤ κ), started from the prediction (corrected
    /// for the inputs' jump where `evaluate_start` measured it).
    pub(super) fn newton<S: GglSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        h: f64,
        jump: bool,
    ) -> Newton {
        if !self.state.predictor.predict(&self.coef, h, &mut self.ws.zs) {
            self.ws.zs.iter_mut().for_each(|z| z.fill(0.0));
        } else if jump {
            self.add_input_jump(h);
        }
        let kappa = self.internal.newton_tol;
        let mut faccon = self.state.control.faccon.max(f64::EPSILON).powf(0.8);
        let (mut theta, mut thq_old, mut dyno_old) = (THETA_REUSE, 0.0, 0.0);
        for it in 1..=NEWTON_MAX_ITER {
            self.stats.newton_iterations += 1;
            if !self.stage_values(sys, h) {
                return Newton::Failed(NEWTON_FAIL_FACTOR);
            }
            let dyno = self.corrections();
            if !dyno.is_finite() {
                return Newton::Failed(NEWTON_FAIL_FACTOR);
            }
            if it > 1 {
                let thq = dyno / dyno_old;
                theta = if it == 2 { thq } else { (thq * thq_old).sqrt() };
                thq_old = thq;
                if theta >= THETA_DIVERGE {
                    return Newton::Failed(NEWTON_FAIL_FACTOR);
                }
                faccon = theta / (1.0 - theta);
                let left = NEWTON_MAX_ITER as i32 - 1 - it as i32;
                let dyth = faccon * dyno * theta.powi(left) / kappa;
                if dyth >= 1.0 {
                    let q = dyth.clamp(OVERSHOOT_MIN, OVERSHOOT_MAX);
                    return Newton::Failed(OVERSHOOT_SAFETY * q.powf(-1.0 / (4 + left) as f64));
                }
            }
            dyno_old = dyno.max(f64::EPSILON);
            let ws = &mut self.ws;
            for i in 0..3 {
                ws.zs[i] += &ws.psi[i];
            }
            if faccon * dyno <= kappa {
                self.state.control.faccon = faccon;
                return Newton::Converged {
                    iterations: it,
                    theta,
                };
            }
        }
        Newton::Failed(NEWTON_FAIL_FACTOR)
    }

    /// Scaled norm of E1⁻¹ (φ(y0) + B(q0) Σ d_i Z_i / h) (HW IV.8 eq. 8.20, written for the
    /// mass-matrix form; φ(y0), M(q0) from the step's start), refined once by ψ at y0 + err
    /// when it fails at a first step or after a rejection (`refine`; eq. 8.22).
    pub(super) fn error_estimate<S: GglSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        h: f64,
        refine: bool,
    ) -> f64 {
        let nd = self.lay.nd();
        let dd = self.coef.dd;
        let (ws, used) = (&mut self.ws, &mut self.state.matrices);
        for d in 0..nd {
            ws.k[d] = -(dd[0] * ws.zs[0][d] + dd[1] * ws.zs[1][d] + dd[2] * ws.zs[2][d]) / h;
        }
        ws.err.copy_from(&ws.start.phi);
        subtract_inertia(&ws.start.mass, &ws.k, &mut ws.err);
        self.iter.solve_real(used, &mut ws.err);
        let mut err = rms(&ws.err, &ws.scal);
        if err >= 1.0 && refine {
            ws.p.set(&self.state.y, Some(&ws.err));
            ws.p.psi(sys, self.state.t, &ws.k, true, &mut ws.r1);
            self.iter.solve_real(used, &mut ws.r1);
            err = rms(&ws.r1, &ws.scal);
        }
        if err.is_finite() {
            err.max(MIN_ERROR)
        } else {
            f64::INFINITY
        }
    }
}
