//! The monolithic reference: actuator and arm coupled inside one process and integrated by ONE
//! solver, without co-simulation splitting.
//!
//! At every Radau stage the pneumatics see the arm's X(theta6) and dX/dtheta6 theta6dot, and
//! the rod force F = F_p(pressures) - F_dv(Xdot) acts on the arm ([`coupled`] says how the
//! pressures become states of the GGL solver). Seal friction is eq. 45 with sgn regularised
//! over [`friction::SIGN_BAND`] = 1e-6 m/s ([`friction`] says why). Everything else is the
//! FMUs' own physics code (`physics::arm::system::ArmSystem`, `physics::actuator::chambers`),
//! so a co-simulation differs from this reference only by its coupling.
//!
//! Start as in the paper: the arm in static equilibrium at `initial.pistonPosition`
//! (mid-stroke by default), the actuator's `initial.force` replaced by the arm's
//! `rod.staticForce`, at rest, the valve closed until the schedule's first entry.

pub mod coupled;
pub mod friction;
pub mod series;

use crate::error::{Error, Result};
use coupled::{CoupledSystem, Pneumatics, QUADRATURE_COUNT, Q_DISSIPATED, Q_FRICTION_WORK};
use coupled::{Q_MASSES, Q_ROD_WORK};
use physics::actuator::chambers::{EXHAUST, P1A, P1C, P2A, P2C, STATES, SUPPLY};
use physics::actuator::types::{Inputs, Parameters as ActuatorParams};
use physics::actuator::Actuator;
use physics::arm::equations::{BASE, FIRST_MODE};
use physics::arm::initial::start;
use physics::arm::model::FlexibleArm;
use physics::arm::outputs::Probes;
use physics::arm::types::Parameters;
pub use series::{ReferenceResults, ReferenceSample, COLUMNS};
use solvers::ggl::{GglSolver, Tolerances};

/// Absolute tolerance per unit of relative tolerance, in the states' units (rad, m, rad/s,
/// m/s, bar): as the FlexibleArm, 1e-3 is the smallest size of interest (mm, mrad, mbar).
const ABSOLUTE_SCALE: f64 = 1e-3;
/// Times closer than this fraction of the output interval are one time: the last output
/// merges with the stop time, and a valve change with an output time (k dt in floating point
/// can fall a few ulps after a change, a step the solver cannot take).
const TIME_SLACK: f64 = 1e-9;

/// Runs the coupled system from t = 0 to `stop`, sampling every `output_interval` (and at
/// `stop`). `schedule` holds (time, valve command) steps in time order: the command of the
/// last entry at or before t holds, 0 (closed) before the first. `tolerance` is the solver's
/// relative tolerance (absolute: 1e-3 of it in rad, m, rad/s, m/s, bar). The actuator's
/// `initial.force` is replaced by the arm's `rod.staticForce`.
///
/// Cost (release, 2-core machine): the 10 s paper-like cycle (+1, 0, -1 for 1.5 s each, then
/// 0) takes 0.4 s wall at tolerance 1e-6 (about 15 000 Radau steps). Use tolerances of 1e-5 or
/// tighter: at 1e-4 the solver stalls at microsecond steps with a Newton failure per step
/// (measured with the base locked too, so it is the gas side: the port and cushion volumes
/// joined by the open cushion gap form a microsecond-stiff pair whose orifice law is strongly
/// nonlinear, and the loose Newton tolerance does not converge on it). At 1e-6 the trajectory
/// still depends on the sampling at the end-stop impacts (0.27° and 69 N between sampling every
/// 1 ms and every 0.1 ms on the paper's cycle); as a truth to compare against, run it at
/// [`crate::accuracy::REFERENCE_TOLERANCE`].
pub fn run_reference(
    schedule: &[(f64, f64)],
    stop: f64,
    output_interval: f64,
    actuator: ActuatorParams,
    arm: Parameters,
    tolerance: f64,
) -> Result<ReferenceResults> {
    validate_run(schedule, stop, output_interval, tolerance)?;
    let outputs = (stop / output_interval - TIME_SLACK).ceil() as usize;
    let times: Vec<f64> = (1..=outputs)
        .map(|k| (k as f64 * output_interval).min(stop))
        .collect();
    sample_run(
        schedule,
        &times,
        Run::new(actuator, arm, tolerance, TIME_SLACK * output_interval)?,
    )
}

/// [`run_reference`] sampled at t = 0 and at each of `times` (increasing, after 0), e.g. the
/// communication points of a variable-step co-simulation.
pub fn run_reference_at(
    schedule: &[(f64, f64)],
    times: &[f64],
    actuator: ActuatorParams,
    arm: Parameters,
    tolerance: f64,
) -> Result<ReferenceResults> {
    let stop = times.last().copied().unwrap_or(0.0);
    validate_run(schedule, stop, stop, tolerance)?;
    if times.windows(2).any(|w| w[1] <= w[0]) || times[0] <= 0.0 {
        return Err(Error::SampleTimes);
    }
    sample_run(
        schedule,
        times,
        Run::new(actuator, arm, tolerance, TIME_SLACK * MIN_SPACING)?,
    )
}

/// The spacing of sample times below which [`run_reference_at`] may merge two of them (s).
const MIN_SPACING: f64 = 1e-6;

fn sample_run(schedule: &[(f64, f64)], times: &[f64], mut run: Run) -> Result<ReferenceResults> {
    let mut results = ReferenceResults::default();
    results.samples.push(run.sample());
    let mut changes = schedule.iter().peekable();
    for &target in times {
        while let Some(&&(t, command)) = changes.peek().filter(|c| c.0 <= target) {
            run.advance(t)?;
            run.set_command(command);
            changes.next();
        }
        run.advance(target)?;
        results.samples.push(run.sample());
    }
    results.stats = run.solver.stats();
    Ok(results)
}

fn validate_run(
    schedule: &[(f64, f64)],
    stop: f64,
    output_interval: f64,
    tolerance: f64,
) -> Result<()> {
    if !(stop.is_finite() && stop > 0.0) {
        return Err(Error::StopTime(stop));
    }
    if !(output_interval.is_finite() && output_interval > 0.0) {
        return Err(Error::OutputInterval(output_interval));
    }
    if !(tolerance.is_finite() && tolerance > 0.0 && tolerance < 1.0) {
        return Err(Error::Tolerance(tolerance));
    }
    let mut previous = f64::NEG_INFINITY;
    for (entry, &(time, command)) in schedule.iter().enumerate() {
        if !(time.is_finite() && time >= previous) {
            return Err(Error::EntryTime { entry, time });
        }
        if !(command.is_finite() && (-1.0..=1.0).contains(&command)) {
            return Err(Error::EntryCommand { entry, command });
        }
        previous = time;
    }
    Ok(())
}

/// The coupled system, its solver and what sampling needs.
struct Run {
    sys: CoupledSystem,
    solver: GglSolver,
    probes: Probes,
    /// Gas masses of the four volumes at t = 0 (kg).
    initial_masses: [f64; STATES],
    /// Shorter advances are skipped (s).
    min_advance: f64,
}

impl Run {
    fn new(
        mut actuator: ActuatorParams,
        config: Parameters,
        tolerance: f64,
        min_advance: f64,
    ) -> std::result::Result<Self, physics::Error> {
        // The FlexibleArm validates the configuration exactly as the FMU does.
        let static_force = FlexibleArm::new(config)?.static_force();
        let arm = physics::arm::model::assemble(&config)?;
        let theta6_0 = arm.mechanism.theta6_at(config.initial.piston_position)?;
        let mut arm = arm;
        let initial = start(&mut arm, theta6_0, config.initial.state)?;
        let x0 = arm.linkage(theta6_0)?.x;
        actuator.initial.force = static_force;
        let p0 = initial_pressures(actuator, x0)?;
        let probes = Probes::new(&arm.bar, &config.gauge.position);
        let gas = Pneumatics::new(actuator);
        let initial_masses = gas.masses(x0, &p0);
        let mut sys = CoupledSystem::new(arm, gas);
        let z_arm = vec![0.0; initial.q.len()];
        let (q0, z0) = sys.state(&initial.q, &z_arm, &p0);
        let tol = Tolerances {
            rtol: tolerance,
            atol: tolerance * ABSOLUTE_SCALE,
        };
        let solver = GglSolver::new(&mut sys, 0.0, q0, z0, tol)?;
        Ok(Self {
            sys,
            solver,
            probes,
            initial_masses,
            min_advance,
        })
    }

    fn advance(&mut self, t: f64) -> Result<()> {
        if t > self.solver.t() + self.min_advance {
            self.solver
                .advance_to(&mut self.sys, t)
                .map_err(Error::Solver)?;
        }
        Ok(())
    }

    /// A new valve command: the right-hand side jumps, so the solver forgets its history.
    fn set_command(&mut self, command: f64) {
        if command != self.sys.command {
            self.sys.command = command;
            self.solver.reset_step_history();
        }
    }

    fn sample(&mut self) -> ReferenceSample {
        let (q, z) = (self.solver.q().clone(), self.solver.z().clone());
        let pt = self.sys.point(&q, &z);
        let n = self.sys.arm_coordinates();
        let (qa, za) = (&q.as_slice()[..n], &z.as_slice()[..n]);
        let (kinetic, potential) = self.sys.arm.energies(qa, za, &pt.linkage);
        let quad = self.solver.quadratures();
        debug_assert_eq!(quad.len(), QUADRATURE_COUNT);
        let gas: f64 = (0..STATES)
            .map(|i| self.initial_masses[i] + quad[Q_MASSES + i])
            .sum();
        let p = pt.pressures;
        ReferenceSample {
            time: self.solver.t(),
            valve_command: self.sys.command,
            base_angle: q[BASE],
            base_angular_velocity: z[BASE],
            piston_position: pt.linkage.x,
            piston_velocity: pt.velocity,
            rod_force: pt.rod_force,
            friction_force: pt.friction,
            chamber1_pressure: p[P1A],
            chamber2_pressure: p[P2A],
            cushion1_pressure: p[P1C],
            cushion2_pressure: p[P2C],
            tip_deflection: self.probes.tip_deflection(qa),
            q: std::array::from_fn(|r| qa.get(FIRST_MODE + r).copied().unwrap_or(0.0)),
            gas_mass: gas,
            supply_mass: quad[Q_MASSES + SUPPLY],
            exhaust_mass: quad[Q_MASSES + EXHAUST],
            energy_kinetic: kinetic,
            energy_potential: potential,
            energy_dissipated: quad[Q_DISSIPATED],
            rod_work: quad[Q_ROD_WORK],
            friction_work: quad[Q_FRICTION_WORK],
        }
    }
}

/// The actuator's own initial pressures at rest at `x0` (its validation included), Pa.
fn initial_pressures(
    params: ActuatorParams,
    x0: f64,
) -> std::result::Result<[f64; STATES], physics::Error> {
    let actuator = Actuator::new(params, x0)?;
    let o = actuator.outputs(&Inputs::at_rest(x0));
    let mut p = [0.0; STATES];
    p[P1A] = o.chamber1.pressure;
    p[P1C] = o.cushion1.pressure;
    p[P2A] = o.chamber2.pressure;
    p[P2C] = o.cushion2.pressure;
    Ok(p)
}
