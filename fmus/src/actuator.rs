//! The PneumaticActuator FMU: the exporter's view of [`Actuator`].

use fmi_export::{Context, Model, ModelError, ModelInfo, StepError, Values};
use interface::vr;
use physics::actuator::{Actuator, ActuatorParams, FrictionParams, Inputs, Outputs};
use physics::force_law::ForceLaw;

use serde::{Deserialize, Serialize};

/// Variable table, value references and GUID, generated from `modelDescription/PneumaticActuator.toml`.
#[allow(clippy::approx_constant)] // the start values are the declared decimals, not constants
pub mod interface {
    include!(concat!(env!("OUT_DIR"), "/PneumaticActuator.rs"));
}

pub fn info() -> &'static ModelInfo {
    &interface::INFO
}

/// The parameters as set in `values` (the declaration's start values are the defaults).
pub fn params(values: &Values) -> ActuatorParams {
    let p = |r| values.get(r);
    ActuatorParams {
        bore: p(vr::CYLINDER_BORE),
        rod_diameter: p(vr::CYLINDER_ROD_DIAMETER),
        stroke: p(vr::CYLINDER_STROKE),
        dead_length: p(vr::CYLINDER_DEAD_LENGTH),
        cushion_length: p(vr::CUSHION_LENGTH),
        cushion_diameter: p(vr::CUSHION_DIAMETER),
        cushion_effective_area: p(vr::CUSHION_EFFECTIVE_AREA),
        valve_effective_area: p(vr::VALVE_EFFECTIVE_AREA),
        needle1_effective_area: p(vr::NEEDLE1_EFFECTIVE_AREA),
        needle2_effective_area: p(vr::NEEDLE2_EFFECTIVE_AREA),
        supply_pressure: p(vr::SUPPLY_PRESSURE),
        ambient_pressure: p(vr::AMBIENT_PRESSURE),
        gas_temperature: p(vr::GAS_TEMPERATURE),
        gas_r: p(vr::GAS_R),
        gas_kappa: p(vr::GAS_KAPPA),
        polytropic_exponent: p(vr::GAS_POLYTROPIC_EXPONENT),
        friction: FrictionParams {
            kv: p(vr::FRICTION_KV),
            kc: p(vr::FRICTION_KC),
            ks: p(vr::FRICTION_KS),
            alpha: p(vr::FRICTION_ALPHA),
            beta: p(vr::FRICTION_BETA),
            delta: p(vr::FRICTION_DELTA),
        },
        initial_force: p(vr::INITIAL_FORCE),
        initial_pressure2: p(vr::INITIAL_PRESSURE2),
    }
}

fn inputs(values: &Values) -> Inputs {
    Inputs {
        command: values.get(vr::VALVE_COMMAND),
        position: values.get(vr::PISTON_POSITION),
        velocity: values.get(vr::PISTON_VELOCITY),
        effective_mass: values.get(vr::PISTON_EFFECTIVE_MASS),
        free_acceleration: values.get(vr::PISTON_FREE_ACCELERATION),
    }
}

/// The known inputs of `fmi2GetDirectionalDerivative`, in the order of
/// [`Actuator::rod_force_partials`].
const KNOWNS: [u32; 5] = [
    vr::VALVE_COMMAND,
    vr::PISTON_POSITION,
    vr::PISTON_VELOCITY,
    vr::PISTON_EFFECTIVE_MASS,
    vr::PISTON_FREE_ACCELERATION,
];

/// The outputs and the rod force law at `time`.
fn write(values: &mut Values, o: &Outputs, law: &ForceLaw, time: f64) {
    for (r, x) in [
        (vr::FORCE_LAW_STIFFNESS, law.stiffness),
        (vr::FORCE_LAW_DAMPING, law.damping),
        (vr::FORCE_LAW_RATE, law.rate),
        (vr::FORCE_LAW_TIME, time),
        (vr::FORCE_LAW_POSITION, law.position),
        (vr::FORCE_LAW_VELOCITY, law.velocity),
        (vr::ROD_FORCE, o.rod_force),
        (vr::FORCE_LAW_DAMPING_BAND, law.damping_band),
        (vr::FORCE_LAW_FAR_DAMPING, law.far_damping),
        (vr::CHAMBER1_PRESSURE, o.chamber1_pressure),
        (vr::CHAMBER2_PRESSURE, o.chamber2_pressure),
        (vr::CUSHION1_PRESSURE, o.cushion1_pressure),
        (vr::CUSHION2_PRESSURE, o.cushion2_pressure),
        (vr::FRICTION_FORCE, o.friction_force),
        (vr::CHAMBER1_MASS_FLOW, o.chamber1_mass_flow),
        (vr::CHAMBER2_MASS_FLOW, o.chamber2_mass_flow),
        (vr::GAS_MASS, o.gas_mass),
        (vr::SUPPLY_MASS, o.supply_mass),
        (vr::EXHAUST_MASS, o.exhaust_mass),
        (vr::ROD_WORK, o.rod_work),
    ] {
        values.set(r, x);
    }
}

/// The actuator as an FMU model, with the piston's acceleration over the next step when the
/// master set it (`fmi2SetRealInputDerivatives`, for that step only).
#[derive(Clone, Serialize, Deserialize)]
pub struct PneumaticActuator(Actuator, Option<f64>);

impl PneumaticActuator {
    /// Every output for `input`, the force law's time `time`.
    fn write(&self, values: &mut Values, input: &Inputs, time: f64) {
        let (outputs, law) = self.0.outputs_and_law(input);
        write(values, &outputs, &law, time);
    }
}

impl Model for PneumaticActuator {
    fn info() -> &'static ModelInfo {
        info()
    }

    /// The initial pressures hold `initial.force` at the `piston.position` input's value.
    fn initialize(values: &mut Values, ctx: &Context) -> Result<Self, ModelError> {
        let input = inputs(values);
        let actuator = Actuator::new(params(values), input.position).map_err(ModelError::new)?;
        actuator.check_inputs(&input).map_err(ModelError::new)?;
        let model = PneumaticActuator(actuator, None);
        model.write(values, &input, ctx.time());
        Ok(model)
    }

    fn validate(&self, fresh: &Self) -> Result<(), ModelError> {
        self.0.check_against(&fresh.0).map_err(ModelError::new)
    }

    fn check_inputs(&self, values: &Values) -> Result<(), ModelError> {
        self.0
            .check_inputs(&inputs(values))
            .map_err(ModelError::new)
    }

    fn update_outputs(&mut self, values: &mut Values, ctx: &Context) -> Result<(), ModelError> {
        let input = inputs(values);
        self.0.check_inputs(&input).map_err(ModelError::new)?;
        self.write(values, &input, ctx.time());
        Ok(())
    }

    /// An integration that cannot reach the end of the step is discarded at its start (the
    /// state as it was); bad inputs are an error.
    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        _ctx: &Context,
    ) -> Result<(), StepError> {
        let input = inputs(values);
        self.0.check_inputs(&input).map_err(ModelError::new)?;
        // Actuator::step leaves the state as it was when it fails. Without a path from the
        // master the piston follows the one its admittance predicts (or moves linearly).
        match self.1.take() {
            Some(acceleration) => self.0.step_accelerating(&input, acceleration, h),
            None => self.0.step(&input, h),
        }
        .map_err(|reason| StepError::discard(t, reason))?;
        self.write(values, &input, t + h);
        Ok(())
    }

    /// The piston's acceleration over the next step: d piston.velocity/dt or
    /// d² piston.position/dt² (the path's velocity is piston.velocity).
    fn set_input_derivative(
        &mut self,
        input: u32,
        order: u32,
        value: f64,
    ) -> Result<(), ModelError> {
        match (input, order) {
            (vr::PISTON_VELOCITY, 1) | (vr::PISTON_POSITION, 2) => {
                self.1 = Some(value);
                Ok(())
            }
            _ => Err("PneumaticActuator interpolates the piston's motion only: \
                      d piston.velocity/dt or d² piston.position/dt²"
                .into()),
        }
    }

    /// d rod.force/dt (first order only).
    fn output_derivative(&self, values: &Values, output: u32, order: u32) -> Option<f64> {
        (output == vr::ROD_FORCE && order == 1).then(|| self.0.rod_force_rate(&inputs(values)))
    }

    fn partial_derivative(&self, values: &Values, unknown: u32, known: u32) -> Option<f64> {
        let k = KNOWNS.iter().position(|&r| r == known)?;
        (unknown == vr::ROD_FORCE).then(|| self.0.rod_force_partials(&inputs(values))[k])
    }
}
