//! Parameters of the pneumatic actuator (contract names in brackets) with documented defaults.

pub use super::friction::FrictionParams;
use serde::{Deserialize, Serialize};

/// Cylinder bore: paper III-A, "64 mm in diameter".
pub const DEFAULT_BORE: f64 = 0.064;
/// Rod diameter: ISO 15552 for the 63 mm bore (the nearest ISO size): 20 mm.
pub const DEFAULT_ROD_DIAMETER: f64 = 0.020;
/// Stroke: paper III-A, 102 mm.
pub const DEFAULT_STROKE: f64 = 0.102;
/// Dead length Delta of eqs. 33-34: assumed 10 mm, i.e. 32 cm^3 behind the piston at each
/// end (a few cm^3 of end cap and port plus about 1 m of 6 mm bore tubing).
pub const DEFAULT_DEAD_LENGTH: f64 = 0.010;
/// Cushion length: assumed 20 mm (ISO 15552 63 mm catalogue values are about 17-22 mm).
pub const DEFAULT_CUSHION_LENGTH: f64 = 0.020;
/// Cushion spear/sleeve diameter: assumed 28 mm (between the 20 mm rod and the 64 mm bore).
pub const DEFAULT_CUSHION_DIAMETER: f64 = 0.028;
/// Cushion needle Cd A: assumed 1 mm^2 (a partly opened cushion screw).
pub const DEFAULT_CUSHION_EFFECTIVE_AREA: f64 = 1.0e-6;
/// Valve Cd A: assumed 10 mm^2, a 1/8" directional valve of about 2 dm^3/(s bar) sonic
/// conductance (ISO 6358: S ~ 5 C).
pub const DEFAULT_VALVE_EFFECTIVE_AREA: f64 = 1.0e-5;
/// Meter-out needle Cd A: assumed 3 mm^2 each (needles partly open, throttling the exhaust).
pub const DEFAULT_NEEDLE_EFFECTIVE_AREA: f64 = 3.0e-6;
/// Supply pressure: paper III-C, 0.31 MPa absolute.
pub const DEFAULT_SUPPLY_PRESSURE: f64 = 310_000.0;
/// Ambient pressure: standard atmosphere.
pub const DEFAULT_AMBIENT_PRESSURE: f64 = 101_325.0;
/// Gas (supply) temperature: assumed 20 degC.
pub const DEFAULT_GAS_TEMPERATURE: f64 = 293.15;
/// Specific gas constant of dry air, J/(kg K).
pub const DEFAULT_GAS_R: f64 = 287.05;
/// Ratio of specific heats of air.
pub const DEFAULT_GAS_KAPPA: f64 = 1.4;
/// Rod force held at t = 0: 0 N until the arm's `rod.staticForce` is fed in.
pub const DEFAULT_INITIAL_FORCE: f64 = 0.0;
/// Chamber 2 pressure at t = 0: assumed 0.2 MPa abs, about midway between ambient and supply.
pub const DEFAULT_INITIAL_PRESSURE2: f64 = 200_000.0;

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

impl Default for ActuatorParams {
    fn default() -> Self {
        Self {
            bore: DEFAULT_BORE,
            rod_diameter: DEFAULT_ROD_DIAMETER,
            stroke: DEFAULT_STROKE,
            dead_length: DEFAULT_DEAD_LENGTH,
            cushion_length: DEFAULT_CUSHION_LENGTH,
            cushion_diameter: DEFAULT_CUSHION_DIAMETER,
            cushion_effective_area: DEFAULT_CUSHION_EFFECTIVE_AREA,
            valve_effective_area: DEFAULT_VALVE_EFFECTIVE_AREA,
            needle1_effective_area: DEFAULT_NEEDLE_EFFECTIVE_AREA,
            needle2_effective_area: DEFAULT_NEEDLE_EFFECTIVE_AREA,
            supply_pressure: DEFAULT_SUPPLY_PRESSURE,
            ambient_pressure: DEFAULT_AMBIENT_PRESSURE,
            gas_temperature: DEFAULT_GAS_TEMPERATURE,
            gas_r: DEFAULT_GAS_R,
            gas_kappa: DEFAULT_GAS_KAPPA,
            polytropic_exponent: DEFAULT_GAS_KAPPA,
            friction: FrictionParams::default(),
            initial_force: DEFAULT_INITIAL_FORCE,
            initial_pressure2: DEFAULT_INITIAL_PRESSURE2,
        }
    }
}

/// `Err` naming `name` unless `ok`.
fn require(ok: bool, name: &str, what: &str, value: f64) -> Result<(), String> {
    if ok && value.is_finite() {
        Ok(())
    } else {
        Err(format!("{name} must be {what} (got {value})"))
    }
}

impl ActuatorParams {
    /// Checks every parameter; the message names the first offending one (contract name).
    pub fn validate(&self) -> Result<(), String> {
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
            let msg = p.validate().unwrap_err();
            assert!(msg.contains(name), "{msg}");
        }
    }
}
