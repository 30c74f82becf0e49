//! The pneumatic cylinder, valve and friction of paper section II-D.
//!
//! - [`flow`]: orifice flow, eqs. 27-28.
//! - [`valve`]: the closed-centre proportional valve with free-return meter-out needles.
//! - [`chambers`]: volumes (eqs. 33-34, split at the cushions) and the first law (eqs. 29-36).
//! - [`friction`]: eq. 45 and its implicit solution against the load's admittance.
//! - [`force`]: eq. 46 with the ambient term.
//! - [`predicted`]: the piston's path over a step against the load's admittance.
//! - [`smooth`]: the C1 blend of the cushions' gaps and the check valves.
//!
//! State: the four pressures (port side and trapped cushion annulus at each end), the four
//! gas masses, the supply and exhaust masses and the rod work. The pressures are integrated
//! by the stiff TR-BDF2 of [`solvers`]; the masses are its quadratures, so
//! `gas_mass - gas_mass(0) == supply_mass - exhaust_mass` to round-off.

pub mod chambers;
pub mod flow;
pub mod force;
pub mod friction;
pub mod params;
#[cfg(test)]
mod path_tests;
pub mod predicted;
#[cfg(test)]
mod robustness;
pub mod smooth;
#[cfg(test)]
mod tests;
pub mod types;
pub mod valve;

use crate::error::Error;
use crate::force_law::ForceLaw;
use chambers::{ChamberOde, Geometry, EXHAUST, P1A, P1C, P2A, P2C, QUADRATURES, STATES, SUPPLY};
use flow::FlowFunction;
use friction::FrictionSolution;
use nalgebra::SVector;
use serde::{Deserialize, Serialize};
use solvers::{integrate, StepReport, Tolerances};
use types::{inputs, name, outputs, Inputs, Outputs, Parameters};

/// Interval assumed by the implicit friction before the first step, s (a typical 1 ms
/// co-simulation step).
pub const DEFAULT_FRICTION_STEP: f64 = 1e-3;
/// Relative tolerance of the pressures' local error per substep.
pub const PRESSURE_RTOL: f64 = 1e-6;
/// Absolute tolerance of the pressures' local error per substep, Pa.
pub const PRESSURE_ATOL: f64 = 0.1;

impl Inputs {
    /// The inputs with non-finite values replaced by 0, the command clamped to -1..1 and a
    /// negative mass taken as 0, so that outputs stay finite even for rejected inputs.
    fn sanitized(&self) -> Self {
        let finite = |x: f64| if x.is_finite() { x } else { 0.0 };
        let p = &self.piston;
        Self {
            valve: inputs::Valve {
                command: finite(self.valve.command).clamp(-1.0, 1.0),
            },
            piston: inputs::Piston {
                position: finite(p.position),
                velocity: finite(p.velocity),
                effective_mass: finite(p.effective_mass).max(0.0),
                free_acceleration: finite(p.free_acceleration),
            },
        }
    }

    /// The inputs at rest at `position`, the valve closed and no load connected.
    pub fn at_rest(position: f64) -> Self {
        let mut inputs = Self::default();
        inputs.piston.position = position;
        inputs
    }
}

/// How many times its own length a step's path may miss the next given position and the
/// pressures still follow the piston all the way ([`Actuator`]'s step).
pub const PATH_GAP: f64 = 2.0;

/// The smallest connected `piston.effectiveMass` (kg): the implicit friction divides by it, and
/// a lighter load would make the rod force overflow.
pub const MIN_EFFECTIVE_MASS: f64 = 1e-6;

/// The velocity span (m/s) over which the force law's damping band is fitted to eq. 45
/// ([`Actuator::force_law`]): about the piston's speed change over a 10 ms step in the paper's
/// motion (0.3 m/s peak reached in some 60 ms). A choice of ours, measured on the
/// coupling-error page.
pub const LAW_BAND_FIT: f64 = 0.05;

/// How far (m) the volumes may be from the given piston position and still count as where the
/// master put it (round-off of the path's end; [`Actuator::follow`]).
const SYNC_TOLERANCE: f64 = 1e-9;

/// Where a step took the piston, as the actuator assumed it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
struct Path {
    /// Position at the step's start and end, m.
    start: f64,
    end: f64,
    /// Velocity at the step's start, m/s.
    velocity: f64,
    /// With a load connected, the load model's acceleration under the force taken, m/s².
    model_acceleration: Option<f64>,
}

/// The actuator: parameters, derived constants and state. Plain data, serializable as a
/// whole (FMU state snapshots); stepping allocates nothing.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Actuator {
    params: Parameters,
    geom: Geometry,
    flow: FlowFunction,
    /// p1a, p1c, p2a, p2c, Pa.
    pressures: [f64; STATES],
    /// Masses of the four volumes, then supply and exhaust masses, kg.
    masses: [f64; QUADRATURES],
    rod_work: f64,
    /// Size of the last step, s: the interval the implicit friction looks ahead.
    last_step: f64,
    /// Substep proposed by the integrator's step control for the next step, s.
    next_substep: f64,
    /// The last step's path (`None` before the first step): the next step starts by moving
    /// the volumes from its end to the given position.
    path: Option<Path>,
    /// Where the actuator was built (m): the position its volumes are at before the first step
    /// ([`Self::position`]).
    built_at: f64,
    /// Whether the last step started with the volumes where the master put the piston: not
    /// before the first step (a master may have built the actuator at another position than
    /// the arm's: fmucontainer leaves `piston.position` at its start value 0 in Initialization
    /// Mode), nor after a leap that [`Self::follow`] followed only in part (FMPy's SSP runner's
    /// first step at X = 0) until the path has caught up. The force law then leaves out the
    /// spring, whose point would be elsewhere than the master's piston.
    synced: bool,
    /// What the integrator did in the last step (diagnostics only, not part of the state).
    #[serde(skip)]
    last_report: StepReport,
}

impl Actuator {
    /// Checks an actuator decoded from an FMU state against `fresh`, the one its parameters
    /// build: the same parameters and constants, positive pressures and step sizes.
    pub fn check_against(&self, fresh: &Actuator) -> Result<(), Error> {
        if (self.params, self.geom, self.flow) != (fresh.params, fresh.geom, fresh.flow) {
            return Err(Error::StateMismatch(
                "the actuator's constants differ from those its parameters give",
            ));
        }
        if !gas_is_sound(&self.pressures, &self.masses) {
            return Err(Error::StateMismatch(
                "a chamber pressure is not positive or a gas mass not finite",
            ));
        }
        if !(self.last_step > 0.0 && self.next_substep > 0.0) {
            return Err(Error::StateMismatch("a step size is not positive"));
        }
        if !self.built_at.is_finite() {
            return Err(Error::StateMismatch(
                "the piston position the actuator was built at is not finite",
            ));
        }
        if let Some(p) = self.path {
            let values = [
                p.start,
                p.end,
                p.velocity,
                p.model_acceleration.unwrap_or(0.0),
            ];
            if !values.iter().all(|v| v.is_finite()) {
                return Err(Error::StateMismatch("the last step's path is not finite"));
            }
        }
        Ok(())
    }

    /// Initial state at rest at `position`: p2 = initial_pressure2, p1 from initial_force
    /// (eq. 46 with ambient term, no friction), cushion volumes at their chamber's pressure,
    /// masses `p V / (R T0)`.
    pub fn new(params: Parameters, position: f64) -> Result<Self, Error> {
        params.validate()?;
        let geom = Geometry::new(&params);
        let p2 = params.initial.pressure2;
        let p1 = force::holding_pressure1(&geom, params.initial.force, p2, params.ambient.pressure);
        if p1.is_nan() || p1 <= 0.0 {
            return Err(Error::parameter(
                name::INITIAL_FORCE,
                format!(
                    "= {} N needs a chamber 1 pressure of {p1} Pa (must be > 0)",
                    params.initial.force
                ),
            ));
        }
        let mut actuator = Self {
            flow: FlowFunction::new(params.gas.kappa, params.gas.r, params.gas.temperature),
            params,
            geom,
            pressures: [p1, p1, p2, p2],
            masses: [0.0; QUADRATURES],
            rod_work: 0.0,
            last_step: DEFAULT_FRICTION_STEP,
            next_substep: DEFAULT_FRICTION_STEP,
            path: None,
            built_at: position,
            synced: false,
            last_report: StepReport::default(),
        };
        actuator.check_inputs(&Inputs::at_rest(position))?;
        let (vol, _) = actuator.geom.volumes(position, 0.0);
        let rt = params.gas.r * params.gas.temperature;
        for (m, (p, v)) in actuator
            .masses
            .iter_mut()
            .zip(actuator.pressures.iter().zip(vol))
        {
            *m = p * v / rt;
        }
        Ok(actuator)
    }

    /// The parameters this actuator was built with.
    pub fn params(&self) -> &Parameters {
        &self.params
    }

    /// Input check: non-finite values, |command| > 1, position outside
    /// [-dead_length, stroke + dead_length], an effective mass neither 0 nor at least
    /// [`MIN_EFFECTIVE_MASS`] -> [`Error::InvalidInput`].
    pub fn check_inputs(&self, inputs: &Inputs) -> Result<(), Error> {
        let named = [
            (name::VALVE_COMMAND, inputs.valve.command),
            (name::PISTON_POSITION, inputs.piston.position),
            (name::PISTON_VELOCITY, inputs.piston.velocity),
            (name::PISTON_EFFECTIVE_MASS, inputs.piston.effective_mass),
            (
                name::PISTON_FREE_ACCELERATION,
                inputs.piston.free_acceleration,
            ),
        ];
        if let Some((name, v)) = named.iter().find(|(_, v)| !v.is_finite()) {
            return Err(Error::input(name, format!("is not finite ({v})")));
        }
        if inputs.valve.command.abs() > 1.0 {
            return Err(Error::input(
                name::VALVE_COMMAND,
                format!("= {} is outside -1..1", inputs.valve.command),
            ));
        }
        let (lo, hi) = (
            -self.params.cylinder.dead_length,
            self.params.cylinder.stroke + self.params.cylinder.dead_length,
        );
        if inputs.piston.position < lo || inputs.piston.position > hi {
            return Err(Error::input(
                name::PISTON_POSITION,
                format!(
                    "= {} m is outside [{lo}, {hi}] (stroke +- deadLength)",
                    inputs.piston.position
                ),
            ));
        }
        let m = inputs.piston.effective_mass;
        if m < 0.0 || (m > 0.0 && m < MIN_EFFECTIVE_MASS) {
            return Err(Error::input(
                name::PISTON_EFFECTIVE_MASS,
                format!("= {m} kg must be 0 (not connected) or at least {MIN_EFFECTIVE_MASS} kg"),
            ));
        }
        Ok(())
    }

    /// Pressure force of the current state (eq. 46 with ambient term, no friction), N.
    fn pressure_force(&self) -> f64 {
        force::pressure_force(&self.geom, &self.pressures, self.params.ambient.pressure)
    }

    /// Friction for these inputs: implicit against the admittance when a mass is given
    /// (over the last step size), else eq. 45 at the input velocity.
    fn friction(&self, inputs: &Inputs) -> FrictionSolution {
        let f = &self.params.friction;
        if inputs.piston.effective_mass > 0.0 {
            f.solve_implicit(
                self.pressure_force(),
                inputs.piston.velocity,
                inputs.piston.effective_mass,
                inputs.piston.free_acceleration,
                self.last_step,
            )
        } else {
            FrictionSolution {
                force: f.force(inputs.piston.velocity),
                velocity: inputs.piston.velocity,
                stuck: false,
            }
        }
    }

    /// Every output now, for these inputs (non-finite inputs read as 0, so never NaN), the
    /// friction solved once; the force law's time is 0: now ([`Self::force_law`]).
    pub fn outputs(&self, inputs: &Inputs) -> Outputs {
        let inputs = inputs.sanitized();
        let friction = self.friction(&inputs);
        let law = self.law_with(&inputs, &friction);
        let ode = self.ode(&inputs);
        let flows = ode.mass_flows(inputs.piston.position, &self.pressures);
        let p = &self.pressures;
        Outputs {
            rod: outputs::Rod {
                force: law.force,
                work: self.rod_work,
            },
            chamber1: outputs::Chamber1 {
                pressure: p[P1A],
                mass_flow: flows[P1A] + flows[P1C],
            },
            chamber2: outputs::Chamber2 {
                pressure: p[P2A],
                mass_flow: flows[P2A] + flows[P2C],
            },
            cushion1: outputs::Cushion1 { pressure: p[P1C] },
            cushion2: outputs::Cushion2 { pressure: p[P2C] },
            friction: outputs::Friction {
                force: friction.force,
            },
            gas: outputs::Gas {
                mass: self.masses[..STATES].iter().sum(),
            },
            supply: outputs::Supply {
                mass: self.masses[SUPPLY],
            },
            exhaust: outputs::Exhaust {
                mass: self.masses[EXHAUST],
            },
            force_law: outputs::ForceLaw {
                stiffness: law.stiffness,
                damping: law.damping,
                rate: law.rate,
                time: law.time,
                position: law.position,
                velocity: law.velocity,
                damping_band: law.damping_band,
                far_damping: law.far_damping,
            },
        }
    }

    /// `rod.force` now, for these inputs (as [`Self::outputs`] gives it).
    pub fn rod_force(&self, inputs: &Inputs) -> f64 {
        let inputs = inputs.sanitized();
        self.pressure_force() - self.friction(&inputs).force
    }

    fn ode(&self, inputs: &Inputs) -> ChamberOde<'_> {
        ChamberOde {
            params: &self.params,
            geom: &self.geom,
            flow: &self.flow,
            command: inputs.valve.command,
            x0: inputs.piston.position,
            v: inputs.piston.velocity,
            a: 0.0,
        }
    }

    /// Advance the state from t to t+h with the valve command held. Unconnected (effective
    /// mass 0), the piston moves linearly, X(t+s) = position + velocity*s; connected, along the
    /// path its load's admittance predicts under the rod force reported at the step's end
    /// ([`predicted`]). On error the state is unchanged.
    pub fn step(&mut self, inputs: &Inputs, h: f64) -> Result<(), Error> {
        self.checked_step(inputs, h, |a| {
            if inputs.piston.effective_mass > 0.0 {
                a.step_predicted(inputs, h)
            } else {
                let force = a.rod_force(inputs);
                a.advance(inputs, 0.0, force, h)
            }
        })
    }

    /// [`Self::step`] along a path the master gives: the piston at constant acceleration over
    /// the step, X(t+s) = position + velocity*s + acceleration*s²/2.
    pub fn step_accelerating(
        &mut self,
        inputs: &Inputs,
        acceleration: f64,
        h: f64,
    ) -> Result<(), Error> {
        if !acceleration.is_finite() {
            return Err(Error::InvalidArgument(format!(
                "the piston's acceleration {acceleration} is not finite"
            )));
        }
        self.checked_step(inputs, h, |a| {
            let force = a.rod_force(inputs);
            a.advance(inputs, acceleration, force, h)
        })
    }

    /// Checks the inputs and the step, moves the volumes to the given piston position
    /// ([`Self::follow`]) and runs `step`; when it fails, the pressures (and whether they
    /// followed the piston) are put back, so the state is as it was.
    fn checked_step(
        &mut self,
        inputs: &Inputs,
        h: f64,
        step: impl FnOnce(&mut Self) -> Result<(), Error>,
    ) -> Result<(), Error> {
        self.check_inputs(inputs)?;
        if !(h > 0.0 && h.is_finite()) {
            return Err(Error::InvalidArgument(format!(
                "step size {h} s must be positive and finite"
            )));
        }
        let before = (self.pressures, self.synced);
        self.follow(inputs);
        let stepped = step(self);
        if stepped.is_err() {
            (self.pressures, self.synced) = before;
        }
        stepped
    }

    /// Moves the volumes from where the last step's path ended towards the piston at
    /// `inputs.piston.position`, each at its gas mass along the polytrope `p V^n = const`: where
    /// the piston is, not where a step assumed it would be, decides the pressures (without
    /// this the gap between the two accumulates as gas compressed or expanded that never was).
    /// A path errs by about the length the piston may have gone, its own or the mean of the
    /// step's velocities times the step; a gap beyond [`PATH_GAP`] times that is a master
    /// that moved the piston (FMPy's SSP runner starts every connection at 0, so its first
    /// step puts the piston at X = 0), and only that much of it is followed.
    fn follow(&mut self, inputs: &Inputs) {
        let to = match self.path {
            Some(Path {
                start,
                end,
                velocity,
                ..
            }) => {
                let travel = 0.5 * (velocity.abs() + inputs.piston.velocity.abs()) * self.last_step;
                let bound = PATH_GAP * (end - start).abs().max(travel);
                let to = end + (inputs.piston.position - end).clamp(-bound, bound);
                if to != end {
                    self.move_volumes(end, to);
                }
                to
            }
            None => self.built_at,
        };
        self.synced = (inputs.piston.position - to).abs() <= SYNC_TOLERANCE;
    }

    /// The piston position the volumes are at (m): where the last step's path ended, or where
    /// the actuator was built.
    fn position(&self) -> f64 {
        self.path.map_or(self.built_at, |p| p.end)
    }

    /// Moves every volume's gas along its polytrope from the piston at `from` to `to`.
    fn move_volumes(&mut self, from: f64, to: f64) {
        let (assumed, _) = self.geom.volumes(from, 0.0);
        let (actual, _) = self.geom.volumes(to, 0.0);
        let n = self.params.gas.polytropic_exponent;
        for (p, (va, v)) in self.pressures.iter_mut().zip(assumed.iter().zip(actual)) {
            *p *= (va / v).powf(n);
        }
    }

    /// Integrates the pressures over `h` along the path of `acceleration`, booking the work
    /// of `rod_force` held over it. On error the state is unchanged.
    fn advance(
        &mut self,
        inputs: &Inputs,
        acceleration: f64,
        rod_force: f64,
        h: f64,
    ) -> Result<(), Error> {
        let mut y = SVector::from(self.pressures);
        let mut q = SVector::from(self.masses);
        let tol = Tolerances {
            rtol: PRESSURE_RTOL,
            atol: SVector::repeat(PRESSURE_ATOL),
            // Masses follow the pressures; supply and exhaust are plain integrals.
            atol_q: SVector::repeat(f64::INFINITY),
        };
        let report = integrate(
            &ChamberOde {
                a: acceleration,
                ..self.ode(inputs)
            },
            &tol,
            0.0,
            h,
            &mut y,
            &mut q,
            self.next_substep,
        )?;
        // A piston driven far faster than the gas can follow (some 70 m/s at the defaults)
        // overdraws the chambers.
        if !gas_is_sound(&y.into(), &q.into()) {
            return Err(Error::GasOverdrawn {
                velocity: inputs.piston.velocity,
                h,
            });
        }
        self.pressures = y.into();
        self.masses = q.into();
        let displacement = (inputs.piston.velocity + 0.5 * acceleration * h) * h;
        self.rod_work += rod_force * displacement;
        self.path = Some(Path {
            start: inputs.piston.position,
            end: inputs.piston.position + displacement,
            velocity: inputs.piston.velocity,
            model_acceleration: None,
        });
        self.last_step = h;
        self.next_substep = report.next_step;
        self.last_report = report;
        Ok(())
    }

    /// The integrator's statistics of the last step (substeps, rejections, evaluations).
    pub fn last_report(&self) -> StepReport {
        self.last_report
    }

    /// d(pressure force)/dt now (N/s) for these inputs: the pressures' rates (eq. 29 through
    /// eq. 46).
    fn pressure_force_rate(&self, inputs: &Inputs) -> f64 {
        use solvers::StiffOde;
        let mut dp = SVector::<f64, STATES>::zeros();
        let mut dq = SVector::<f64, QUADRATURES>::zeros();
        self.ode(inputs)
            .rhs(0.0, &SVector::from(self.pressures), &mut dp, &mut dq);
        let a = self.geom.face_areas();
        dp[P1A] * a[P1A] + dp[P1C] * a[P1C] - dp[P2A] * a[P2A] - dp[P2C] * a[P2C]
    }

    /// `rod.force` now as a law of the piston's motion (its time 0: now): the force at the
    /// position the volumes are at and the velocity the friction was taken at; the pneumatic
    /// spring `Σ n p A²/V` there; eq. 45's slope there, banded (fitted over [`LAW_BAND_FIT`]); and
    /// the rate of the flows alone, the piston held.
    pub fn force_law(&self, inputs: &Inputs) -> ForceLaw {
        let inputs = inputs.sanitized();
        self.law_with(&inputs, &self.friction(&inputs))
    }

    /// The force law for sanitized `inputs` with the friction solved for them.
    fn law_with(&self, inputs: &Inputs, friction: &FrictionSolution) -> ForceLaw {
        let position = self.position();
        let mut held = *inputs;
        (held.piston.position, held.piston.velocity) = (position, 0.0);
        let (damping, damping_band, far_damping) = self.damping_band(friction.velocity);
        ForceLaw {
            force: self.pressure_force() - friction.force,
            rate: self.pressure_force_rate(&held),
            time: 0.0,
            stiffness: match self.synced {
                true => self.pneumatic_stiffness(position),
                false => 0.0,
            },
            damping,
            position,
            velocity: friction.velocity,
            damping_band,
            far_damping,
        }
    }

    /// Eq. 45 about `v0` as (slope at v0, band, slope beyond): the slope beyond is the mean of
    /// eq. 45's at v0 ± [`LAW_BAND_FIT`], and the band's width makes the law's change over that
    /// span eq. 45's (its odd part). No band where eq. 45 is near linear there.
    fn damping_band(&self, v0: f64) -> (f64, f64, f64) {
        let f = &self.params.friction;
        let (d0, span) = (f.slope(v0), LAW_BAND_FIT);
        let far = 0.5 * (f.slope(v0 + span) + f.slope(v0 - span));
        if d0 <= 1.01 * far {
            return (d0, 0.0, 0.0);
        }
        let change = 0.5 * (f.force(v0 + span) - f.force(v0 - span));
        let band = ((change - far * span) / (d0 - far)).clamp(1e-9, span);
        (d0, band, far)
    }

    /// d rod_force / dt now (N/s), with the inputs held: the pressure force's rate from the
    /// pressures' (eq. 29 through eq. 46), passed through the implicit friction as it passes a
    /// change of the pressure force (unchanged when unconnected, 0 while the piston sticks).
    pub fn rod_force_rate(&self, inputs: &Inputs) -> f64 {
        let inputs = inputs.sanitized();
        let rate = self.pressure_force_rate(&inputs);
        if inputs.piston.effective_mass <= 0.0 {
            return rate;
        }
        let sol = self.friction(&inputs);
        if sol.stuck {
            return 0.0;
        }
        let fprime = self.params.friction.slope(sol.velocity);
        let stiffness = inputs.piston.effective_mass / self.last_step;
        rate * stiffness / (stiffness + fprime)
    }

    /// d rod_force / d input, for command, position, velocity, effective_mass,
    /// free_acceleration. The pressure force depends on the state only, so the command and
    /// position partials are 0; the others come from the friction solution. Unconnected
    /// (mass 0), the velocity partial is `-F_dv'(v)` (at rest its one-sided limit), and the
    /// mass partial is reported as 0 (the implicit model is not continuous at mass 0).
    pub fn rod_force_partials(&self, inputs: &Inputs) -> [f64; 5] {
        let inputs = inputs.sanitized();
        let f = &self.params.friction;
        if inputs.piston.effective_mass > 0.0 {
            let sol = self.friction(&inputs);
            let [dv, dm, da] = f.implicit_partials(
                &sol,
                inputs.piston.velocity,
                inputs.piston.effective_mass,
                inputs.piston.free_acceleration,
                self.last_step,
            );
            [0.0, 0.0, -dv, -dm, -da]
        } else {
            [0.0, 0.0, -f.slope(inputs.piston.velocity), 0.0, 0.0]
        }
    }
}

/// Positive pressures and finite masses. The masses are quadratures outside the error
/// control, bookkeeping of the flows: exact in their balance with supply and exhaust, not
/// each kept positive (a volume that nearly vanishes in a cushion at the end of the stroke, or
/// a master that moves the piston by leaps, can take one below zero).
fn gas_is_sound(pressures: &[f64; STATES], masses: &[f64; QUADRATURES]) -> bool {
    pressures.iter().all(|&p| p > 0.0 && p.is_finite()) && masses.iter().all(|m| m.is_finite())
}
