//! The master: initialization as the paper starts (at rest), then fixed macro steps under one of
//! the schemes of `Scheme`, or variable ones under `Scheme::Adaptive` (`adaptive`). Every
//! exchange goes through the FMI 2.0 C API. Every step reports the power bond's energy residual.

mod adaptive;
mod setup;

use crate::contract;
use crate::error::{Error, Result};
use crate::results::{ErrorEstimate, Results, Stats};
use crate::scenario::{Scenario, Scheme};
use fmi_import::{Fmu, Instance, State};
use setup::{initialize, Ports};
use std::path::Path;

/// The two FMUs of the system, checked against the contract.
#[derive(Clone)]
pub struct Fmus {
    pub actuator: Fmu,
    pub arm: Fmu,
}

impl Fmus {
    /// Opens both `.fmu` files and checks what the coupling needs.
    pub fn open(actuator: &Path, arm: &Path) -> Result<Self> {
        let fmus = Fmus {
            actuator: Fmu::open(actuator)?,
            arm: Fmu::open(arm)?,
        };
        contract::check(&fmus.actuator, "actuator", contract::ACTUATOR)?;
        contract::check(&fmus.arm, "arm", contract::ARM)?;
        Ok(fmus)
    }
}

/// Called with the simulated time after every macro step.
type Progress<'a> = &'a mut dyn FnMut(f64);

/// The master's own columns, after the FMUs' outputs: the macro step that ended at the
/// sample, the bond's energy residual over it (J) and their running sum (J).
pub const MASTER_COLUMNS: [&str; 3] = [
    "master.macroStep",
    "master.errorEstimate",
    "master.errorEstimateSum",
];

pub use adaptive::Controller;
pub use setup::connected_inputs;

/// Runs `scenario` under `scheme` (which overrides the scenario's own).
pub fn run(scenario: &Scenario, fmus: &Fmus, scheme: Scheme) -> Results {
    run_with_progress(scenario, fmus, scheme, &mut |_| {})
}

/// `run`, calling `progress` with the simulated time after every macro step.
pub fn run_with_progress(
    scenario: &Scenario,
    fmus: &Fmus,
    scheme: Scheme,
    progress: Progress,
) -> Results {
    let mut results = Results::default();
    let started = std::time::Instant::now();
    if let Err(e) = simulate(scenario, fmus, scheme, &mut results, progress) {
        results.error = Some(e);
    }
    results.stats.wall_time = started.elapsed().as_secs_f64();
    results
}

fn simulate(
    scenario: &Scenario,
    fmus: &Fmus,
    scheme: Scheme,
    results: &mut Results,
    progress: Progress,
) -> Result<()> {
    if scheme == Scheme::Adaptive {
        require_rollback(fmus, scheme)?;
    }
    let (act, arm) = (
        fmus.actuator.instantiate("actuator")?,
        fmus.arm.instantiate("arm")?,
    );
    let mut master = Master::new(act, arm, scheme)?;
    *results = Results::new(master.columns());
    // After the columns, so that a refused parameter still leaves named (empty) results.
    setup::apply_parameters(&master.act, &scenario.actuator.parameters)?;
    setup::apply_parameters(&master.arm, &scenario.arm.parameters)?;
    let valve = |t| scenario.valve.command(t, scenario.macro_step);
    initialize(&master.act, &master.arm, &master.ports, valve(0.0))?;
    master.piston_to_actuator(valve(0.0))?;
    master.force_to_arm()?;
    master.record(0.0, valve(0.0), results)?;
    let outcome = match scheme {
        Scheme::Adaptive => master.run_adaptive(scenario, results, progress),
        _ => master.run_fixed(scenario, results, progress),
    };
    results.stats = master.stats;
    results.estimate = master.estimate;
    outcome?;
    master.free_states()
}

fn require_rollback(fmus: &Fmus, scheme: Scheme) -> Result<()> {
    for fmu in [&fmus.actuator, &fmus.arm] {
        if !fmu.description().can_get_and_set_state {
            return Err(Error::NoRollback {
                fmu: fmu.label().to_string(),
                scheme: scheme.name(),
            });
        }
    }
    Ok(())
}

/// Both instances, the value references used every step and the saved states for rollback.
struct Master {
    act: Instance,
    arm: Instance,
    ports: Ports,
    scheme: Scheme,
    /// The arm's piston outputs at the start of the current step (position, velocity,
    /// effective mass, free acceleration), as given to the actuator.
    piston: [f64; 4],
    saved: Option<(State, State)>,
    /// The rod.force the arm holds now (the end of its last ramp).
    arm_force: f64,
    /// The arm's piston acceleration at the last communication point.
    acceleration: f64,
    /// The piston acceleration given to the actuator for its next step (input derivative).
    piston_rate: f64,
    /// The energy through the bond over the actuator's last step, by its own values (J).
    act_work: f64,
    estimate: ErrorEstimate,
    act_outputs: (Vec<u32>, Vec<f64>),
    arm_outputs: (Vec<u32>, Vec<f64>),
    row: Vec<f64>,
    stats: Stats,
}

impl Master {
    fn new(act: Instance, arm: Instance, scheme: Scheme) -> Result<Self> {
        let c = scheme.connected();
        let ports = Ports::new(&act, &arm, c.admittance, c.law)?;
        let outputs = |i: &Instance| -> (Vec<u32>, Vec<f64>) {
            let vrs: Vec<u32> = setup::real_outputs(i.fmu()).iter().map(|v| v.vr).collect();
            let n = vrs.len();
            (vrs, vec![0.0; n])
        };
        let (act_outputs, arm_outputs) = (outputs(&act), outputs(&arm));
        let width = 2 + act_outputs.0.len() + arm_outputs.0.len() + MASTER_COLUMNS.len();
        Ok(Master {
            ports,
            scheme,
            piston: [0.0; 4],
            saved: None,
            arm_force: 0.0,
            acceleration: 0.0,
            piston_rate: 0.0,
            act_work: 0.0,
            estimate: ErrorEstimate::default(),
            act_outputs,
            arm_outputs,
            row: vec![0.0; width],
            stats: Stats::default(),
            act,
            arm,
        })
    }

    fn columns(&self) -> Vec<String> {
        let named = |prefix: &str, i: &Instance| -> Vec<String> {
            setup::real_outputs(i.fmu())
                .iter()
                .map(|v| format!("{prefix}.{}", v.name))
                .collect()
        };
        let mut c = vec!["time".to_string(), "valve.command".to_string()];
        c.extend(named("actuator", &self.act));
        c.extend(named("arm", &self.arm));
        c.extend(MASTER_COLUMNS.map(String::from));
        c
    }

    /// The time loop of the fixed-step schemes.
    fn run_fixed(
        &mut self,
        scenario: &Scenario,
        results: &mut Results,
        progress: Progress,
    ) -> Result<()> {
        let valve = |t| scenario.valve.command(t, scenario.macro_step);
        for i in 0..scenario.steps() {
            let t = i as f64 * scenario.macro_step;
            let h = scenario.macro_step.min(scenario.stop_time - t);
            let work = self.arm_work()?;
            self.step(t, h)?;
            let residual = self.bond_residual(work)?;
            self.piston_to_actuator(valve(t + h))?;
            self.note_step(h, residual);
            self.record(t + h, valve(t + h), results)?;
            results.stats = self.stats;
            progress(t + h);
        }
        Ok(())
    }

    /// One macro step from `t`; the actuator's inputs hold the arm's outputs at `t`.
    fn step(&mut self, t: f64, h: f64) -> Result<()> {
        self.stats.fmu_steps += 1;
        match self.scheme {
            Scheme::GaussSeidel(_) => {
                self.act_step(t, h)?;
                self.force_to_arm()?;
                Ok(self.arm.do_step(t, h)?)
            }
            Scheme::ArmFirst(_) => {
                self.arm.do_step(t, h)?;
                self.piston_inputs()?;
                self.act_step(t, h)?;
                self.force_to_arm().map(|_| ())
            }
            Scheme::Jacobi(_) => {
                self.act_step(t, h)?;
                self.arm.do_step(t, h)?;
                self.force_to_arm().map(|_| ())
            }
            Scheme::JacobiExtrapolated => {
                self.act_step(t, h)?;
                self.arm.do_step(t, h)?;
                self.extrapolate(h)
            }
            Scheme::JacobiInterpolated => {
                self.act_step(t, h)?;
                self.arm.do_step(t, h)?;
                self.interpolate()
            }
            Scheme::Adaptive => unreachable!("the adaptive scheme has its own time loop"),
        }
    }

    /// The actuator's step, noting the energy it says crossed the bond: the trapezoid of its
    /// rod.force at both ends times the displacement it moved its volumes along. (Its own
    /// rod.work books the force at the step's start only, a quadrature bias of half the
    /// force's change times the displacement that is no coupling error.)
    fn act_step(&mut self, t: f64, h: f64) -> Result<()> {
        let before = self.actuator_force()?;
        let mut v = [0.0];
        self.act.get_reals(&self.ports.act_piston[1..2], &mut v)?;
        let a = std::mem::take(&mut self.piston_rate);
        self.act.do_step(t, h)?;
        self.act_work = 0.5 * (before + self.actuator_force()?) * (v[0] * h + 0.5 * a * h * h);
        Ok(())
    }

    fn actuator_force(&self) -> Result<f64> {
        let mut f = [0.0];
        self.act.get_reals(&[self.ports.act_force()], &mut f)?;
        Ok(f[0])
    }

    /// The arm's rod.work now (J).
    fn arm_work(&self) -> Result<f64> {
        let mut w = [0.0];
        self.arm.get_reals(&[self.ports.arm_work], &mut w)?;
        Ok(w[0])
    }

    /// The power bond's energy residual over the step just taken: the energy the actuator
    /// says crossed it (`act_step`) against the arm's rod.work increment since `work_before`.
    fn bond_residual(&self, work_before: f64) -> Result<f64> {
        Ok((self.act_work - (self.arm_work()? - work_before)).abs())
    }

    /// Books an accepted step of `h` with its residual.
    fn note_step(&mut self, h: f64, residual: f64) {
        let s = &mut self.stats;
        s.min_step = if s.steps == 0 { h } else { s.min_step.min(h) };
        s.max_step = s.max_step.max(h);
        s.steps += 1;
        self.estimate.add(h, residual);
    }

    /// The exchange of `Scheme::JacobiExtrapolated` after both stepped h: rod.force advanced by
    /// half the next step along its first derivative (the next step taken as long as this one),
    /// so the arm holds its mean over the step if it changes linearly.
    fn extrapolate(&mut self, h: f64) -> Result<()> {
        let mut force = [0.0];
        let mut rate = [0.0];
        self.act.get_reals(&[self.ports.act_force()], &mut force)?;
        self.act
            .output_rates(&[self.ports.act_force()], &mut rate)?;
        self.arm
            .set_reals(&[self.ports.arm_force()], &[force[0] + 0.5 * h * rate[0]])?;
        Ok(())
    }

    /// The exchange of `Scheme::JacobiInterpolated` after both stepped: rod.force and its rate
    /// to the arm, the piston's acceleration (the rate of piston.velocity) to the actuator; the
    /// values themselves follow as in Jacobi.
    fn interpolate(&mut self) -> Result<()> {
        let mut rate = [0.0];
        self.force_to_arm()?;
        self.act
            .output_rates(&[self.ports.act_force()], &mut rate)?;
        self.arm.set_input_rates(&[self.ports.arm_force()], &rate)?;
        self.arm
            .output_rates(&self.ports.arm_piston[1..2], &mut rate)?;
        self.piston_rate = rate[0];
        Ok(self
            .act
            .set_input_rates(&self.ports.act_piston[1..2], &rate)?)
    }

    /// The actuator's rod.force (and its law, where connected), as it reads now, to the arm's
    /// inputs.
    fn force_to_arm(&mut self) -> Result<f64> {
        let mut forces = [0.0; setup::FORCE.len()];
        let forces = &mut forces[..self.ports.act_forces.len()];
        self.act.get_reals(&self.ports.act_forces, forces)?;
        self.arm.set_reals(&self.ports.arm_forces, forces)?;
        self.arm_force = forces[0];
        Ok(forces[0])
    }

    /// The arm's piston outputs and the valve command to the actuator's inputs.
    fn piston_to_actuator(&mut self, command: f64) -> Result<()> {
        self.piston_inputs()?;
        Ok(self.act.set_reals(&[self.ports.act_command], &[command])?)
    }

    /// The arm's piston outputs, as they read now, to the actuator's inputs.
    fn piston_inputs(&mut self) -> Result<()> {
        self.arm
            .get_reals(&self.ports.arm_piston, &mut self.piston)?;
        if !self.ports.admittance {
            self.piston[2] = 0.0;
            self.piston[3] = 0.0;
        }
        Ok(self.act.set_reals(&self.ports.act_piston, &self.piston)?)
    }

    fn save(&mut self) -> Result<()> {
        let (a, b) = match self.saved.take() {
            Some((a, b)) => (Some(a), Some(b)),
            None => (None, None),
        };
        let a = self.act.get_state(a)?;
        let b = self.arm.get_state(b)?;
        self.saved = Some((a, b));
        Ok(())
    }

    fn restore(&self) -> Result<()> {
        if let Some((a, b)) = &self.saved {
            self.act.set_state(a)?;
            self.arm.set_state(b)?;
        }
        Ok(())
    }

    fn free_states(&mut self) -> Result<()> {
        if let Some((a, b)) = self.saved.take() {
            self.act.free_state(a)?;
            self.arm.free_state(b)?;
        }
        Ok(())
    }

    /// One sample: time, command, every Real output of both FMUs.
    fn record(&mut self, t: f64, command: f64, results: &mut Results) -> Result<()> {
        self.act
            .get_reals(&self.act_outputs.0, &mut self.act_outputs.1)?;
        self.arm
            .get_reals(&self.arm_outputs.0, &mut self.arm_outputs.1)?;
        let (a, b) = (self.act_outputs.1.len(), self.arm_outputs.1.len());
        self.row[0] = t;
        self.row[1] = command;
        self.row[2..2 + a].copy_from_slice(&self.act_outputs.1);
        self.row[2 + a..2 + a + b].copy_from_slice(&self.arm_outputs.1);
        let e = &self.estimate;
        self.row[2 + a + b..].copy_from_slice(&[e.last_step, e.last, e.sum]);
        results.push(&self.row);
        Ok(())
    }
}

/// Actuator inputs for a step taken again along the arm's path (the adaptive scheme's
/// correction): position at t, chord velocity, the mass at t, and the free acceleration that
/// reconciles the actuator's implicit friction with the velocity the arm reached.
fn corrected(start: [f64; 4], end: [f64; 2], force: f64, h: f64) -> [f64; 4] {
    let [x0, _, mass, _] = start;
    let chord = (end[0] - x0) / h;
    let free = if mass > 0.0 {
        (end[1] - chord) / h - force / mass
    } else {
        0.0
    };
    [x0, chord, mass, free]
}

#[cfg(test)]
mod tests {
    use super::corrected;

    #[test]
    fn the_correction_makes_the_friction_prediction_hit_the_arm_velocity() {
        // The actuator predicts v1 = v0 + h (a_free + F / m) (friction.rs, solve_implicit).
        let (h, m, force) = (1e-3, 3.0, 120.0);
        let start = [0.05, 0.1, m, -2.0];
        let end = [0.05 + 1.02e-4, 0.104];
        let [x0, v0, mass, a] = corrected(start, end, force, h);
        assert_eq!((x0, mass), (0.05, m));
        assert!((x0 + v0 * h - end[0]).abs() < 1e-15);
        assert!((v0 + h * (a + force / mass) - end[1]).abs() < 1e-12);
    }
}
