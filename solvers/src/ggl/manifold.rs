//! The constraint manifold: projection of (q, z) onto f(q) = 0, F(q) z = 0, and the
//! consistent accelerations and multipliers from the KKT system. Both run once per call of
//! `advance_to`, not per internal step.
//!
//! The Newton iteration leaves f(q) at the size of its stopping tolerance (about 1e-9 here);
//! the projection along M⁻¹Fᵀ, the direction in which λ2 acts in paper eq. 22, takes it to
//! round-off at the cost of a few constraint evaluations (with the factors of the last call's
//! projection where they still serve, else with fresh ones). Projecting a convergent method's
//! solution onto the manifold keeps its order (Hairer, Lubich & Wanner, *Geometric Numerical
//! Integration*, sect. IV.4; Ascher & Petzold, *Computer Methods for ODEs and DAEs*, sect. 10.3).
//!
//! λ1 and ż come from [M Fᵀ; F 0] [ż; λ1] = [h; -(∂(F z)/∂q) z] at the projected state
//! (the index-1 form, paper eqs. 20 and 21 differentiated twice): they are then as accurate as
//! q and z, while the Radau stage value of a multiplier is only of order 3 for index 2.

use super::jacobian::Age;
use super::solver::GglSolver;
use super::system::GglSystem;
use super::work::ManifoldWork;
use crate::SolverError;
use nalgebra::{DMatrix, DVector};

/// Gauss-Newton corrections of the position: the first takes the Newton residual of ~1e-9
/// to ~1e-18 already; the second covers the looser residuals allowed at initialization.
const POSITION_SWEEPS: usize = 2;
/// Sweeps with the last call's factors before fresh ones are made.
const STALE_SWEEPS: usize = 5;
/// |f| counted as round-off, in units of ε max(1, ‖q‖∞) (the constraint's scale is q's).
const ROUND_OFF_ULPS: f64 = 8.0;
/// Central-difference step for the curvature term, relative to ‖q‖ (ε^(1/3) balances the
/// O(s²) truncation against the O(ε/s) cancellation).
const CURVATURE_RELATIVE_STEP: f64 = 6.0554544523933395e-6;
/// Magnitude below which the curvature step stops scaling with ‖q‖ (coordinate units).
const CURVATURE_MIN_MAGNITUDE: f64 = 1.0;

/// Factors M and S = F M⁻¹ Fᵀ, with Y = M⁻¹ Fᵀ.
fn factor_schur(
    w: &mut ManifoldWork,
    mass: &DMatrix<f64>,
    fq: &DMatrix<f64>,
) -> Result<(), SolverError> {
    w.lu_m.a.copy_from(mass);
    w.lu_m.factor("mass matrix")?;
    for i in 0..fq.nrows() {
        for j in 0..fq.ncols() {
            w.vn[j] = fq[(i, j)];
        }
        w.lu_m.solve(&mut w.vn);
        w.y.set_column(i, &w.vn);
    }
    w.lu_s.a.gemm(1.0, fq, &w.y, 0.0);
    w.lu_s
        .factor("constraint Schur complement F M⁻¹ Fᵀ (redundant constraints?)")
}

/// The constrained response to g (in `acc` on entry) with the factors in `w`:
/// S μ = F M⁻¹ g, a = M⁻¹(g − Fᵀμ) into `acc`, μ into `mult`.
pub(super) fn respond(w: &mut ManifoldWork, acc: &mut DVector<f64>, mult: &mut DVector<f64>) {
    // F M⁻¹ g = Yᵀ g: M is symmetric.
    mult.gemv_tr(1.0, &w.y, acc, 0.0);
    w.lu_m.solve(acc);
    w.lu_s.solve(mult);
    acc.gemv(-1.0, &w.y, mult, 1.0);
}

/// x -= Y S⁻¹ r, with r in `w.vm` (overwritten by S⁻¹ r).
fn correct(w: &mut ManifoldWork, x: &mut DVector<f64>) {
    w.lu_s.solve(&mut w.vm);
    x.gemv(-1.0, &w.y, &w.vm, 1.0);
}

impl GglSolver {
    /// Rejects an initial state too far from the manifold to be projected reliably.
    pub(super) fn check_consistent<S: GglSystem + ?Sized>(
        &mut self,
        sys: &mut S,
    ) -> Result<(), SolverError> {
        let (p, y) = (&mut self.ws.p, &self.state.y);
        sys.constraint(&y.q, &mut p.f);
        sys.constraint_jacobian(&y.q, &mut p.fq);
        let pos = p.f.amax();
        let w = &mut self.ws.man;
        w.vm.gemv(1.0, &p.fq, &y.z, 0.0);
        let vel = w.vm.amax();
        if !(pos <= self.tol.atol && vel <= self.tol.atol) {
            return Err(SolverError::Failed(format!(
                "initial state is not consistent: |f(q0)| = {pos:e}, |F z0| = {vel:e} (need ≤ atol = {:e})",
                self.tol.atol
            )));
        }
        Ok(())
    }

    /// Projects (q, z) onto the manifold, then computes ż and λ1.
    pub(super) fn settle<S: GglSystem + ?Sized>(&mut self, sys: &mut S) -> Result<(), SolverError> {
        if !self.project_with_last_factors(sys) {
            self.factor_at_q(sys)?;
            let (w, s) = (&mut self.ws.man, &mut self.state.y);
            for _ in 0..POSITION_SWEEPS {
                sys.constraint(&s.q, &mut w.vm);
                correct(w, &mut s.q);
            }
        }
        self.factor_at_q(sys)?;
        let (p, w, s) = (&mut self.ws.p, &mut self.ws.man, &mut self.state.y);
        w.vm.gemv(1.0, &p.fq, &s.z, 0.0);
        correct(w, &mut s.z);
        self.kkt(sys)
    }

    /// The position projection with the factors of the last projection, made one call ago: a
    /// sweep then shrinks f by about the relative change of M⁻¹Fᵀ since (1e-3 over a 1 ms call)
    /// instead of to round-off at once, so a few sweeps replace one evaluation and factorization
    /// of M. True when f reached round-off; false (no factors yet, f growing, or too many
    /// sweeps) leaves q nearer the manifold for a projection with fresh factors.
    fn project_with_last_factors<S: GglSystem + ?Sized>(&mut self, sys: &mut S) -> bool {
        let (w, s) = (&mut self.ws.man, &mut self.state.y);
        if w.age == Age::Stale {
            return false;
        }
        let round_off = ROUND_OFF_ULPS * f64::EPSILON * s.q.amax().max(1.0);
        let mut last = f64::INFINITY;
        for _ in 0..STALE_SWEEPS {
            sys.constraint(&s.q, &mut w.vm);
            let size = w.vm.amax();
            if size <= round_off {
                return true;
            }
            if size.is_nan() || size >= last {
                return false;
            }
            last = size;
            correct(w, &mut s.q);
        }
        false
    }

    /// ż and λ1 at the current state.
    pub(super) fn accelerations<S: GglSystem + ?Sized>(
        &mut self,
        sys: &mut S,
    ) -> Result<(), SolverError> {
        self.factor_at_q(sys)?;
        self.kkt(sys)
    }

    /// M(q), F(q) into the point scratch, and the Schur factors made from them.
    pub(super) fn factor_at_q<S: GglSystem + ?Sized>(
        &mut self,
        sys: &mut S,
    ) -> Result<(), SolverError> {
        let (p, w, s) = (&mut self.ws.p, &mut self.ws.man, &self.state.y);
        w.age = Age::Stale;
        sys.mass_matrix(&s.q, &mut p.mass);
        sys.constraint_jacobian(&s.q, &mut p.fq);
        factor_schur(w, &p.mass, &p.fq)?;
        w.age = Age::Current;
        Ok(())
    }

    /// The constrained response to a generalized force g at the current state: a = M⁻¹(g − Fᵀμ)
    /// with F a = 0, i.e. S μ = F M⁻¹ g (the KKT system of `kkt` with g for h and no curvature
    /// term). Reuses the factors of the last projection, so a caller that splits ż into parts
    /// (per unit of an input force) pays two triangular solves instead of a new KKT system.
    pub fn constrained_response<S: GglSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        g: &DVector<f64>,
        acc: &mut DVector<f64>,
        mult: &mut DVector<f64>,
    ) -> Result<(), SolverError> {
        let (n, m) = (self.lay.n, self.lay.m);
        if g.len() != n || acc.len() != n || mult.len() != m {
            return Err(SolverError::Invalid(format!(
                "constrained response: g, acc, mult have {}, {}, {} entries, the system {n}, {n}, {m}",
                g.len(),
                acc.len(),
                mult.len()
            )));
        }
        if self.ws.man.age != Age::Current {
            self.factor_at_q(sys)?;
        }
        acc.copy_from(g);
        respond(&mut self.ws.man, acc, mult);
        if acc.iter().chain(mult.iter()).all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(SolverError::Failed(format!(
                "constrained response is not finite at t = {}",
                self.state.t
            )))
        }
    }

    /// The KKT system by its Schur complement, with M and F factored at the current q:
    /// S λ1 = F M⁻¹ h + (∂(F z)/∂q) z, ż = M⁻¹ (h - Fᵀ λ1).
    fn kkt<S: GglSystem + ?Sized>(&mut self, sys: &mut S) -> Result<(), SolverError> {
        let (p, w, state) = (&mut self.ws.p, &mut self.ws.man, &mut self.state);
        let s = &mut state.y;
        curvature(sys, &s.q, &s.z, w);
        sys.forces(state.t, &s.q, &s.z, &mut p.h);
        state.reference.hold(&p.h);
        w.vn.copy_from(&p.h);
        w.lu_m.solve(&mut w.vn);
        w.vm.gemv(1.0, &p.fq, &w.vn, 1.0);
        w.lu_s.solve(&mut w.vm);
        s.lambda1.copy_from(&w.vm);
        let zdot = &mut state.zdot;
        zdot.copy_from(&w.vn);
        zdot.gemv(-1.0, &w.y, &w.vm, 1.0);
        if zdot.iter().chain(s.lambda1.iter()).all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(SolverError::Failed(format!(
                "accelerations are not finite at t = {}",
                state.t
            )))
        }
    }
}

/// (∂(F(q) z)/∂q) z into `w.vm`: analytic if the system has it, else a central difference of
/// F along z.
fn curvature<S: GglSystem + ?Sized>(
    sys: &mut S,
    q: &DVector<f64>,
    z: &DVector<f64>,
    w: &mut ManifoldWork,
) {
    if sys.constraint_curvature(q, z, &mut w.vm) {
        return;
    }
    let zmax = z.amax();
    if zmax == 0.0 {
        w.vm.fill(0.0);
        return;
    }
    let s = CURVATURE_RELATIVE_STEP * q.amax().max(CURVATURE_MIN_MAGNITUDE) / zmax;
    w.qs.copy_from(q);
    w.qs.axpy(s, z, 1.0);
    sys.constraint_jacobian(&w.qs, &mut w.fq2);
    w.vm.gemv(1.0, &w.fq2, z, 0.0);
    w.qs.axpy(-2.0 * s, z, 1.0);
    sys.constraint_jacobian(&w.qs, &mut w.fq2);
    w.vm.gemv(-1.0, &w.fq2, z, 1.0);
    w.vm /= 2.0 * s;
}
