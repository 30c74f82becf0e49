//! The FlexibleArm model: bar, base, driving mechanism and end stops integrated together as
//! one GGL system (paper eqs. 22–25) by the Radau IIA solver, with the rod force as input.
//! Plain Rust; the FMI layer wraps it.

use super::equations::{BASE, FIRST_MODE, FRAME};
use super::initial::start;
use super::mechanism::Mechanism;
use super::outputs::Probes;
use super::params::MAX_MODES;
use super::system::{ArmSystem, EndStops, Linkage, Response, MAX_DIM};
use super::types::{name, outputs, Inputs, Outputs, Parameters};
use super::FlexibleBar;
use crate::error::Error;
use crate::force_law::ForceLaw;
use nalgebra::DVector;
use serde::{Deserialize, Serialize};
use solvers::ggl::{GglSolver, GglSystem, Tolerances};
use solvers::Stats;

/// `piston.effectiveMass` with `base.locked` (kg): the piston cannot move, so 1/(dXddot/dF) is
/// infinite; a finite stand-in keeps the actuator's implicit friction solve well defined and
/// makes its velocity change per step vanish (1e12 kg against a few kg when free).
pub const LOCKED_EFFECTIVE_MASS: f64 = 1e12;
/// Absolute tolerance per unit of relative tolerance, in the coordinates' units (rad, m): 1e-3
/// is the smallest size of interest of q_r (mm) and of the angles (mrad). The velocities' are
/// this times their frequencies ([`ArmSystem`]'s `velocity_scales`).
const ABSOLUTE_SCALE: f64 = 1e-3;

/// Checks what the component constructors do not: gauges, initial position, tolerance
/// (`solver.relativeTolerance`, or the master's if tighter; the absolute tolerance is
/// `ABSOLUTE_SCALE` of it in rad and m).
fn validate(p: &Parameters) -> Result<(), Error> {
    let length = p.arm.length;
    for (i, &x) in p.gauge.position.iter().enumerate() {
        if !(x.is_finite() && (0.0..=length).contains(&x)) {
            return Err(Error::InvalidParameter {
                name: name::GAUGE_POSITION,
                index: Some(i + 1),
                reason: format!(
                    "must lie on the arm, 0…{} = {length} m, got {x}",
                    name::ARM_LENGTH
                ),
            });
        }
    }
    let (x0, stroke) = (p.initial.piston_position, p.cylinder.stroke);
    if !(x0.is_finite() && (0.0..=stroke).contains(&x0)) {
        return Err(Error::parameter(
            name::INITIAL_PISTON_POSITION,
            format!("must lie in the stroke, 0…{stroke} m, got {x0}"),
        ));
    }
    let tolerance = p.solver.relative_tolerance;
    if !(tolerance.is_finite() && tolerance > 0.0 && tolerance < 1.0) {
        return Err(Error::parameter(
            "tolerance",
            format!("(solver relative tolerance) must be in (0, 1), got {tolerance}"),
        ));
    }
    Ok(())
}

impl From<&Inputs> for ForceLaw {
    /// The rod force law the inputs give, its `time` as given (the caller counts it from the
    /// step's start).
    fn from(i: &Inputs) -> Self {
        let law = &i.force_law;
        ForceLaw {
            force: i.rod.force,
            rate: law.rate,
            time: law.time,
            stiffness: law.stiffness,
            damping: law.damping,
            position: law.position,
            velocity: law.velocity,
            damping_band: law.damping_band,
            far_damping: law.far_damping,
        }
    }
}

/// The arm at its current time and state; `step` moves it, `outputs` reads it.
#[derive(Clone, Serialize, Deserialize)]
pub struct FlexibleArm {
    system: ArmSystem,
    solver: GglSolver,
    probes: Probes,
    tolerances: Tolerances,
    static_force: f64,
    /// The linkage and the constrained response at the current state.
    linkage: Linkage,
    response: Response,
    /// Energy dissipated before the current solver was started (J).
    dissipated_before: f64,
    rod_work: f64,
}

/// Bar, mechanism and end stops from the parameters, with θ6 held at the initial piston
/// position when `base.locked`: the constrained system both the FMU and the monolithic
/// reference integrate.
pub fn assemble(p: &Parameters) -> Result<ArmSystem, Error> {
    let bar = FlexibleBar::new(p)?;
    let stroke = p.cylinder.stroke;
    let mechanism = Mechanism::new(p.mechanism, stroke)?.with_gravity(p.gravity)?;
    let stops = EndStops::new(stroke, p.end_stop.stiffness, p.end_stop.damping)?;
    let locked = match p.base.locked {
        true => Some(mechanism.theta6_at(p.initial.piston_position)?),
        false => None,
    };
    Ok(ArmSystem::new(bar, mechanism, stops, locked))
}

impl FlexibleArm {
    /// Validates every parameter and sets up the initial state at t = 0.
    pub fn new(params: Parameters) -> Result<Self, Error> {
        let mut system = assemble(&params)?;
        validate(&params)?;
        let theta6_0 = system.mechanism.theta6_at(params.initial.piston_position)?;
        let probes = Probes::new(&system.bar, &params.gauge.position);
        let initial = start(&mut system, theta6_0, params.initial.state)?;
        let tolerance = params.solver.relative_tolerance;
        let tolerances = Tolerances {
            rtol: tolerance,
            atol: tolerance * ABSOLUTE_SCALE,
        };
        let q0 = DVector::from_vec(initial.q);
        let z0 = DVector::zeros(q0.len());
        system.set_contact_frequency(&q0);
        let solver = GglSolver::new(&mut system, 0.0, q0, z0, tolerances)?;
        let mut arm = Self {
            system,
            solver,
            probes,
            tolerances,
            static_force: initial.static_force,
            linkage: Linkage::default(),
            response: Response::default(),
            dissipated_before: 0.0,
            rod_work: 0.0,
        };
        arm.refresh()?;
        Ok(arm)
    }

    /// Checks an arm decoded from an FMU state against `fresh`, the arm its parameters build:
    /// the same constants, solver layout and tolerances (the state may differ).
    pub fn check_against(&self, fresh: &FlexibleArm) -> Result<(), Error> {
        let constants = |a: &FlexibleArm| -> Result<_, Error> {
            let fixed = (
                &a.probes,
                a.tolerances,
                a.static_force,
                a.solver.tolerances(),
            );
            Ok((
                a.system.constants()?,
                postcard::to_allocvec(&fixed)?,
                a.solver.layout(),
            ))
        };
        if constants(self)? != constants(fresh)? {
            return Err(Error::StateMismatch(
                "the arm's constants differ from those its parameters give",
            ));
        }
        Ok(())
    }

    /// `rod.staticForce` (N): the rod force that holds the static equilibrium at
    /// `initial.pistonPosition` (also with the base locked, and for `undeformed`).
    pub fn static_force(&self) -> f64 {
        self.static_force
    }

    /// `arm.naturalFrequency[1…8]` (Hz), base locked; 0 above `arm.modes`.
    pub fn natural_frequencies_hz(&self) -> [f64; MAX_MODES] {
        self.system.bar.locked.frequencies_hz()
    }

    /// Time (s) since the start.
    pub fn time(&self) -> f64 {
        self.solver.t()
    }

    /// Work counters of the solver since the start (or since the last failed step, or since the
    /// FMU state it was deserialized from: they are not part of the solver's state).
    pub fn solver_stats(&self) -> Stats {
        self.solver.stats()
    }

    /// Integrates over [t, t + h] with the rod force held at `rod_force`. Where the solver
    /// cannot go on, [`Error::Stopped`]: the arm stays at the last internal step the solver
    /// accepted (a consistent state, `reached`), or at the step's start. On any other error
    /// (bad arguments) the state is the one before the call.
    pub fn step(&mut self, rod_force: f64, h: f64) -> Result<(), Error> {
        self.step_law(ForceLaw::held(rod_force), h)
    }

    /// [`Self::step`] with the rod force by `law` over the step (its `time` counted from the
    /// step's start): linear in time and in the piston's position and velocity, which the solver
    /// treats implicitly. Afterwards the arm holds the force the law gave at the step's end.
    pub fn step_law(&mut self, law: ForceLaw, h: f64) -> Result<(), Error> {
        law.check_finite()?;
        if !(h.is_finite() && h > 0.0) {
            return Err(Error::InvalidArgument(format!(
                "step size must be finite and positive, got {h}"
            )));
        }
        let saved = Saved::take(self);
        let start_force = self.force_by(&law);
        self.system.law = law.shifted(self.solver.t());
        let t_end = self.solver.t() + h;
        let advanced = self.solver.advance_to(&mut self.system, t_end);
        let end_force = self.force_now();
        let result = advanced.map_err(Error::from).and_then(|()| {
            self.system.law = ForceLaw::held(end_force);
            self.refresh()
        });
        if let Err(e) = result {
            let reason = Error::Arm {
                source: Box::new(e),
                indefinite_at: self.indefinite_at(),
            };
            let reached = self.stop_early(&saved)?;
            self.rod_work += start_force * (self.linkage.x - saved.linkage.x);
            return Err(Error::Stopped {
                reached,
                reason: Box::new(reason),
            });
        }
        let mean_force = 0.5 * (start_force + end_force);
        self.rod_work += mean_force * (self.linkage.x - saved.linkage.x);
        Ok(())
    }

    /// The rod force the arm holds between steps (N): the one its last step ended with.
    pub fn held_force(&self) -> f64 {
        self.system.law.force
    }

    /// The piston's position (m) and velocity (m/s) now.
    fn piston(&self) -> (f64, f64) {
        let l = &self.linkage;
        (l.x, l.dx * self.solver.z()[BASE])
    }

    /// The rod force `law` gives now (its `time` counted from now).
    pub fn force_by(&self, law: &ForceLaw) -> f64 {
        let (x, v) = self.piston();
        law.at(0.0, x, v)
    }

    /// The rod force the system's law gives at the solver's state.
    fn force_now(&mut self) -> f64 {
        let (t, q6, w6) = (
            self.solver.t(),
            self.solver.q()[BASE],
            self.solver.z()[BASE],
        );
        match self.system.linkage(q6) {
            Ok(l) => self.system.law.at(t, l.x, l.dx * w6),
            Err(_) => f64::NAN,
        }
    }

    /// After a failed solver call: a fresh solver at the last internal step the solver
    /// accepted, when that lies past the step's start and its constrained response is
    /// well defined, else back at the start. Returns the time the arm is at.
    fn stop_early(&mut self, start: &Saved) -> Result<f64, Error> {
        let mut reached = Saved::take(self);
        reached.law = ForceLaw::held(self.force_now());
        let sound = reached.t > start.t
            && self.inertia_is_positive()
            && reached.restore(self).and_then(|()| self.refresh()).is_ok();
        if sound {
            return Ok(reached.t);
        }
        start.restore(self)?;
        Ok(start.t)
    }

    /// Whether M(q) at the solver's state is positive definite (Cholesky succeeds).
    fn inertia_is_positive(&mut self) -> bool {
        let n = self.solver.q().len();
        let mut m = nalgebra::DMatrix::zeros(n, n);
        self.system.mass_matrix(self.solver.q(), &mut m);
        m.cholesky().is_some()
    }

    /// Why the solver may have stopped, when the state shows it: the modal coordinates q_r
    /// where the inertia matrix M(q) is no longer positive definite.
    fn indefinite_at(&mut self) -> Option<Vec<f64>> {
        if self.inertia_is_positive() {
            return None;
        }
        Some(self.solver.q().as_slice()[FIRST_MODE..].to_vec())
    }

    /// Linkage and constrained response at the solver's current state.
    fn refresh(&mut self) -> Result<(), Error> {
        self.linkage = self.system.linkage(self.solver.q()[BASE])?;
        self.response = self.system.response(&mut self.solver)?;
        Ok(())
    }

    /// Energy dissipated since t = 0 (J).
    fn dissipated(&self) -> f64 {
        self.dissipated_before + self.solver.quadratures()[0]
    }

    /// Every output at the current state, for this rod force (only the accelerations and the
    /// clamp torque depend on it).
    pub fn outputs(&self, rod_force: f64) -> Outputs {
        let (q, z) = (self.solver.q().as_slice(), self.solver.z().as_slice());
        let n = q.len();
        let r = &self.response;
        let mut zdot = [0.0; MAX_DIM];
        for (i, a) in zdot.iter_mut().enumerate().take(n) {
            *a = r.acceleration(i, rod_force);
        }
        let l = &self.linkage;
        let w6 = z[BASE];
        let locked = self.system.locked_theta6.is_some();
        let piston_acceleration = |a6: f64| {
            if locked {
                0.0
            } else {
                l.dx * a6 + l.d2x * w6 * w6
            }
        };
        let (kinetic, potential) = self.system.energies(q, z, l);
        let bar = &self.system.bar;
        Outputs {
            piston: outputs::Piston {
                position: l.x,
                velocity: l.dx * w6,
                acceleration: piston_acceleration(zdot[BASE]),
                effective_mass: if locked {
                    LOCKED_EFFECTIVE_MASS
                } else {
                    1.0 / (l.dx * r.per_newton[BASE])
                },
                free_acceleration: piston_acceleration(r.free[BASE]),
            },
            base: outputs::Base {
                angle: q[BASE],
                angular_velocity: w6,
            },
            arm: outputs::Arm {
                angle: q[BASE] + bar.params.base.attachment_angle,
                q: std::array::from_fn(|i| q.get(FIRST_MODE + i).copied().unwrap_or(0.0)),
                natural_frequency: self.natural_frequencies_hz(),
            },
            frame: outputs::Frame { angle: q[FRAME] },
            tip: outputs::Tip {
                deflection: self.probes.tip_deflection(q),
                deflection_from_root: bar.tip_deflection_from_root(q),
                acceleration: self.probes.tip_acceleration(q, z, &zdot[..n]),
            },
            strain: self.probes.strains(q),
            clamp: outputs::Clamp {
                torque: -r.multiplier(0, rod_force),
            },
            constraint: outputs::Constraint {
                residual: bar.constraint.residual(q),
            },
            energy: outputs::Energy {
                kinetic,
                potential,
                dissipated: self.dissipated(),
            },
            rod: outputs::Rod {
                work: self.rod_work,
                static_force: self.static_force,
            },
        }
    }
}

/// What `step` needs to undo a failed call: the solver restarts from (t, q, z).
struct Saved {
    t: f64,
    q: [f64; MAX_DIM],
    z: [f64; MAX_DIM],
    dissipated: f64,
    law: ForceLaw,
    linkage: Linkage,
    response: Response,
}

impl Saved {
    fn take(arm: &FlexibleArm) -> Self {
        let mut s = Self {
            t: arm.solver.t(),
            q: [0.0; MAX_DIM],
            z: [0.0; MAX_DIM],
            dissipated: arm.dissipated(),
            law: arm.system.law,
            linkage: arm.linkage,
            response: arm.response,
        };
        let n = arm.solver.q().len();
        s.q[..n].copy_from_slice(arm.solver.q().as_slice());
        s.z[..n].copy_from_slice(arm.solver.z().as_slice());
        s
    }

    /// A fresh solver at the saved state (rare: only after a failed step).
    fn restore(&self, arm: &mut FlexibleArm) -> Result<(), Error> {
        let n = arm.solver.q().len();
        arm.system.law = self.law;
        let q = DVector::from_column_slice(&self.q[..n]);
        let z = DVector::from_column_slice(&self.z[..n]);
        arm.solver = GglSolver::new(&mut arm.system, self.t, q, z, arm.tolerances)?;
        arm.dissipated_before = self.dissipated;
        arm.linkage = self.linkage;
        arm.response = self.response;
        Ok(())
    }
}

#[cfg(test)]
mod robustness;
#[cfg(test)]
mod tests;
