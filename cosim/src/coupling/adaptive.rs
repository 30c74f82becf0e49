//! The adaptive scheme: Gauss-Seidel with admittance at variable macro steps.
//!
//! Each step the actuator moves its volumes along x + v s + a s²/2 (the arm's piston motion
//! and acceleration at t, as an input derivative), then the arm takes rod.force linear from the
//! value it already holds to the actuator's new one, so the force it feels never jumps. The
//! step's error indicator is the power bond's energy residual (`Master::bond_residual`). A
//! step is rolled back through the FMU states and retried shorter when its residual exceeds the
//! tolerance, when an FMU discards it, or when the piston reaches an end stop within it
//! (the retry ends on the contact). A PI controller picks the next step.

use super::{Master, Progress};
use crate::error::{Error, Result};
use crate::results::Results;
use crate::scenario::{Adaptive, Scenario};

/// Exponent of the residual in the step size: the position residual grows with h³ (the
/// acceleration's change over the step, integrated twice).
const ORDER: f64 = 3.0;
/// PI gains (Gustafsson's 0.7 and 0.4, divided by the order).
const KI: f64 = 0.7 / ORDER;
const KP: f64 = 0.4 / ORDER;
/// Safety factor of a new step and the bounds of its change per step.
const SAFETY: f64 = 0.8;
const MAX_GROWTH: f64 = 2.0;
const MIN_SHRINK: f64 = 0.2;
/// Retries in a row that do not halve the error ratio before a step is accepted above it.
const STALLS: u32 = 2;
/// A step is cut this much after an `fmi2Discard`.
const DISCARD_SHRINK: f64 = 0.25;

/// How one attempted step ended.
enum Attempt {
    /// Both FMUs reached t + h; the bond's energy residual (J) and the piston at the end.
    Done {
        /// The rod.force the arm reached.
        force: f64,
        residual: f64,
        force_residual: f64,
        work: f64,
        position: f64,
    },
    /// An FMU returned `fmi2Discard`.
    Discarded,
}

/// The PI step-size controller (Gustafsson) on the error ratio r (residual over what the
/// tolerance allows, 1 at the limit): h · SAFETY · r^-KI · (r_prev/r)^KP.
#[derive(Debug, Clone, Copy)]
pub struct Controller {
    bounds: Adaptive,
    previous: f64,
}

impl Controller {
    pub fn new(bounds: Adaptive) -> Self {
        Controller {
            bounds,
            previous: 1.0,
        }
    }

    /// The error ratio of a step whose bond residual is `residual` (J) with `work` (J)
    /// through the bond (against the absolute tolerance plus the relative one of the work)
    /// and whose rod.force residual is `force` (N, against the force tolerance).
    pub fn ratio(&self, residual: f64, work: f64, force: f64) -> f64 {
        let b = &self.bounds;
        let energy = residual / (b.tolerance + b.relative_tolerance * work.abs());
        energy.max(force / b.force_tolerance)
    }

    /// The step after an accepted one of `h` with error ratio `r`.
    pub fn accept(&mut self, h: f64, r: f64) -> f64 {
        let r = r.max(1e-6);
        let factor = SAFETY * r.powf(-KI) * (self.previous / r).powf(KP);
        self.previous = r;
        self.bound(h * factor.clamp(MIN_SHRINK, MAX_GROWTH))
    }

    /// The retry after a step of `h` failed with error ratio `r` > 1 (integral part only:
    /// the failed step says nothing about the trend).
    pub fn reject(&self, h: f64, r: f64) -> f64 {
        let factor = SAFETY * r.powf(-1.0 / ORDER);
        self.bound(h * factor.clamp(MIN_SHRINK, 1.0))
    }

    fn bound(&self, h: f64) -> f64 {
        h.clamp(self.bounds.min_step, self.bounds.max_step)
    }
}

/// Length over which the actuator's cushion gap closes as the spear enters (m; its
/// `CUSHION_TRANSITION`, docs/actuator.md).
const CUSHION_TRANSITION: f64 = 1e-3;

/// Piston positions where the physics switches: the end stops (contact begins) and, at each
/// end, where the cushion gap starts to close and where it is closed.
fn switch_positions(stroke: f64, cushion: f64) -> [f64; 6] {
    let open = cushion + CUSHION_TRANSITION;
    [0.0, cushion, open, stroke - open, stroke - cushion, stroke]
}

/// The first switch position a step from `x0` to `x1` crosses, as the fraction of the step
/// at which it does (linear in between).
fn first_crossing(x0: f64, x1: f64, switches: &[f64]) -> Option<f64> {
    switches
        .iter()
        .filter(|&&p| (x0 - p) * (x1 - p) < 0.0)
        .map(|p| (p - x0) / (x1 - x0))
        .min_by(f64::total_cmp)
}

impl Master {
    /// The time loop of the adaptive scheme, from the initialized system at t = 0.
    pub(super) fn run_adaptive(
        &mut self,
        scenario: &Scenario,
        results: &mut Results,
        progress: Progress,
    ) -> Result<()> {
        let bounds = scenario.adaptive;
        let switches = switch_positions(
            self.arm.get_real("cylinder.stroke")?,
            self.act.get_real("cushion.length")?,
        );
        let mut control = Controller::new(bounds);
        let mut stall = Stall::default();
        let mut h = scenario.macro_step.clamp(bounds.min_step, bounds.max_step);
        let mut t = 0.0;
        self.read_acceleration()?;
        while t < scenario.stop_time {
            let end = step_end(scenario, t, h, bounds.min_step);
            let h_try = end - t;
            self.save()?;
            match self.attempt(t, h_try)? {
                Attempt::Discarded => {
                    self.roll_back()?;
                    if h_try <= bounds.min_step {
                        return Err(Error::DiscardAtMinStep { t, h: h_try });
                    }
                    h = (h_try * DISCARD_SHRINK).max(bounds.min_step);
                }
                Attempt::Done {
                    residual,
                    force,
                    force_residual,
                    work,
                    position,
                } => {
                    let ratio = control.ratio(residual, work, force_residual);
                    let crossing = first_crossing(self.piston[0], position, &switches);
                    let late = crossing.map_or(0.0, |f| (1.0 - f) * h_try);
                    if late > bounds.min_step {
                        self.roll_back()?;
                        h = (h_try - late + 0.5 * bounds.min_step).max(bounds.min_step);
                        continue;
                    }
                    let irreducible = stall.irreducible(ratio) || h_try <= bounds.min_step;
                    if ratio > 1.0 && !irreducible {
                        self.roll_back()?;
                        h = control.reject(h_try, ratio);
                        stall.rejected(ratio);
                        continue;
                    }
                    self.stats.forced += usize::from(ratio > 1.0);
                    stall = Stall::default();
                    t = end;
                    self.estimate.force = self.estimate.force.max(force_residual);
                    self.accept(t, h_try, residual, force, scenario, results)?;
                    h = next_step(scenario, &mut control, t, h_try, ratio);
                    progress(t);
                }
            }
        }
        Ok(())
    }

    /// One step of `h` from `t` (the actuator's inputs hold the arm's outputs at t).
    fn attempt(&mut self, t: f64, h: f64) -> Result<Attempt> {
        self.stats.fmu_steps += 1;
        let work = self.arm_work()?;
        self.piston_rate = self.acceleration;
        self.act
            .set_input_rates(&self.ports.act_piston[1..2], &[self.piston_rate])?;
        if discarded(self.act_step(t, h))? {
            return Ok(Attempt::Discarded);
        }
        let force = self.actuator_force()?;
        let rate = (force - self.arm_force) / h;
        self.arm
            .set_input_rates(&[self.ports.arm_force()], &[rate])?;
        if discarded(self.arm.do_step(t, h).map_err(Error::from))? {
            return Ok(Attempt::Discarded);
        }
        let mut end = [0.0; 2];
        self.arm.get_reals(&self.ports.arm_piston[..2], &mut end)?;
        if discarded(self.correct_actuator(t, h, end, force))? {
            return Ok(Attempt::Discarded);
        }
        Ok(Attempt::Done {
            force,
            residual: self.bond_residual(work)?,
            force_residual: (self.actuator_force()? - force).abs(),
            work: self.arm_work()? - work,
            position: end[0],
        })
    }

    /// The actuator's step again from t, along the path the arm's piston took (`end`: its
    /// position and velocity at t + h), with the inputs of `corrected`: its rod.force at
    /// t + h is then the one consistent with the arm's motion, and its difference from
    /// `force`, which the arm was given, is the step's force residual.
    fn correct_actuator(&mut self, t: f64, h: f64, end: [f64; 2], force: f64) -> Result<()> {
        if let Some((saved, _)) = &self.saved {
            self.act.set_state(saved)?;
        }
        let inputs = super::corrected(self.piston, end, 0.5 * (self.arm_force + force), h);
        self.act.set_reals(&self.ports.act_piston, &inputs)?;
        self.act_step(t, h)
    }

    /// Back to the saved states at the step's start, counted.
    fn roll_back(&mut self) -> Result<()> {
        self.restore()?;
        self.stats.rollbacks += 1;
        Ok(())
    }

    /// An accepted step ending at `t`: the sample is recorded (the actuator's outputs those
    /// of its corrected step, consistent with the arm's motion), the arm holds the force it
    /// reached (`force`, so the next ramp starts there), and the actuator gets the piston and
    /// command at t.
    fn accept(
        &mut self,
        t: f64,
        h: f64,
        residual: f64,
        force: f64,
        scenario: &Scenario,
        results: &mut Results,
    ) -> Result<()> {
        let command = scenario.valve.command(t, h);
        self.note_step(h, residual);
        self.record(t, command, results)?;
        self.arm.set_reals(&[self.ports.arm_force()], &[force])?;
        self.arm_force = force;
        self.piston_to_actuator(command)?;
        self.read_acceleration()
    }

    /// The arm's piston acceleration now, the actuator's path for the next step.
    fn read_acceleration(&mut self) -> Result<()> {
        let mut a = [0.0];
        self.arm
            .output_rates(&self.ports.arm_piston[1..2], &mut a)?;
        self.acceleration = a[0];
        Ok(())
    }
}

/// The step after one of `h` that ended at `t` with error ratio `ratio`: the controller's, and
/// at most the scenario's first step after a valve change (the actuator's input jumps, as at
/// t = 0).
fn next_step(scenario: &Scenario, control: &mut Controller, t: f64, h: f64, ratio: f64) -> f64 {
    let next = control.accept(h, ratio);
    let valve = |t| scenario.valve.command(t, control.bounds.min_step);
    match valve(t) != valve(t - h) {
        true => next.min(scenario.macro_step),
        false => next,
    }
}

/// Retries of one step for its tolerance: a residual that shorter steps did not halve,
/// `STALLS` times in a row, does not shrink with the step (the friction switching between
/// stick and slip within it); step control cannot reduce it, so the step is accepted and
/// counted.
#[derive(Debug, Default)]
struct Stall {
    /// The error ratio of the last retry rejected for its tolerance.
    last: Option<f64>,
    count: u32,
}

impl Stall {
    /// Books a retry's error ratio; whether it is irreducible.
    fn irreducible(&mut self, ratio: f64) -> bool {
        match self.last {
            Some(r) if ratio <= 0.5 * r => self.count = 0,
            Some(_) => self.count += 1,
            None => {}
        }
        self.count >= STALLS
    }

    fn rejected(&mut self, ratio: f64) {
        self.last = Some(ratio);
    }
}

/// Where a step of `h` from `t` ends: at t + h, or on the next valve change or the stop time
/// if it comes first or less than a smallest step after.
fn step_end(scenario: &Scenario, t: f64, h: f64, min_step: f64) -> f64 {
    let next = scenario
        .valve
        .schedule
        .iter()
        .map(|[ti, _]| *ti)
        .find(|&ti| ti > t + 0.5 * min_step)
        .unwrap_or(scenario.stop_time)
        .min(scenario.stop_time);
    if t + h + min_step >= next {
        next
    } else {
        t + h
    }
}

/// `Ok(true)` for a discarded step, the error for anything else that failed.
fn discarded(step: Result<()>) -> Result<bool> {
    match step {
        Ok(()) => Ok(false),
        Err(Error::Import(fmi_import::Error::Call { status, .. })) if status.is_discard() => {
            Ok(true)
        }
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn bounds() -> Adaptive {
        Adaptive {
            min_step: 1e-5,
            max_step: 0.1,
            tolerance: 1e-4,
            relative_tolerance: 1e-2,
            force_tolerance: 1.0,
        }
    }

    #[test]
    fn a_residual_at_tolerance_keeps_the_step_below_it_grows_and_above_it_shrinks() {
        let mut c = Controller::new(bounds());
        assert!((c.ratio(2e-4, 1e-2, 0.0) - 1.0).abs() < 1e-12);
        assert!((c.ratio(0.0, 0.0, 2.0) - 2.0).abs() < 1e-12);
        let h = 1e-3;
        assert!((c.accept(h, 1.0) - SAFETY * h).abs() < 1e-15);
        assert!(c.accept(h, 1e-2) > h);
        assert!(c.reject(h, 1e2) < h);
        assert!(c.reject(h, 1e2) >= MIN_SHRINK * h);
    }

    #[test]
    fn a_residual_that_shorter_steps_do_not_halve_twice_is_irreducible() {
        let mut s = Stall::default();
        assert!(!s.irreducible(8.0));
        s.rejected(8.0);
        assert!(!s.irreducible(3.0), "halved: step control works");
        s.rejected(3.0);
        assert!(!s.irreducible(2.5));
        s.rejected(2.5);
        assert!(s.irreducible(2.0));
    }

    #[test]
    fn steps_stay_within_their_bounds() {
        let mut c = Controller::new(bounds());
        assert_eq!(c.accept(0.09, 0.0), 0.1);
        assert_eq!(c.reject(2e-5, 1e9), 1e-5);
        assert_eq!(c.accept(0.09, 0.0), 0.1);
    }

    #[test]
    fn a_step_is_cut_where_it_first_crosses_a_switch_position() {
        let switches = switch_positions(0.1, 0.02);
        assert_eq!(switches[2], 0.021);
        assert_eq!(first_crossing(0.05, 0.06, &switches), None);
        let f = first_crossing(0.099, 0.101, &switches).unwrap();
        assert!((f - 0.5).abs() < 1e-12);
        // Retracting across both cushion positions: the first one met (0.021) decides.
        let f = first_crossing(0.0215, 0.0195, &switches).unwrap();
        assert!((f - 0.25).abs() < 1e-12);
    }
}
