//! The SpringDamperActuator FMU: a linear spring and viscous damper in place of the pneumatic
//! actuator. It declares the actuator contract's inputs and `rod.force` (interface.md,
//! "PneumaticActuator") and nothing of the pneumatics, to show that any model honouring the
//! contract drives the FlexibleArm unchanged (the system file `SpringDamperSystem.ssp`).
//!
//! rod.force = F0 + g·u − k·(X − X_r) − c·v_end, where v_end is the piston velocity at the end of
//! the interval the force acts on. With the arm's admittance connected (m > 0), the arm will
//! accelerate the piston by a0 + F/m over that interval h, so v_end = v + h·(a0 + F/m), solved
//! for F in closed form; with m = 0 it is the velocity given (the contract's fallback).

use fmi_export::{Context, Model, ModelError, ModelInfo, StepError, Values};
use interface::{inputs, parameters, types, write_outputs};
use physics::actuator::DEFAULT_FRICTION_STEP;
use serde::{Deserialize, Serialize};

/// Variable table, value references and GUID, generated from
/// `modelDescription/SpringDamperActuator.toml`, with its types and their conversion.
pub mod interface {
    /// The model's parameters, inputs and outputs, generated from its declaration.
    pub mod types {
        include!(concat!(env!("OUT_DIR"), "/types_SpringDamperActuator.rs"));
    }
    include!(concat!(env!("OUT_DIR"), "/SpringDamperActuator.rs"));
    include!(concat!(env!("OUT_DIR"), "/SpringDamperActuator.convert.rs"));
}

pub fn info() -> &'static ModelInfo {
    &interface::INFO
}

/// The spring-damper: its parameters, the work done and the last step size.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SpringDamper {
    /// F0 `initial.force`, g `command.gain`, k `spring.stiffness`, X_r `spring.restPosition`,
    /// c `damper.damping`.
    p: types::Parameters,
    /// ∫ rod.force · v dt (J).
    rod_work: f64,
    /// Length of the interval the next force acts on (s): the last step's.
    last_step: f64,
}

impl SpringDamper {
    fn new(values: &Values) -> Self {
        SpringDamper {
            p: parameters(values),
            rod_work: 0.0,
            last_step: DEFAULT_FRICTION_STEP,
        }
    }

    /// The spring's part of the force at the command and position of `i` (N).
    fn spring(&self, i: &types::Inputs) -> f64 {
        let p = &self.p;
        p.initial.force + p.command.gain * i.valve.command
            - p.spring.stiffness * (i.piston.position - p.spring.rest_position)
    }

    /// The rod force for the inputs `i`, the damper implicit against the admittance.
    pub fn rod_force(&self, i: &types::Inputs) -> f64 {
        let (v, c) = (i.piston.velocity, self.p.damper.damping);
        let spring = self.spring(i);
        let mass = i.piston.effective_mass;
        if mass > 0.0 {
            // (spring - d (v + h a0)) / (1 + k), k = d h / m, written with w = k / (1 + k) so
            // that it stays finite for any step (w = 1 at k = inf, 0 at k = 0).
            let a0 = i.piston.free_acceleration;
            let w = 1.0 / (1.0 + mass / (c * self.last_step));
            (spring - c * v) * (1.0 - w) - mass * a0 * w
        } else {
            spring - c * v
        }
    }

    /// rod.force, its law at `time` (this model's law exactly: the spring and the damper about
    /// the piston given, the velocity the force belongs to) and rod.work.
    fn outputs(&self, i: &types::Inputs, time: f64) -> types::Outputs {
        let force = self.rod_force(i);
        let damping = self.p.damper.damping;
        let velocity = match damping > 0.0 {
            true => (self.spring(i) - force) / damping,
            false => i.piston.velocity,
        };
        types::Outputs {
            rod: types::outputs::Rod {
                force,
                work: self.rod_work,
            },
            force_law: types::outputs::ForceLaw {
                stiffness: self.p.spring.stiffness,
                damping,
                damping_band: 0.0,
                far_damping: 0.0,
                rate: 0.0,
                time,
                position: i.piston.position,
                velocity,
            },
        }
    }

    fn write(&self, values: &mut Values, time: f64) {
        write_outputs(values, &self.outputs(&inputs(values), time));
    }
}

impl Model for SpringDamper {
    fn info() -> &'static ModelInfo {
        info()
    }

    fn initialize(values: &mut Values, ctx: &Context) -> Result<Self, ModelError> {
        let model = SpringDamper::new(values);
        model.write(values, ctx.time());
        Ok(model)
    }

    fn update_outputs(&mut self, values: &mut Values, ctx: &Context) -> Result<(), ModelError> {
        self.write(values, ctx.time());
        Ok(())
    }

    /// The force acts over the step with the inputs at `t` held, as the master holds them.
    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        _ctx: &Context,
    ) -> Result<(), StepError> {
        let mut next = self.clone();
        next.last_step = h;
        let i = inputs(values);
        next.rod_work += next.rod_force(&i) * i.piston.velocity * h;
        if !next.rod_work.is_finite() {
            return Err(StepError::discard(
                t,
                format!("rod.work would overflow over a step of {h:?} s"),
            ));
        }
        *self = next;
        self.write(values, t + h);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use interface::vr;

    fn values(command: f64, x: f64, v: f64, mass: f64, a0: f64) -> Values {
        let mut values = Values::from_starts(info());
        for (r, value) in [
            (vr::VALVE_COMMAND, command),
            (vr::PISTON_POSITION, x),
            (vr::PISTON_VELOCITY, v),
            (vr::PISTON_EFFECTIVE_MASS, mass),
            (vr::PISTON_FREE_ACCELERATION, a0),
        ] {
            values.set(r, value);
        }
        values
    }

    #[test]
    fn without_admittance_the_force_is_the_spring_damper_law() {
        let mut vals = values(0.5, 0.06, 0.2, 0.0, 3.0);
        let model = SpringDamper::initialize(&mut vals, &Context::detached(0.0)).unwrap();
        let p = &model.p;
        let (k, c, g, xr) = (
            p.spring.stiffness,
            p.damper.damping,
            p.command.gain,
            p.spring.rest_position,
        );
        let expected = 0.5 * g - k * (0.06 - xr) - c * 0.2;
        assert!((vals.get(vr::ROD_FORCE) - expected).abs() < 1e-12);
    }

    /// The implicit force is the one whose own effect on the piston over the step gives the
    /// velocity the damper sees: F = spring − c·(v + h·(a0 + F/m)).
    #[test]
    fn with_admittance_the_force_is_consistent_with_the_velocity_it_produces() {
        let (v, mass, a0) = (0.1, 4.0, -2.0);
        let mut vals = values(-0.3, 0.04, v, mass, a0);
        let model = SpringDamper::initialize(&mut vals, &Context::detached(0.0)).unwrap();
        let force = vals.get(vr::ROD_FORCE);
        let v_end = v + model.last_step * (a0 + force / mass);
        let p = &model.p;
        let spring = -0.3 * p.command.gain - p.spring.stiffness * (0.04 - p.spring.rest_position);
        assert!((force - (spring - p.damper.damping * v_end)).abs() < 1e-9);
    }

    #[test]
    fn the_work_integrates_force_times_velocity() {
        let mut vals = values(1.0, 0.051, 0.05, 0.0, 0.0);
        let mut model = SpringDamper::initialize(&mut vals, &Context::detached(0.0)).unwrap();
        let force = vals.get(vr::ROD_FORCE);
        let h = 0.002;
        for i in 0..10 {
            model
                .do_step(&mut vals, i as f64 * h, h, &Context::detached(i as f64 * h))
                .unwrap();
        }
        assert!((vals.get(vr::ROD_WORK) - force * 0.05 * 10.0 * h).abs() < 1e-12);
    }
}
