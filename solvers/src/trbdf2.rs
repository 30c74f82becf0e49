//! TR-BDF2 with step control for small stiff systems.
//!
//! The method (Bank et al. 1985; as an ESDIRK with embedded estimate: Hosea & Shampine,
//! "Analysis and implementation of TR-BDF2", Appl. Numer. Math. 20, 1996) is a trapezoidal
//! stage to `t + gamma h` followed by a BDF2 stage to `t + h`, `gamma = 2 - sqrt 2`. As a
//! Butcher tableau (`d = gamma/2`, `w = sqrt 2 / 4`):
//!
//! ```text
//!  0     | 0  0  0
//!  gamma | d  d  0
//!  1     | w  w  d
//! -------+---------
//!        | w  w  d          order 2, L-stable, stiffly accurate
//!        | (1-w)/3 (3w+1)/3 d/3   order 3 companion for the error estimate
//! ```
//!
//! Stage equations are solved by a simplified Newton iteration with one LU of `I - h d J`
//! (all implicit stages share the diagonal `d`). The Jacobian is evaluated once per call and
//! refreshed only when Newton fails. The error estimate is filtered by the same LU, twice:
//! once is Shampine's filter for stiff problems, but the order-3 companion is unbounded at
//! `h lambda -> -inf` (its stability function grows like `z`), so a once-filtered estimate
//! of a decaying stiff transient stays O(its amplitude) however small the true error is and
//! the step would collapse; the second application makes it vanish like `1/z` there and
//! changes it only by a factor `1 + O(h)` for non-stiff components.
//! Everything lives on the stack (fixed-size nalgebra types): no allocation.

use super::ode::StiffOde;
use crate::{SolverError, Stats};
use nalgebra::{Const, DimMin, SMatrix, SVector};
use std::f64::consts::SQRT_2;

/// Abscissa of the trapezoidal stage.
const GAMMA: f64 = 2.0 - SQRT_2;
/// Diagonal of the tableau.
const D: f64 = GAMMA / 2.0;
/// Weight of the first two stages.
const W: f64 = SQRT_2 / 4.0;
/// `b - b_hat`: weights of the local error estimate (order-2 minus order-3 solution).
const ERR: [f64; 3] = [W - (1.0 - W) / 3.0, W - (3.0 * W + 1.0) / 3.0, D - D / 3.0];
/// Newton stops when the scaled update is below this fraction of the error tolerance. The
/// quadratures use `g` at the stage values, so in stiff components Newton's residual,
/// amplified by `h lambda`, shows up as a quadrature/state mismatch: in the actuator's
/// isothermal test `pV/(mRT) - 1` reached 4e-4 with 1e-2 and 7e-5 with 1e-3.
const NEWTON_TOL: f64 = 1e-3;
/// At most this many Newton iterations per stage.
const NEWTON_MAX_ITER: usize = 8;
/// Newton is declared divergent when an update is not this much smaller than the last one.
const NEWTON_MAX_RATE: f64 = 0.9;
/// Step-size safety factor and bounds on the change per step.
const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 5.0;
/// Step reduction after a failed Newton iteration with a fresh Jacobian.
const NEWTON_FAIL_FACTOR: f64 = 0.25;
/// Smallest substep, as a fraction of the interval, before giving up.
const MIN_STEP_FRACTION: f64 = 1e-9;
/// Remainders of the interval below this fraction of a substep are absorbed into it.
const END_SLACK: f64 = 1e-9;
/// Substeps (accepted and rejected) one call may take before it gives up: bounds its work.
const MAX_SUBSTEPS: usize = 100_000;

/// Error tolerances: a state passes when its local error is below `atol[i] + rtol * |y[i]|`,
/// a quadrature when its local error is below `atol_q[i]` (`f64::INFINITY`: not controlled;
/// quadratures grow without bound, so a relative test makes no sense for them).
#[derive(Clone, Copy, Debug)]
pub struct Tolerances<const N: usize, const Q: usize> {
    pub rtol: f64,
    pub atol: SVector<f64, N>,
    pub atol_q: SVector<f64, Q>,
}

/// What one call of [`integrate`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StepReport {
    /// Its work: accepted and rejected substeps, right-hand sides, Jacobians.
    pub stats: Stats,
    /// Substep the controller proposes for the next call.
    pub next_step: f64,
}

/// The Jacobian and the LU of the iteration matrix `I - h d J`, valid for one `h`.
struct Iteration<const N: usize>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    jac: SMatrix<f64, N, N>,
    lu: nalgebra::linalg::LU<f64, Const<N>, Const<N>>,
    lu_step: f64,
    /// The Jacobian was evaluated at the start of the current substep.
    fresh: bool,
}

impl<const N: usize> Iteration<N>
where
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    fn new<S: StiffOde<N, Q>, const Q: usize>(sys: &S, t: f64, y: &SVector<f64, N>) -> Self {
        let mut jac = SMatrix::<f64, N, N>::zeros();
        sys.jacobian(t, y, &mut jac);
        Self {
            jac,
            lu: SMatrix::<f64, N, N>::identity().lu(),
            lu_step: f64::NAN,
            fresh: true,
        }
    }

    fn refresh<S: StiffOde<N, Q>, const Q: usize>(&mut self, sys: &S, t: f64, y: &SVector<f64, N>) {
        sys.jacobian(t, y, &mut self.jac);
        self.lu_step = f64::NAN;
        self.fresh = true;
    }

    /// Factorizes `I - h d J` unless it is already factorized for this `h`.
    fn prepare(&mut self, h: f64) -> Result<(), Failure> {
        if self.lu_step != h {
            self.lu = (SMatrix::<f64, N, N>::identity() - self.jac * (h * D)).lu();
            self.lu_step = h;
        }
        if self.lu.is_invertible() {
            Ok(())
        } else {
            Err(Failure::Newton)
        }
    }

    fn solve(&self, r: &SVector<f64, N>) -> Result<SVector<f64, N>, Failure> {
        self.lu.solve(r).ok_or(Failure::Newton)
    }
}

/// Why a substep attempt failed.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Failure {
    /// Newton did not converge or left the model's domain.
    Newton,
}

/// A stage value with its derivative and quadrature integrand.
struct Stage<const N: usize, const Q: usize> {
    y: SVector<f64, N>,
    f: SVector<f64, N>,
    g: SVector<f64, Q>,
}

/// A completed substep attempt.
struct Trial<const N: usize, const Q: usize> {
    end: Stage<N, Q>,
    dq: SVector<f64, Q>,
    error: f64,
}

/// Error weights `atol + rtol * max(|a|, |b|)`.
fn weights<const N: usize, const Q: usize>(
    tol: &Tolerances<N, Q>,
    a: &SVector<f64, N>,
    b: &SVector<f64, N>,
) -> SVector<f64, N> {
    SVector::<f64, N>::from_fn(|i, _| tol.atol[i] + tol.rtol * a[i].abs().max(b[i].abs()))
}

/// Root-mean-square of `v ./ w`.
fn scaled_norm<const N: usize>(v: &SVector<f64, N>, w: &SVector<f64, N>) -> f64 {
    (v.component_div(w).norm_squared() / N as f64).sqrt()
}

/// Solves `Y = base + h d f(t, Y)` by simplified Newton from `guess`.
#[allow(clippy::too_many_arguments)]
fn solve_stage<S, const N: usize, const Q: usize>(
    sys: &S,
    it: &Iteration<N>,
    tol: &Tolerances<N, Q>,
    t: f64,
    h: f64,
    base: &SVector<f64, N>,
    guess: SVector<f64, N>,
    rep: &mut StepReport,
) -> Result<Stage<N, Q>, Failure>
where
    S: StiffOde<N, Q>,
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let mut stage = Stage {
        y: guess,
        f: SVector::zeros(),
        g: SVector::zeros(),
    };
    let mut last = f64::INFINITY;
    for _ in 0..NEWTON_MAX_ITER {
        if !sys.admissible(&stage.y) {
            return Err(Failure::Newton);
        }
        sys.rhs(t, &stage.y, &mut stage.f, &mut stage.g);
        rep.stats.rhs_evaluations += 1;
        let dy = it.solve(&(base + stage.f * (h * D) - stage.y))?;
        let w = weights(tol, &stage.y, &stage.y);
        stage.y += dy;
        let size = scaled_norm(&dy, &w);
        if !size.is_finite() || size > NEWTON_MAX_RATE * last {
            return Err(Failure::Newton);
        }
        if size <= NEWTON_TOL {
            if !sys.admissible(&stage.y) {
                return Err(Failure::Newton);
            }
            sys.rhs(t, &stage.y, &mut stage.f, &mut stage.g);
            rep.stats.rhs_evaluations += 1;
            return Ok(stage);
        }
        last = size;
    }
    Err(Failure::Newton)
}

/// One TR-BDF2 substep from `(t, start)` of size `h`; `start.f`, `start.g` are at `start.y`.
fn attempt<S, const N: usize, const Q: usize>(
    sys: &S,
    it: &mut Iteration<N>,
    tol: &Tolerances<N, Q>,
    t: f64,
    h: f64,
    start: &Stage<N, Q>,
    rep: &mut StepReport,
) -> Result<Trial<N, Q>, Failure>
where
    S: StiffOde<N, Q>,
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    it.prepare(h)?;
    let hd = h * D;
    let base2 = start.y + start.f * hd;
    let guess2 = base2 + start.f * hd;
    let s2 = solve_stage(sys, it, tol, t + GAMMA * h, h, &base2, guess2, rep)?;
    // Implicit stage derivative: exact for the stage equation, so no stiff amplification of
    // the Newton residual.
    let k2 = (s2.y - base2) / hd;
    let base3 = start.y + (start.f + k2) * (h * W);
    let guess3 = base3 + k2 * hd;
    let s3 = solve_stage(sys, it, tol, t + h, h, &base3, guess3, rep)?;
    let k3 = (s3.y - base3) / hd;
    let raw = (start.f * ERR[0] + k2 * ERR[1] + k3 * ERR[2]) * h;
    let filtered = it.solve(&it.solve(&raw)?)?;
    let dq = (start.g * W + s2.g * W + s3.g * D) * h;
    let dq_err = (start.g * ERR[0] + s2.g * ERR[1] + s3.g * ERR[2]) * h;
    let error = scaled_norm(&filtered, &weights(tol, &start.y, &s3.y))
        .max(scaled_norm(&dq_err, &tol.atol_q));
    Ok(Trial { end: s3, dq, error })
}

/// Step-size factor from a scaled error (local error is O(h^3)).
fn step_factor(error: f64) -> f64 {
    if error <= 0.0 {
        MAX_FACTOR
    } else {
        (SAFETY * error.powf(-1.0 / 3.0)).clamp(MIN_FACTOR, MAX_FACTOR)
    }
}

/// Shortens `h` so that the substeps end exactly at `t1` without a sliver at the end.
fn fit_to_end(t: f64, t1: f64, h: f64) -> f64 {
    let rest = t1 - t;
    if h >= rest * (1.0 - END_SLACK) {
        rest
    } else if h > 0.5 * rest {
        0.5 * rest
    } else {
        h
    }
}

/// Integrates `sys` from `t0` to `t1`, updating the states `y` and quadratures `q` in place.
///
/// `first_step` is the first substep to try (e.g. the `next_step` of the previous call);
/// it is capped at `t1 - t0`, so a quiet interval takes one substep. Fails with a message
/// when the substep falls below `1e-9 (t1 - t0)`.
pub fn integrate<S, const N: usize, const Q: usize>(
    sys: &S,
    tol: &Tolerances<N, Q>,
    t0: f64,
    t1: f64,
    y: &mut SVector<f64, N>,
    q: &mut SVector<f64, Q>,
    first_step: f64,
) -> Result<StepReport, SolverError>
where
    S: StiffOde<N, Q>,
    Const<N>: DimMin<Const<N>, Output = Const<N>>,
{
    let span = t1 - t0;
    if !(span > 0.0 && span.is_finite()) {
        return Err(SolverError::Invalid(format!(
            "integrate: interval [{t0}, {t1}] is empty or not finite"
        )));
    }
    if !sys.admissible(y) {
        return Err(SolverError::Invalid(
            "integrate: initial state outside the model's domain".to_string(),
        ));
    }
    let mut rep = StepReport::default();
    let mut start = Stage {
        y: *y,
        f: SVector::zeros(),
        g: SVector::zeros(),
    };
    sys.rhs(t0, &start.y, &mut start.f, &mut start.g);
    rep.stats.rhs_evaluations += 1;
    let mut it = Iteration::new(sys, t0, &start.y);
    rep.stats.jacobian_evaluations += 1;
    let mut t = t0;
    let mut h = if first_step > 0.0 {
        first_step.min(span)
    } else {
        span
    };
    while t < t1 {
        let hs = fit_to_end(t, t1, h);
        if t + hs <= t {
            return Err(SolverError::StepTooSmall { t, h: hs });
        }
        if rep.stats.steps + rep.stats.rejected_steps >= MAX_SUBSTEPS as u64 {
            return Err(SolverError::StepLimit {
                t,
                steps: MAX_SUBSTEPS,
            });
        }
        match attempt(sys, &mut it, tol, t, hs, &start, &mut rep) {
            Ok(trial) if trial.error <= 1.0 => {
                t = if hs == t1 - t { t1 } else { t + hs };
                *q += trial.dq;
                start = trial.end;
                it.fresh = false;
                rep.stats.steps += 1;
                h = hs * step_factor(trial.error);
            }
            Ok(trial) => {
                rep.stats.rejected_steps += 1;
                h = hs * step_factor(trial.error).min(1.0);
            }
            Err(Failure::Newton) if !it.fresh => {
                rep.stats.rejected_steps += 1;
                rep.stats.newton_failures += 1;
                it.refresh(sys, t, &start.y);
                rep.stats.jacobian_evaluations += 1;
                h = hs;
            }
            Err(Failure::Newton) => {
                rep.stats.rejected_steps += 1;
                rep.stats.newton_failures += 1;
                h = hs * NEWTON_FAIL_FACTOR;
            }
        }
        if h < MIN_STEP_FRACTION * span {
            return Err(SolverError::StepTooSmall { t, h });
        }
    }
    *y = start.y;
    // Finite even after a span near the largest double (the state must stay serializable).
    rep.next_step = h.min(f64::MAX);
    Ok(rep)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Prothero-Robinson: y' = lambda (y - phi(t)) + phi'(t), exact y = phi = sin t.
    /// The quadrature integrates cos t, whose exact integral is sin t again.
    struct ProtheroRobinson {
        lambda: f64,
    }

    impl StiffOde<1, 1> for ProtheroRobinson {
        fn rhs(
            &self,
            t: f64,
            y: &SVector<f64, 1>,
            dy: &mut SVector<f64, 1>,
            dq: &mut SVector<f64, 1>,
        ) {
            dy[0] = self.lambda * (y[0] - t.sin()) + t.cos();
            dq[0] = t.cos();
        }
    }

    /// Linear 2-state exchange y0' = k (y1 - y0), y1' = k (y0 - y1), quadratures y0 and y1:
    /// the sum y0 + y1 is invariant and the quadratures' sum grows exactly as (y0 + y1) t.
    struct Exchange {
        k: f64,
    }

    impl StiffOde<2, 2> for Exchange {
        fn rhs(
            &self,
            _t: f64,
            y: &SVector<f64, 2>,
            dy: &mut SVector<f64, 2>,
            dq: &mut SVector<f64, 2>,
        ) {
            dy[0] = self.k * (y[1] - y[0]);
            dy[1] = -dy[0];
            *dq = *y;
        }
    }

    fn tol1(rtol: f64) -> Tolerances<1, 1> {
        Tolerances {
            rtol,
            atol: SVector::<f64, 1>::repeat(rtol),
            atol_q: SVector::<f64, 1>::repeat(rtol),
        }
    }

    /// Two states to 1e-6, their quadratures not controlled.
    fn tol2() -> Tolerances<2, 2> {
        Tolerances {
            rtol: 1e-6,
            atol: SVector::<f64, 2>::repeat(1e-6),
            atol_q: SVector::<f64, 2>::repeat(f64::INFINITY),
        }
    }

    #[test]
    fn tableau_order_conditions() {
        let c = [0.0, GAMMA, 1.0];
        let b = [W, W, D];
        let a = [[0.0, 0.0, 0.0], [D, D, 0.0], [W, W, D]];
        let bh: Vec<f64> = (0..3).map(|i| b[i] - ERR[i]).collect();
        for (i, row) in a.iter().enumerate() {
            assert_relative_eq!(row.iter().sum::<f64>(), c[i], epsilon = 1e-15);
        }
        let ac: Vec<f64> = a
            .iter()
            .map(|r| r.iter().zip(c).map(|(x, y)| x * y).sum())
            .collect();
        for w in [&b[..], &bh[..]] {
            assert_relative_eq!(w.iter().sum::<f64>(), 1.0, epsilon = 1e-15);
            assert_relative_eq!(
                (0..3).map(|i| w[i] * c[i]).sum::<f64>(),
                0.5,
                epsilon = 1e-15
            );
        }
        assert_relative_eq!(
            (0..3).map(|i| bh[i] * c[i] * c[i]).sum::<f64>(),
            1.0 / 3.0,
            epsilon = 1e-15
        );
        assert_relative_eq!(
            (0..3).map(|i| bh[i] * ac[i]).sum::<f64>(),
            1.0 / 6.0,
            epsilon = 1e-15
        );
    }

    /// L-stability: a start far off the smooth solution with lambda h = -1e11 is damped out,
    /// not carried along (the trapezoidal rule alone would keep it with factor -1).
    #[test]
    fn l_stable_on_very_stiff_decay() {
        let sys = ProtheroRobinson { lambda: -1e12 };
        let mut y = SVector::<f64, 1>::new(1.0); // far off the smooth solution sin(0) = 0
        let mut q = SVector::<f64, 1>::zeros();
        let rep = integrate(&sys, &tol1(1e-6), 0.0, 0.1, &mut y, &mut q, 0.1).unwrap();
        assert!(y[0].is_finite());
        assert!(
            (y[0] - 0.1f64.sin()).abs() < 1e-6,
            "y = {}, report {rep:?}",
            y[0]
        );
    }

    /// Fixed steps (tolerance huge) on Prothero-Robinson: the global error falls as h^2.
    #[test]
    fn second_order_convergence() {
        let sys = ProtheroRobinson { lambda: -1.0 };
        let loose = Tolerances {
            rtol: 1e9,
            atol: SVector::<f64, 1>::repeat(1e9),
            atol_q: SVector::<f64, 1>::repeat(f64::INFINITY),
        };
        let err = |n: usize| {
            let mut y = SVector::<f64, 1>::zeros();
            let mut q = SVector::<f64, 1>::zeros();
            let h = 1.0 / n as f64;
            for k in 0..n {
                let t = k as f64 * h;
                integrate(&sys, &loose, t, t + h, &mut y, &mut q, h).unwrap();
            }
            ((y[0] - 1f64.sin()).abs(), (q[0] - 1f64.sin()).abs())
        };
        let (e1, q1) = err(20);
        let (e2, q2) = err(40);
        assert_relative_eq!((e1 / e2).log2(), 2.0, epsilon = 0.1);
        assert_relative_eq!((q1 / q2).log2(), 2.0, epsilon = 0.1);
    }

    #[test]
    fn adaptive_meets_tolerance() {
        let sys = ProtheroRobinson { lambda: -1e4 };
        let mut y = SVector::<f64, 1>::zeros();
        let mut q = SVector::<f64, 1>::zeros();
        let rep = integrate(&sys, &tol1(1e-8), 0.0, 2.0, &mut y, &mut q, 2.0).unwrap();
        assert!(
            (y[0] - 2f64.sin()).abs() < 1e-6,
            "err {}",
            y[0] - 2f64.sin()
        );
        // The quadrature's global error is the sum of its controlled local errors.
        let bound = rep.stats.steps as f64 * 1e-8;
        assert!(
            (q[0] - 2f64.sin()).abs() < bound,
            "quadrature err {} {rep:?}",
            q[0] - 2f64.sin()
        );
        assert!(rep.stats.steps > 1 && rep.next_step > 0.0);
    }

    #[test]
    fn linear_invariant_kept_to_round_off() {
        let sys = Exchange { k: 1e6 };
        let mut y = SVector::<f64, 2>::new(3.0, 1.0);
        let mut q = SVector::<f64, 2>::zeros();
        let tol = tol2();
        integrate(&sys, &tol, 0.0, 1e-3, &mut y, &mut q, 1e-3).unwrap();
        assert_relative_eq!(y[0] + y[1], 4.0, epsilon = 1e-14);
        assert_relative_eq!(q[0] + q[1], 4.0 * 1e-3, epsilon = 1e-16);
        assert_relative_eq!(y[0], 2.0, epsilon = 1e-6);
    }

    #[test]
    fn empty_interval_is_an_error() {
        let sys = Exchange { k: 1.0 };
        let mut y = SVector::<f64, 2>::zeros();
        let mut q = SVector::<f64, 2>::zeros();
        let tol = tol2();
        assert!(integrate(&sys, &tol, 1.0, 1.0, &mut y, &mut q, 0.1).is_err());
    }

    /// A quiet span of the largest double (two states at 0 that exchange nothing) is one exact
    /// substep, after which the step control would propose 5 times that: the proposal stays the
    /// largest double (callers keep it in their FMU state, which holds finite numbers only).
    #[test]
    fn the_proposal_after_a_span_near_the_largest_double_is_finite() {
        let mut y = SVector::<f64, 2>::zeros();
        let mut q = SVector::<f64, 2>::zeros();
        let tol = tol2();
        let quiet = Exchange { k: 0.0 };
        let rep = integrate(&quiet, &tol, 0.0, f64::MAX, &mut y, &mut q, 0.0).unwrap();
        assert_eq!(
            (y, q, rep.stats.steps),
            (SVector::zeros(), SVector::zeros(), 1)
        );
        assert_eq!(rep.next_step, f64::MAX);
    }

    /// A system that no stage can be admitted for: every substep is rejected.
    struct Inadmissible;

    impl StiffOde<1, 1> for Inadmissible {
        fn rhs(
            &self,
            _: f64,
            _: &SVector<f64, 1>,
            dy: &mut SVector<f64, 1>,
            dq: &mut SVector<f64, 1>,
        ) {
            dy[0] = 1.0;
            dq[0] = 0.0;
        }
        fn admissible(&self, y: &SVector<f64, 1>) -> bool {
            y[0] == 0.0
        }
    }

    /// Over a subnormal interval the relative floor on the substep underflows to 0; the
    /// rejected substeps then shrink to nothing, which ends in an error instead of a spin.
    #[test]
    fn substeps_that_no_longer_advance_time_are_an_error() {
        let mut y = SVector::<f64, 1>::zeros();
        let mut q = SVector::<f64, 1>::zeros();
        let e =
            integrate(&Inadmissible, &tol1(1e-6), 0.0, 5e-324, &mut y, &mut q, 0.0).unwrap_err();
        assert!(matches!(e, SolverError::StepTooSmall { .. }), "{e}");
        let e = integrate(&Inadmissible, &tol1(1e-6), 1.0, 2.0, &mut y, &mut q, 0.0).unwrap_err();
        assert!(matches!(e, SolverError::StepTooSmall { .. }), "{e}");
    }
}
