//! The piston's path over a step as the load's admittance predicts it.
//!
//! With `piston.effectiveMass` m and `piston.freeAcceleration` a connected, the load moves
//! under a rod force F held over the step as `X(s) = X0 + V0 s + (a + F/m) s²/2`. The step
//! integrates the pressures (eqs. 29-36) along that path and reports, at its end, the rod
//! force of eq. 46 with the implicit friction. Choosing F so that the force reported equals
//! the force that moved the piston makes the pneumatic spring (the `n p A²/V` of every
//! volume against m) implicit in the coupling: held over the step by a Gauss-Seidel master,
//! the force is the one at the step's end of the path it produces, which is stable at any
//! step, where a path at constant velocity is stable only for steps below √2/ω of that spring.
//!
//! The implicit path costs accuracy where it is not needed: against an elastic load the
//! instantaneous mass m is far lighter than the inertia the piston meets over a long step, and
//! a wrong path's pressures persist. So the path's acceleration is weighted by
//! `w = 1 - W/(ω h)²`, at least 0, with ω² = K/m and K the pneumatic stiffness `Σ n p A²/V`.
//! For a spring K on a point mass m under a Gauss-Seidel master, holding the force reported
//! at the step's end, the step's map has spectral radius at most 1 iff `w >= 1 - 2/(ω h)²`
//! (at `ω h <= √2` the constant-velocity path, `w = 0`, is stable); [`PATH_WEIGHT`] below 2
//! keeps a margin (radius 0.43 at `ω h = 1.5`, 0.33 at 2, 0.92 at 5, 0.98 at 10).
//!
//! The point mass misses what the elastic load does over the step; the velocity the master
//! gives at the next step shows by how much. Half of that miss, [`MODEL_CORRECTION`], is added
//! to the next path's acceleration (all of it overshoots: measured, the higher-supply scenario
//! then diverges at 20 ms; half keeps every Gauss-Seidel run of the three scenarios going and
//! takes the paper's 10 ms from 1.77 % to 1.26 % of the swing).
//!
//! The reported force falls as F grows (more push, more extension, less cap pressure), so
//! the residual `G(F) - F` falls strictly and the fixed-point iterate `G(F0)` brackets the
//! root with `F0`; regula falsi (Illinois) closes the bracket.

use super::{Actuator, Inputs, Path};
use crate::error::Error;

/// Rod-force resolution of the path's fixed point, N (the pressure integration's own
/// tolerance, 1e-6 of a few bar on a few cm², is about this).
const FORCE_TOL: f64 = 1e-3;
/// W of the path's weight `1 - W/(ω h)²` (stability needs W <= 2).
pub const PATH_WEIGHT: f64 = 1.5;
/// Share of the last step's model error added to the path's acceleration (see the module).
pub const MODEL_CORRECTION: f64 = 0.5;
/// Evaluations of the path's fixed point at most (each integrates the step once).
const MAX_EVALUATIONS: usize = 12;

impl Actuator {
    /// [`Actuator::step`] for a connected load: the piston follows the path that the rod force
    /// reported at the step's end produces against `effective_mass` and `free_acceleration`,
    /// its end kept within the stroke (where the load's end stops hold it).
    pub(super) fn step_predicted(&mut self, inputs: &Inputs, h: f64) -> Result<(), Error> {
        let weight = self.path_weight(inputs, h);
        let correction = self.model_error(inputs);
        // The point mass's acceleration under the force taken, for the next step's correction.
        let model = |s: &mut Actuator, f: f64| {
            if let Some(p) = &mut s.path {
                p.model_acceleration =
                    Some(inputs.piston.free_acceleration + f / inputs.piston.effective_mass);
            }
        };
        if weight == 0.0 {
            let force = self.rod_force(inputs);
            self.advance(inputs, 0.0, force, h)?;
            model(self, force);
            return Ok(());
        }
        let trial = |force: f64| -> Result<(Actuator, f64), Error> {
            let mut next = self.clone();
            let load = force + inputs.piston.effective_mass * correction;
            let acceleration = self.path_acceleration(inputs, weight, load, h);
            next.advance(inputs, acceleration, force, h)?;
            let reported = next.rod_force(inputs);
            model(&mut next, force);
            Ok((next, reported))
        };
        let f0 = self.rod_force(inputs);
        *self = fixed_point(f0, trial)?;
        Ok(())
    }

    /// [`MODEL_CORRECTION`] times what the point mass missed over the last step: the piston's
    /// mean acceleration then (its velocity change over the step) less the model's
    /// `a_free + F/m` with the force taken; 0 after an unconnected step.
    fn model_error(&self, inputs: &Inputs) -> f64 {
        match self.path {
            Some(Path {
                velocity,
                model_acceleration: Some(a),
                ..
            }) => MODEL_CORRECTION * ((inputs.piston.velocity - velocity) / self.last_step - a),
            _ => 0.0,
        }
    }

    /// `w = 1 - W/(ω h)²`, at least 0, with ω² the pneumatic stiffness over the load's mass.
    fn path_weight(&self, inputs: &Inputs, h: f64) -> f64 {
        let wh2 =
            self.pneumatic_stiffness(inputs.piston.position) / inputs.piston.effective_mass * h * h;
        (1.0 - PATH_WEIGHT / wh2).max(0.0)
    }

    /// The pneumatic spring at the piston at `position`, `Σ n p A²/V` over the four volumes
    /// (N/m): the rod force's fall per metre of extension at the gas masses held.
    pub(super) fn pneumatic_stiffness(&self, position: f64) -> f64 {
        let (volumes, _) = self.geom.volumes(position, 0.0);
        let n = self.params.gas.polytropic_exponent;
        (self.geom.face_areas().iter().zip(volumes))
            .zip(self.pressures)
            .map(|((a, v), p)| n * p * a * a / v)
            .sum()
    }

    /// The path's constant acceleration under `force` with `weight`, limited so that the step
    /// ends within the stroke (or no farther out than it starts).
    fn path_acceleration(&self, inputs: &Inputs, weight: f64, force: f64, h: f64) -> f64 {
        let a = weight * (inputs.piston.free_acceleration + force / inputs.piston.effective_mass);
        let (x0, v0) = (inputs.piston.position, inputs.piston.velocity);
        let end = x0 + v0 * h + 0.5 * a * h * h;
        let (lo, hi) = (x0.min(0.0), x0.max(self.params.cylinder.stroke));
        let bounded = end.clamp(lo, hi);
        if bounded == end {
            a
        } else {
            2.0 * (bounded - x0 - v0 * h) / (h * h)
        }
    }
}

/// The state of the trial force F that reproduces itself (`G(F) = F` to [`FORCE_TOL`]), or the
/// best of [`MAX_EVALUATIONS`] trials: `F0`, then `G(F0)` (which brackets the root with `F0`,
/// as `G` falls), then regula falsi (Illinois) inside the bracket.
fn fixed_point<S>(f0: f64, trial: impl Fn(f64) -> Result<(S, f64), Error>) -> Result<S, Error> {
    let residual = |f: f64| trial(f).map(|(s, g)| (s, g - f));
    let (s0, r0) = residual(f0)?;
    if r0.abs() <= FORCE_TOL {
        return Ok(s0);
    }
    let g0 = f0 + r0;
    let (s1, r1) = residual(g0)?;
    // Forces with a positive (lo) and a negative (hi) residual.
    let (mut lo, mut hi) = if r0 > 0.0 {
        ((f0, r0), (g0, r1))
    } else {
        ((g0, r1), (f0, r0))
    };
    let mut best = if r1.abs() < r0.abs() {
        (s1, r1)
    } else {
        (s0, r0)
    };
    let mut side = 0i8;
    for _ in 2..MAX_EVALUATIONS {
        if best.1.abs() <= FORCE_TOL || !(lo.1 > 0.0 && hi.1 < 0.0) {
            break;
        }
        let f = (lo.0 * hi.1 - hi.0 * lo.1) / (hi.1 - lo.1);
        let (s, r) = residual(f)?;
        // Illinois: halve the residual of the end that stays twice in a row.
        if r > 0.0 {
            lo = (f, r);
            hi.1 *= if side == 1 { 0.5 } else { 1.0 };
            side = 1;
        } else {
            hi = (f, r);
            lo.1 *= if side == -1 { 0.5 } else { 1.0 };
            side = -1;
        }
        if r.abs() < best.1.abs() {
            best = (s, r);
        }
    }
    Ok(best.0)
}
