//! The PneumaticActuator FMU: the exporter's view of [`Actuator`].

use fmi_export::{Context, Model, ModelError, ModelInfo, StepError, Values};
use interface::{inputs, parameters, types, vr, write_outputs};
use physics::actuator::Actuator;

use serde::{Deserialize, Serialize};

/// Variable table, value references and GUID, generated from `modelDescription/PneumaticActuator.toml`,
/// with the conversion of the FMI values to and from the physics' types.
#[allow(clippy::approx_constant)] // the start values are the declared decimals, not constants
pub mod interface {
    pub use physics::actuator::types;
    include!(concat!(env!("OUT_DIR"), "/PneumaticActuator.rs"));
    include!(concat!(env!("OUT_DIR"), "/PneumaticActuator.convert.rs"));
}

pub fn info() -> &'static ModelInfo {
    &interface::INFO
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

/// The actuator as an FMU model, with the piston's acceleration over the next step when the
/// master set it (`fmi2SetRealInputDerivatives`, for that step only).
#[derive(Clone, Serialize, Deserialize)]
pub struct PneumaticActuator(Actuator, Option<f64>);

impl PneumaticActuator {
    /// Every output for `input`, the force law's time `time` (the physics' is 0: now).
    fn write(&self, values: &mut Values, input: &types::Inputs, time: f64) {
        let mut outputs = self.0.outputs(input);
        outputs.force_law.time = time;
        write_outputs(values, &outputs);
    }
}

impl Model for PneumaticActuator {
    fn info() -> &'static ModelInfo {
        info()
    }

    /// The initial pressures hold `initial.force` at the `piston.position` input's value.
    fn initialize(values: &mut Values, ctx: &Context) -> Result<Self, ModelError> {
        let input = inputs(values);
        let actuator =
            Actuator::new(parameters(values), input.piston.position).map_err(ModelError::new)?;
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
