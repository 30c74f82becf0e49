//! Parameters of the pneumatic actuator (contract names in brackets) with documented defaults.

use super::friction::FrictionParams;
use crate::error::Error;
use serde::{Deserialize, Serialize};

// The defaults, with their sources, are the start values of
// `modelDescription/PneumaticActuator.toml` (the constants of `crate::defaults::actuator`).

/// All parameters of the actuator model (SI units, absolute pressures, Cd A areas).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ActuatorParams {
    /// Piston diameter, m (`cylinder.bore`).
    pub bore: f64,
    /// Rod diameter, m (`cylinder.rodDiameter`).
    pub rod_diameter: f64,
    /// Stroke L, m (`cylinder.stroke`).
    pub stroke: f64,
    /// Equivalent extra length Delta of eqs. 33-34, m (`cylinder.deadLength`).
    pub dead_length: f64,
    /// Length over which each cushion is engaged, m (`cushion.length`).
    pub cushion_length: f64,
    /// Diameter of the cushion spear and bore, m (`cushion.diameter`).
    pub cushion_diameter: f64,
    /// Cushion needle Cd A, m^2 (`cushion.effectiveArea`).
    pub cushion_effective_area: f64,
    /// Directional valve Cd A at full command, m^2 (`valve.effectiveArea`); also the area of
    /// the free check valves (needle bypass and cushion check).
    pub valve_effective_area: f64,
    /// Meter-out needle at port 1, Cd A m^2 (`needle1.effectiveArea`).
    pub needle1_effective_area: f64,
    /// Meter-out needle at port 2, Cd A m^2 (`needle2.effectiveArea`).
    pub needle2_effective_area: f64,
    /// Pa abs (`supply.pressure`).
    pub supply_pressure: f64,
    /// Pa abs (`ambient.pressure`).
    pub ambient_pressure: f64,
    /// Inflow temperature T0, K (`gas.temperature`).
    pub gas_temperature: f64,
    /// J/(kg K) (`gas.R`).
    pub gas_r: f64,
    /// k = cp/cv (`gas.kappa`).
    pub gas_kappa: f64,
    /// n of `dp/dt = n/V (R T0 mdot - p dV/dt)` (`gas.polytropicExponent`): k as eqs. 35-36,
    /// 1 isothermal as assumption A4.
    pub polytropic_exponent: f64,
    /// Eq. 45 (`friction.*`).
    pub friction: FrictionParams,
    /// Rod force at rest at t = 0, N (`initial.force`): ambient term included, no friction.
    pub initial_force: f64,
    /// Chamber 2 pressure at t = 0, Pa abs (`initial.pressure2`).
    pub initial_pressure2: f64,
}

/// `Err` naming `name` unless `ok`.
fn require(ok: bool, name: &'static str, what: &str, value: f64) -> Result<(), Error> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(Error::parameter(
            name,
            format!("must be {what} (got {value})"),
        ))
    }
}

impl ActuatorParams {
    /// Checks every parameter; the message names the first offending one (contract name).
    pub fn validate(&self) -> Result<(), Error> {
        let positive = [
            ("cylinder.bore", self.bore),
            ("cylinder.stroke", self.stroke),
            ("cylinder.deadLength", self.dead_length),
            ("supply.pressure", self.supply_pressure),
            ("ambient.pressure", self.ambient_pressure),
            ("gas.temperature", self.gas_temperature),
            ("gas.R", self.gas_r),
            ("initial.pressure2", self.initial_pressure2),
        ];
        for (name, v) in positive {
            require(v > 0.0, name, "> 0", v)?;
        }
        let non_negative = [
            ("cushion.length", self.cushion_length),
            ("cushion.effectiveArea", self.cushion_effective_area),
            ("valve.effectiveArea", self.valve_effective_area),
            ("needle1.effectiveArea", self.needle1_effective_area),
            ("needle2.effectiveArea", self.needle2_effective_area),
        ];
        for (name, v) in non_negative {
            require(v >= 0.0, name, ">= 0", v)?;
        }
        let (d, dr, dc) = (self.bore, self.rod_diameter, self.cushion_diameter);
        require(
            dr > 0.0 && dr < d,
            "cylinder.rodDiameter",
            "in (0, cylinder.bore)",
            dr,
        )?;
        require(
            dc > dr && dc < d,
            "cushion.diameter",
            "between rod diameter and bore",
            dc,
        )?;
        require(
            self.cushion_length < 0.5 * self.stroke,
            "cushion.length",
            "< cylinder.stroke / 2",
            self.cushion_length,
        )?;
        require(self.gas_kappa > 1.0, "gas.kappa", "> 1", self.gas_kappa)?;
        let n = self.polytropic_exponent;
        require(
            n >= 1.0 && n <= self.gas_kappa,
            "gas.polytropicExponent",
            "in [1, gas.kappa]",
            n,
        )?;
        self.friction.validate()?;
        require(
            self.initial_force.is_finite(),
            "initial.force",
            "finite",
            self.initial_force,
        )?;
        Ok(())
    }
}

impl Default for ActuatorParams {
    /// The documented defaults: the start values of the FMU's declaration.
    fn default() -> Self {
        use crate::defaults::actuator as d;
        ActuatorParams {
            bore: d::CYLINDER_BORE,
            rod_diameter: d::CYLINDER_ROD_DIAMETER,
            stroke: d::CYLINDER_STROKE,
            dead_length: d::CYLINDER_DEAD_LENGTH,
            cushion_length: d::CUSHION_LENGTH,
            cushion_diameter: d::CUSHION_DIAMETER,
            cushion_effective_area: d::CUSHION_EFFECTIVE_AREA,
            valve_effective_area: d::VALVE_EFFECTIVE_AREA,
            needle1_effective_area: d::NEEDLE1_EFFECTIVE_AREA,
            needle2_effective_area: d::NEEDLE2_EFFECTIVE_AREA,
            supply_pressure: d::SUPPLY_PRESSURE,
            ambient_pressure: d::AMBIENT_PRESSURE,
            gas_temperature: d::GAS_TEMPERATURE,
            gas_r: d::GAS_R,
            gas_kappa: d::GAS_KAPPA,
            polytropic_exponent: d::GAS_POLYTROPIC_EXPONENT,
            friction: FrictionParams::default(),
            initial_force: d::INITIAL_FORCE,
            initial_pressure2: d::INITIAL_PRESSURE2,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        assert_eq!(ActuatorParams::default().validate(), Ok(()));
    }

    #[test]
    fn messages_name_the_parameter() {
        type Spoil = fn(&mut ActuatorParams);
        let cases: [(Spoil, &str); 5] = [
            (|p| p.bore = -1.0, "cylinder.bore"),
            (|p| p.rod_diameter = 0.1, "cylinder.rodDiameter"),
            (|p| p.cushion_diameter = 0.01, "cushion.diameter"),
            (|p| p.polytropic_exponent = 2.0, "gas.polytropicExponent"),
            (|p| p.supply_pressure = f64::NAN, "supply.pressure"),
        ];
        for (spoil, name) in cases {
            let mut p = ActuatorParams::default();
            spoil(&mut p);
            let msg = p.validate().unwrap_err().to_string();
            assert!(msg.starts_with(name), "{msg}");
        }
    }
}
