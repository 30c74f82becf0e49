//! The FlexibleArm FMU: the exporter's view of [`FlexibleArm`].

use fmi_export::{Context, Model, ModelError, ModelInfo, StepError, Values};
use interface::vr;
use physics::arm::model::FlexibleArm;
use physics::force_law::ForceLaw;
use physics::Error;

use serde::{Deserialize, Serialize};

/// Variable table, value references and GUID, and the conversions between the FMI values and
/// the arm's types, generated from `modelDescription/FlexibleArm.toml`.
#[allow(clippy::approx_constant)] // the start values are the declared decimals, not constants
pub mod interface {
    pub use physics::arm::types;
    include!(concat!(env!("OUT_DIR"), "/FlexibleArm.rs"));
    include!(concat!(env!("OUT_DIR"), "/FlexibleArm.convert.rs"));
}

pub fn info() -> &'static ModelInfo {
    &interface::INFO
}

/// The rod force law the inputs give, its time counted from `now` (the communication point).
fn law(values: &Values, now: f64) -> ForceLaw {
    ForceLaw::from(&interface::inputs(values)).shifted(-now)
}

/// The arm as an FMU model, with the rod force's rate over the next step
/// (`fmi2SetRealInputDerivatives`, 0 unless set for that step) and the rod forces of the last
/// steps (diagnostics only: not in the FMU state).
#[derive(Clone, Serialize, Deserialize)]
pub struct FlexibleArmFmu(FlexibleArm, f64, #[serde(skip)] ForceWatch);

/// Steps of rod force that [`ForceWatch`] looks back over.
const WATCHED: usize = 8;

/// The rod forces given at the last [`WATCHED`] steps, to tell a master's exchange that
/// diverged from a force the arm cannot follow when a step must be discarded. An explicit
/// exchange with a spring too stiff for its macro step makes the force swing back and forth
/// from step to step, ever wider, until it drives the arm out of its model's range (measured
/// on the paper's experiment without the admittance ports: Gauss-Seidel from 4 ms, Jacobi
/// from 2 ms, within 2 to 140 steps).
#[derive(Clone, Debug, Default)]
struct ForceWatch {
    forces: [f64; WATCHED],
    seen: usize,
}

impl ForceWatch {
    fn push(&mut self, force: f64) {
        self.forces.rotate_left(1);
        self.forces[WATCHED - 1] = force;
        self.seen += 1;
    }

    /// The diagnosis when at least three forces were given and their step-to-step change
    /// reversed at a third or more of the watched steps.
    fn divergence(&self, h: f64) -> Option<String> {
        let n = self.seen.min(WATCHED);
        let forces = &self.forces[WATCHED - n..];
        let reversals = forces
            .windows(3)
            .filter(|f| (f[1] - f[0]) * (f[2] - f[1]) < 0.0)
            .count();
        if n < 3 || 3 * reversals < n - 2 {
            return None;
        }
        let (lo, hi) = forces
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &f| {
                (lo.min(f), hi.max(f))
            });
        Some(format!(
            "; the rod force given reversed its change at {reversals} of its last {} steps \
             (between {lo:.0} and {hi:.0} N): a force that swings so from step to step is \
             a master's exchange with the actuator that diverged at this macro step ({h} s) and \
             drove the arm there. Take shorter macro steps, or, where the actuator is not given \
             them, connect the arm's piston.effectiveMass and piston.freeAcceleration to it \
             (the contract's admittance ports)",
            n - 2
        ))
    }
}

impl Model for FlexibleArmFmu {
    fn info() -> &'static ModelInfo {
        info()
    }

    /// A tolerance the master set that is tighter than `solver.relativeTolerance` is used
    /// instead (down to the parameter's declared minimum).
    fn initialize(values: &mut Values, ctx: &Context) -> Result<Self, ModelError> {
        let mut params = interface::parameters(values);
        if let Some(tol) = ctx.experiment().tolerance {
            // The tightest the arm takes is the declared minimum of solver.relativeTolerance.
            let floor = info()
                .variable(vr::SOLVER_RELATIVE_TOLERANCE)
                .and_then(|v| v.min);
            let own = &mut params.solver.relative_tolerance;
            *own = own.min(tol.max(floor.unwrap_or(0.0)));
        }
        let tolerance = params.solver.relative_tolerance;
        let arm = FlexibleArm::new(params).map_err(ModelError::new)?;
        ctx.info(&format!(
            "FlexibleArm: natural frequencies {:.2?} Hz (base locked), static rod force {:.1} N, relative tolerance {:e}",
            &arm.natural_frequencies_hz()[..params.arm.modes.max(0) as usize],
            arm.static_force(),
            tolerance,
        ));
        interface::write_outputs(values, &arm.outputs(arm.force_by(&law(values, ctx.time()))));
        Ok(FlexibleArmFmu(arm, 0.0, ForceWatch::default()))
    }

    fn validate(&self, fresh: &Self) -> Result<(), ModelError> {
        self.0.check_against(&fresh.0).map_err(ModelError::new)
    }

    /// The outputs with the rod force the inputs' law gives at the arm's piston now.
    fn update_outputs(&mut self, values: &mut Values, ctx: &Context) -> Result<(), ModelError> {
        let force = self.0.force_by(&law(values, ctx.time()));
        interface::write_outputs(values, &self.0.outputs(force));
        Ok(())
    }

    /// First order: piston.position → piston.velocity → piston.acceleration, base.angle →
    /// base.angularVelocity (the outputs themselves, exact at the current point).
    fn output_derivative(&self, values: &Values, output: u32, order: u32) -> Option<f64> {
        let rate = match output {
            vr::PISTON_POSITION => vr::PISTON_VELOCITY,
            vr::PISTON_VELOCITY => vr::PISTON_ACCELERATION,
            vr::BASE_ANGLE => vr::BASE_ANGULAR_VELOCITY,
            _ => return None,
        };
        (order == 1).then(|| values.get(rate))
    }

    /// d rod.force/dt (order 1) only: the force is linear over the next step.
    fn set_input_derivative(
        &mut self,
        input: u32,
        order: u32,
        value: f64,
    ) -> Result<(), ModelError> {
        if input != vr::ROD_FORCE || order != 1 {
            return Err("FlexibleArm interpolates rod.force to first order only".into());
        }
        self.1 = value;
        Ok(())
    }

    /// The rod force follows the inputs' law (and the rate of `fmi2SetRealInputDerivatives`, if
    /// set) over the step; the outputs are written with the force reached. On a discard the arm
    /// is at the time it reached, its outputs written there.
    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        _ctx: &Context,
    ) -> Result<(), StepError> {
        let mut law = law(values, t);
        self.2.push(law.force);
        // d rod.force/dt from the step's start, folded into the law's rate about its own time.
        let rate = std::mem::take(&mut self.1);
        law.force += rate * law.time;
        law.rate += rate;
        let start = self.0.time();
        let reached = match self.0.step_law(law, h) {
            Ok(()) => Ok(()),
            Err(Error::Stopped { reached, reason }) => Err((reached, reason)),
            Err(e) => return Err(ModelError::new(e).into()),
        };
        interface::write_outputs(values, &self.0.outputs(self.0.held_force()));
        reached.map_err(|(reached, reason)| {
            let reached = t + (reached - start);
            match self.2.divergence(h) {
                None => StepError::discard(reached, reason),
                Some(diagnosis) => StepError::discard(
                    reached,
                    Diverging {
                        source: *reason,
                        diagnosis,
                    },
                ),
            }
        })
    }
}

/// A stopped step of the arm with the diagnosis of a diverging coupling after the physics'
/// text, the physics' error kept beneath.
#[derive(Debug)]
struct Diverging {
    source: Error,
    diagnosis: String,
}

impl std::fmt::Display for Diverging {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}{}", self.source, self.diagnosis)
    }
}

impl std::error::Error for Diverging {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        Some(&self.source)
    }
}
