//! The start point y0 of a step, evaluated once per step (not once per attempt): φ(t, y0) and
//! M(q0) serve the error estimate of every attempt.
//!
//! At the first step of a call they also correct the Newton starting guess for inputs the
//! caller changed since the last call. The collocation polynomial that predicts the stage
//! values was made under the old inputs; a jump of the applied forces by Δh changes the
//! accelerations at once by the constrained response Δż = M⁻¹(Δh - Fᵀ Δλ1), F Δż = 0 (the
//! KKT system of `manifold` with Δh for h), which the extrapolation cannot know. Left in, it
//! costs the first step of every call about two extra Newton iterations; added to the
//! prediction as Δq = τ²/2 Δż, Δz = τ Δż, Δλ1 (τ = c_i h), it costs two triangular solves
//! with the factors `settle` left behind.

use super::jacobian::Age;
use super::manifold::respond;
use super::solver::GglSolver;
use super::system::GglSystem;
use crate::SolverError;

impl GglSolver {
    /// φ(t, y0), M(q0), and the response to changed inputs while the state is the settled one;
    /// true when that response was measured (and is finite).
    pub(super) fn evaluate_start<S: GglSystem + ?Sized>(
        &mut self,
        sys: &mut S,
    ) -> Result<bool, SolverError> {
        let settled = self.state.reference.forces().is_some();
        if settled && self.ws.man.age != Age::Current {
            // After a restore: the factors are scratch, the same ones are made again.
            self.factor_at_q(sys)?;
        }
        let ws = &mut self.ws;
        let st = &mut ws.start;
        ws.p.set(&self.state.y, None);
        ws.p.phi(sys, self.state.t, true, &mut st.phi);
        st.mass.copy_from(&ws.p.mass);
        let Some(reference) = self.state.reference.forces() else {
            return Ok(false);
        };
        st.dzdot.copy_from(&ws.p.h);
        st.dzdot -= reference;
        respond(&mut ws.man, &mut st.dzdot, &mut st.dlambda1);
        Ok(st
            .dzdot
            .iter()
            .chain(st.dlambda1.iter())
            .all(|v| v.is_finite()))
    }

    /// Adds the response to the inputs' jump to the predicted stage increments of a step h.
    pub(super) fn add_input_jump(&mut self, h: f64) {
        let (n, m) = (self.lay.n, self.lay.m);
        let st = &self.ws.start;
        for (zi, ci) in self.ws.zs.iter_mut().zip(self.coef.c) {
            let tau = ci * h;
            for j in 0..n {
                zi[j] += 0.5 * tau * tau * st.dzdot[j];
                zi[n + j] += tau * st.dzdot[j];
            }
            for j in 0..m {
                zi[2 * n + j] += st.dlambda1[j];
            }
        }
    }
}
