//! The actuator's parameters checked beyond their declared ranges (the checks that need the
//! model: a rod thinner than the bore, cushions within the stroke).

use super::types::{name, Parameters};
use crate::error::Error;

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

impl Parameters {
    /// Checks every parameter; the message names the first offending one (contract name).
    pub fn validate(&self) -> Result<(), Error> {
        let positive = [
            (name::CYLINDER_BORE, self.cylinder.bore),
            (name::CYLINDER_STROKE, self.cylinder.stroke),
            (name::CYLINDER_DEAD_LENGTH, self.cylinder.dead_length),
            (name::SUPPLY_PRESSURE, self.supply.pressure),
            (name::AMBIENT_PRESSURE, self.ambient.pressure),
            (name::GAS_TEMPERATURE, self.gas.temperature),
            (name::GAS_R, self.gas.r),
            (name::INITIAL_PRESSURE2, self.initial.pressure2),
        ];
        for (name, v) in positive {
            require(v > 0.0, name, "> 0", v)?;
        }
        let non_negative = [
            (name::CUSHION_LENGTH, self.cushion.length),
            (name::CUSHION_EFFECTIVE_AREA, self.cushion.effective_area),
            (name::VALVE_EFFECTIVE_AREA, self.valve.effective_area),
            (name::NEEDLE1_EFFECTIVE_AREA, self.needle1.effective_area),
            (name::NEEDLE2_EFFECTIVE_AREA, self.needle2.effective_area),
        ];
        for (name, v) in non_negative {
            require(v >= 0.0, name, ">= 0", v)?;
        }
        let (d, dr, dc) = (
            self.cylinder.bore,
            self.cylinder.rod_diameter,
            self.cushion.diameter,
        );
        require(
            dr > 0.0 && dr < d,
            name::CYLINDER_ROD_DIAMETER,
            &format!("in (0, {})", name::CYLINDER_BORE),
            dr,
        )?;
        require(
            dc > dr && dc < d,
            name::CUSHION_DIAMETER,
            "between rod diameter and bore",
            dc,
        )?;
        require(
            self.cushion.length < 0.5 * self.cylinder.stroke,
            name::CUSHION_LENGTH,
            &format!("< {} / 2", name::CYLINDER_STROKE),
            self.cushion.length,
        )?;
        require(self.gas.kappa > 1.0, name::GAS_KAPPA, "> 1", self.gas.kappa)?;
        let n = self.gas.polytropic_exponent;
        require(
            n >= 1.0 && n <= self.gas.kappa,
            name::GAS_POLYTROPIC_EXPONENT,
            &format!("in [1, {}]", name::GAS_KAPPA),
            n,
        )?;
        self.friction.validate()?;
        require(
            self.initial.force.is_finite(),
            name::INITIAL_FORCE,
            "finite",
            self.initial.force,
        )?;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid() {
        assert_eq!(Parameters::default().validate(), Ok(()));
    }

    #[test]
    fn messages_name_the_parameter() {
        type Spoil = fn(&mut Parameters);
        let cases: [(Spoil, &str); 5] = [
            (|p| p.cylinder.bore = -1.0, "cylinder.bore"),
            (|p| p.cylinder.rod_diameter = 0.1, "cylinder.rodDiameter"),
            (|p| p.cushion.diameter = 0.01, "cushion.diameter"),
            (
                |p| p.gas.polytropic_exponent = 2.0,
                "gas.polytropicExponent",
            ),
            (|p| p.supply.pressure = f64::NAN, "supply.pressure"),
        ];
        for (spoil, name) in cases {
            let mut p = Parameters::default();
            spoil(&mut p);
            let msg = p.validate().unwrap_err().to_string();
            assert!(msg.starts_with(name), "{msg}");
        }
    }
}
