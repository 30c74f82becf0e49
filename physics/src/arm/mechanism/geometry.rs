//! Geometry and link data of the driving mechanism (paper II-E; the paper gives no numbers).
//!
//! Coordinates in the inertial frame (X right, Y up, origin at the base pivot O), in metres.
//! The default is a design of this project for a 1.5 m PVC arm and the paper's 102 mm stroke:
//!
//! | point | where | default |
//! |---|---|---|
//! | O | base (link 6) pivot | (0, 0) |
//! | A | barrel (link 2) pivot on the ground | (−0.281, −0.320) |
//! | O4 | crank (link 4) pivot on the ground | (0.020, −0.200) |
//! | D | coupler pin on the base, at 0.100 from O, at θ6 + 180° | (−0.100, 0) at θ6 = 0 |
//! | C | coupler pin on the crank, at 0.120 from O4, at θ4 | (−0.100, −0.200) at mid-stroke |
//! | B | rod-end pin on the crank, at 0.120 from O4, at θ4 + 90° | (0.020, −0.320) at mid-stroke |
//!
//! Coupler C–D 0.200 m, pin-to-pin length A–B 0.250 m fully retracted (0.301 m at mid-stroke,
//! where the rod is horizontal and perpendicular to the crank arm O4–B and the coupler is
//! vertical, perpendicular to both rockers). The four-bar (0.201 m ground, 0.120 and 0.100 m
//! rockers) is close to, but not, a parallelogram; it satisfies Grashof's condition with the base
//! as the shortest link, so the four-bar alone has no dead point and only the cylinder limits
//! the motion. Full stroke: θ6 from −30.8° to +30.6°; over the stroke and 10 mm beyond each end
//! the transmission angles stay above 51° (rod–crank 55.0°, coupler–base 51.5°, coupler–crank
//! 58.5° at their least).
//!
//! Links (steel cylinder, aluminium crank and coupler), centres of mass and moments of inertia
//! about them:
//!
//! | link | mass | centre of mass | inertia |
//! |---|---|---|---|
//! | 2 barrel | 1.0 kg | 0.085 m from A towards B | 2.8e-3 kg·m² (0.17 m tube, 75 mm across) |
//! | 3 piston and rod | 0.35 kg | 0.14 m from B towards A | 1.9e-3 kg·m² (0.22 m steel rod of 14 mm, 0.08 kg piston) |
//! | 4 crank | 0.2 kg | 0.0424 m from O4 at θ4 + 45° | 6.0e-4 kg·m² (two 0.12 m arms at 90°) |
//! | 5 coupler | 0.2 kg | 0.100 m from C towards D | 6.7e-4 kg·m² (0.2 m bar) |

use crate::arm::types::{name, parameters};
use crate::error::Error;

/// What values a parameter may take; `validate` checks them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Kind {
    /// Any finite number (coordinates, angles, offsets along a link).
    Finite,
    /// A distance between two pins: finite and positive.
    Length,
    /// Masses, inertias, margins: finite and not negative.
    NonNegative,
    /// +1 or −1.
    Sign,
}

impl Kind {
    fn check(self, name: &'static str, value: f64) -> Result<(), Error> {
        let ok = value.is_finite()
            && match self {
                Kind::Finite => true,
                Kind::Length => value > 0.0,
                Kind::NonNegative => value >= 0.0,
                Kind::Sign => value == 1.0 || value == -1.0,
            };
        let rule = match self {
            Kind::Finite => "finite",
            Kind::Length => "finite and positive",
            Kind::NonNegative => "finite and not negative",
            Kind::Sign => "+1 or -1",
        };
        if ok {
            Ok(())
        } else {
            Err(Error::parameter(
                name,
                format!("must be {rule}, got {value}"),
            ))
        }
    }
}

impl parameters::Mechanism {
    /// Checks each value on its own; whether the linkage assembles is `Mechanism::new`'s job.
    /// The fields are taken apart without `..`: a parameter declared later does not compile
    /// until it has its check.
    pub fn validate(&self) -> Result<(), Error> {
        use Kind::*;
        let parameters::Mechanism {
            barrel_pivot_x,
            barrel_pivot_y,
            crank_pivot_x,
            crank_pivot_y,
            base_pin_radius,
            base_pin_angle,
            crank_radius,
            crank_rod_radius,
            crank_rod_angle,
            coupler_length,
            retracted_length,
            assembly_mode,
            stroke_margin,
            barrel_mass,
            barrel_inertia,
            barrel_center_of_mass,
            rod_mass,
            rod_inertia,
            rod_center_of_mass,
            crank_mass,
            crank_inertia,
            crank_center_of_mass_radius,
            crank_center_of_mass_angle,
            coupler_mass,
            coupler_inertia,
            coupler_center_of_mass,
        } = *self;
        let checks = [
            (name::MECHANISM_BARREL_PIVOT_X, barrel_pivot_x, Finite),
            (name::MECHANISM_BARREL_PIVOT_Y, barrel_pivot_y, Finite),
            (name::MECHANISM_CRANK_PIVOT_X, crank_pivot_x, Finite),
            (name::MECHANISM_CRANK_PIVOT_Y, crank_pivot_y, Finite),
            (name::MECHANISM_BASE_PIN_RADIUS, base_pin_radius, Length),
            (name::MECHANISM_BASE_PIN_ANGLE, base_pin_angle, Finite),
            (name::MECHANISM_CRANK_RADIUS, crank_radius, Length),
            (name::MECHANISM_CRANK_ROD_RADIUS, crank_rod_radius, Length),
            (name::MECHANISM_CRANK_ROD_ANGLE, crank_rod_angle, Finite),
            (name::MECHANISM_COUPLER_LENGTH, coupler_length, Length),
            (name::MECHANISM_RETRACTED_LENGTH, retracted_length, Length),
            (name::MECHANISM_ASSEMBLY_MODE, assembly_mode, Sign),
            (name::MECHANISM_STROKE_MARGIN, stroke_margin, NonNegative),
            (name::MECHANISM_BARREL_MASS, barrel_mass, NonNegative),
            (name::MECHANISM_BARREL_INERTIA, barrel_inertia, NonNegative),
            (
                name::MECHANISM_BARREL_CENTER_OF_MASS,
                barrel_center_of_mass,
                Finite,
            ),
            (name::MECHANISM_ROD_MASS, rod_mass, NonNegative),
            (name::MECHANISM_ROD_INERTIA, rod_inertia, NonNegative),
            (
                name::MECHANISM_ROD_CENTER_OF_MASS,
                rod_center_of_mass,
                Finite,
            ),
            (name::MECHANISM_CRANK_MASS, crank_mass, NonNegative),
            (name::MECHANISM_CRANK_INERTIA, crank_inertia, NonNegative),
            (
                name::MECHANISM_CRANK_CENTER_OF_MASS_RADIUS,
                crank_center_of_mass_radius,
                NonNegative,
            ),
            (
                name::MECHANISM_CRANK_CENTER_OF_MASS_ANGLE,
                crank_center_of_mass_angle,
                Finite,
            ),
            (name::MECHANISM_COUPLER_MASS, coupler_mass, NonNegative),
            (
                name::MECHANISM_COUPLER_INERTIA,
                coupler_inertia,
                NonNegative,
            ),
            (
                name::MECHANISM_COUPLER_CENTER_OF_MASS,
                coupler_center_of_mass,
                Finite,
            ),
        ];
        checks
            .into_iter()
            .try_for_each(|(name, value, kind)| kind.check(name, value))
    }
}

#[cfg(test)]
mod tests {
    use crate::arm::types::{Parameters, Value};

    #[test]
    fn defaults_are_valid() {
        assert!(Parameters::default().mechanism.validate().is_ok());
    }

    #[test]
    fn bad_values_are_rejected_with_the_parameter_name() {
        let cases = [
            ("mechanism.couplerLength", 0.0),
            ("mechanism.barrelMass", -1.0),
            ("mechanism.crankPivotX", f64::NAN),
            ("mechanism.assemblyMode", 0.5),
        ];
        for (name, value) in cases {
            let mut p = Parameters::default();
            p.set(name, Value::Real(value)).unwrap();
            let err = p.mechanism.validate().unwrap_err().to_string();
            assert!(err.starts_with(name), "{err}");
        }
    }
}
