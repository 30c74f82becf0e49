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
use interface::vr;
use physics::actuator::DEFAULT_FRICTION_STEP;
use serde::{Deserialize, Serialize};

/// Variable table, value references and GUID, generated from
/// `modelDescription/SpringDamperActuator.toml`.
pub mod interface {
    include!(concat!(env!("OUT_DIR"), "/SpringDamperActuator.rs"));
}

pub fn info() -> &'static ModelInfo {
    &interface::INFO
}

/// The spring-damper: its parameters, the work done and the last step size.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SpringDamper {
    /// `initial.force` F0 (N).
    preload: f64,
    /// `command.gain` g (N).
    gain: f64,
    /// `spring.stiffness` k (N/m).
    stiffness: f64,
    /// `spring.restPosition` X_r (m).
    rest_position: f64,
    /// `damper.damping` c (N·s/m).
    damping: f64,
    /// ∫ rod.force · v dt (J).
    rod_work: f64,
    /// Length of the interval the next force acts on (s): the last step's.
    last_step: f64,
}

impl SpringDamper {
    fn new(values: &Values) -> Self {
        SpringDamper {
            preload: values.get(vr::INITIAL_FORCE),
            gain: values.get(vr::COMMAND_GAIN),
            stiffness: values.get(vr::SPRING_STIFFNESS),
            rest_position: values.get(vr::SPRING_REST_POSITION),
            damping: values.get(vr::DAMPER_DAMPING),
            rod_work: 0.0,
            last_step: DEFAULT_FRICTION_STEP,
        }
    }

    /// The spring's part of the force at the command and position in `values` (N).
    fn spring(&self, values: &Values) -> f64 {
        let x = values.get(vr::PISTON_POSITION);
        self.preload + self.gain * values.get(vr::VALVE_COMMAND)
            - self.stiffness * (x - self.rest_position)
    }

    /// The rod force for the inputs in `values`, the damper implicit against the admittance.
    pub fn rod_force(&self, values: &Values) -> f64 {
        let v = values.get(vr::PISTON_VELOCITY);
        let spring = self.spring(values);
        let mass = values.get(vr::PISTON_EFFECTIVE_MASS);
        if mass > 0.0 {
            // (spring - d (v + h a0)) / (1 + k), k = d h / m, written with w = k / (1 + k) so
            // that it stays finite for any step (w = 1 at k = inf, 0 at k = 0).
            let a0 = values.get(vr::PISTON_FREE_ACCELERATION);
            let w = 1.0 / (1.0 + mass / (self.damping * self.last_step));
            (spring - self.damping * v) * (1.0 - w) - mass * a0 * w
        } else {
            spring - self.damping * v
        }
    }

    /// rod.force, its law at `time` (this model's law exactly: the spring and the damper about
    /// the piston given, the velocity the force belongs to) and rod.work.
    fn write(&self, values: &mut Values, time: f64) {
        let force = self.rod_force(values);
        let spring = self.spring(values);
        let velocity = match self.damping > 0.0 {
            true => (spring - force) / self.damping,
            false => values.get(vr::PISTON_VELOCITY),
        };
        for (r, x) in [
            (vr::ROD_FORCE, force),
            (vr::FORCE_LAW_STIFFNESS, self.stiffness),
            (vr::FORCE_LAW_DAMPING, self.damping),
            (vr::FORCE_LAW_RATE, 0.0),
            (vr::FORCE_LAW_TIME, time),
            (vr::FORCE_LAW_POSITION, values.get(vr::PISTON_POSITION)),
            (vr::FORCE_LAW_VELOCITY, velocity),
            (vr::FORCE_LAW_DAMPING_BAND, 0.0),
            (vr::FORCE_LAW_FAR_DAMPING, 0.0),
            (vr::ROD_WORK, self.rod_work),
        ] {
            values.set(r, x);
        }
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
        let force = next.rod_force(values);
        next.rod_work += force * values.get(vr::PISTON_VELOCITY) * h;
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
        let (k, c, g, xr) = (
            model.stiffness,
            model.damping,
            model.gain,
            model.rest_position,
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
        let spring = -0.3 * model.gain - model.stiffness * (0.04 - model.rest_position);
        assert!((force - (spring - model.damping * v_end)).abs() < 1e-9);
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
