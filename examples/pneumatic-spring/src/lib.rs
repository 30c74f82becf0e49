//! An isothermal pneumatic spring with a laminar leak, exported as an FMU with `fmi-export`: the
//! declaration is `modelDescription/PneumaticSpring.toml`, this file is all the Rust there is.
//! Over a step the position is held, so dm/dt = -(m - m_amb)/tau has the exact solution
//! m(t + h) = m_amb + (m - m_amb) e^(-h/tau), m_amb = p_amb V / (R T).
#![allow(non_snake_case)]

use fmi_export::{Context, Model, ModelError, ModelInfo, StepError, Values};
use interface::vr;
use serde::{Deserialize, Serialize};

/// Generated from the declaration: `INFO`, the value references `vr::…`, the GUID.
pub mod interface {
    include!(concat!(env!("OUT_DIR"), "/PneumaticSpring.rs"));
}

/// The model: the gas mass is its state, the rest are the parameters it was built from.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct PneumaticSpring {
    mass: f64,
    area: f64,
    length: f64,
    rt: f64,
    ambient: f64,
    tau: f64,
}

impl PneumaticSpring {
    fn volume(&self, x: f64) -> Result<f64, ModelError> {
        let v = self.area * (self.length - x);
        if v > 0.0 {
            Ok(v)
        } else {
            Err(format!(
                "piston.position = {x} m is at or beyond cylinder.length = {} m",
                self.length
            )
            .into())
        }
    }

    /// Pressure, force and mass at the position in `values`.
    fn write(&self, values: &mut Values) -> Result<(), ModelError> {
        let p = self.mass * self.rt / self.volume(values.get(vr::PISTON_POSITION))?;
        values.set(vr::CHAMBER_PRESSURE, p);
        values.set(vr::PISTON_FORCE, -(p - self.ambient) * self.area);
        values.set(vr::CHAMBER_MASS, self.mass);
        Ok(())
    }
}

impl Model for PneumaticSpring {
    fn info() -> &'static ModelInfo {
        &interface::INFO
    }

    fn initialize(values: &mut Values, _ctx: &Context) -> Result<Self, ModelError> {
        let mut spring = PneumaticSpring {
            mass: 0.0,
            area: values.get(vr::PISTON_AREA),
            length: values.get(vr::CYLINDER_LENGTH),
            rt: values.get(vr::GAS_R) * values.get(vr::GAS_TEMPERATURE),
            ambient: values.get(vr::AMBIENT_PRESSURE),
            tau: values.get(vr::LEAK_TIME_CONSTANT),
        };
        let v = spring.volume(values.get(vr::PISTON_POSITION))?;
        spring.mass = values.get(vr::INITIAL_PRESSURE) * v / spring.rt;
        spring.write(values)?;
        Ok(spring)
    }

    fn check_inputs(&self, values: &Values) -> Result<(), ModelError> {
        self.volume(values.get(vr::PISTON_POSITION)).map(|_| ())
    }

    fn update_outputs(&mut self, values: &mut Values, _ctx: &Context) -> Result<(), ModelError> {
        self.write(values)
    }

    fn do_step(
        &mut self,
        values: &mut Values,
        _t: f64,
        h: f64,
        _ctx: &Context,
    ) -> Result<(), StepError> {
        let v = self.volume(values.get(vr::PISTON_POSITION))?;
        let equilibrium = self.ambient * v / self.rt;
        self.mass = equilibrium + (self.mass - equilibrium) * (-h / self.tau).exp();
        Ok(self.write(values)?)
    }
}

fmi_export::export_fmi2!(PneumaticSpring);
fmi_export::export_fmi3!(PneumaticSpring);
