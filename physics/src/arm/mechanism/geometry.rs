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

use crate::error::Error;
use serde::{Deserialize, Serialize};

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

/// Declares the parameter struct, its defaults (the declaration's constants), its names and
/// access by name in one place.
macro_rules! mechanism_params {
    ($( #[doc = $doc:literal] $field:ident : $name:literal, $default:ident, $kind:ident; )*) => {
        /// Geometry and link data of the driving mechanism; `Default` is the documented design.
        #[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
        pub struct MechanismParams {
            $( #[doc = $doc] pub $field: f64, )*
        }

        impl Default for MechanismParams {
            /// The declared defaults (`modelDescription/FlexibleArm.toml`, the one place they live).
            fn default() -> Self {
                Self { $( $field: crate::defaults::arm::$default, )* }
            }
        }

        impl MechanismParams {
            /// Every parameter's full name (`mechanism.` prefix included), as declared in
            /// `modelDescription/FlexibleArm.toml` (its unit and range are there).
            pub const NAMES: &'static [&'static str] = &[$( concat!("mechanism.", $name), )*];

            /// The value of the parameter with this full FMU name.
            pub fn get(&self, name: &str) -> Option<f64> {
                match name {
                    $( concat!("mechanism.", $name) => Some(self.$field), )*
                    _ => None,
                }
            }

            /// Sets the parameter with this full FMU name (checked later by `validate`).
            pub fn set(&mut self, name: &str, value: f64) -> Result<(), Error> {
                match name {
                    $( concat!("mechanism.", $name) => self.$field = value, )*
                    _ => return Err(Error::UnknownParameter(name.to_string())),
                }
                Ok(())
            }

            /// Checks each value on its own; whether the linkage assembles is `Mechanism::new`'s job.
            pub fn validate(&self) -> Result<(), Error> {
                $( Kind::$kind.check(concat!("mechanism.", $name), self.$field)?; )*
                Ok(())
            }
        }
    };
}

mechanism_params! {
    /// X of the barrel's ground pin A.
    barrel_pivot_x: "barrelPivotX", MECHANISM_BARREL_PIVOT_X, Finite;
    /// Y of the barrel's ground pin A.
    barrel_pivot_y: "barrelPivotY", MECHANISM_BARREL_PIVOT_Y, Finite;
    /// X of the crank's ground pin O4.
    crank_pivot_x: "crankPivotX", MECHANISM_CRANK_PIVOT_X, Finite;
    /// Y of the crank's ground pin O4.
    crank_pivot_y: "crankPivotY", MECHANISM_CRANK_PIVOT_Y, Finite;
    /// Distance O–D from the base pivot to the coupler pin on the base (link 6).
    base_pin_radius: "basePinRadius", MECHANISM_BASE_PIN_RADIUS, Length;
    /// Angle of O–D measured from the base's reference line (the one at angle θ6).
    base_pin_angle: "basePinAngle", MECHANISM_BASE_PIN_ANGLE, Finite;
    /// Distance O4–C from the crank pivot to the coupler pin on the crank.
    crank_radius: "crankRadius", MECHANISM_CRANK_RADIUS, Length;
    /// Distance O4–B from the crank pivot to the rod-end pin.
    crank_rod_radius: "crankRodRadius", MECHANISM_CRANK_ROD_RADIUS, Length;
    /// Angle from O4–C to O4–B on the crank, counter-clockwise.
    crank_rod_angle: "crankRodAngle", MECHANISM_CRANK_ROD_ANGLE, Finite;
    /// Coupler length C–D (link 5).
    coupler_length: "couplerLength", MECHANISM_COUPLER_LENGTH, Length;
    /// Pin-to-pin length A–B with the piston fully retracted (X = 0).
    retracted_length: "retractedLength", MECHANISM_RETRACTED_LENGTH, Length;
    /// Assembly mode of the four-bar: sign of (C − O4) × (D − C).
    assembly_mode: "assemblyMode", MECHANISM_ASSEMBLY_MODE, Sign;
    /// How far beyond each end of the stroke the linkage must still work (end-stop penetration).
    stroke_margin: "strokeMargin", MECHANISM_STROKE_MARGIN, NonNegative;
    /// Mass of the barrel (link 2).
    barrel_mass: "barrelMass", MECHANISM_BARREL_MASS, NonNegative;
    /// Moment of inertia of the barrel about its centre of mass.
    barrel_inertia: "barrelInertia", MECHANISM_BARREL_INERTIA, NonNegative;
    /// Barrel centre of mass: distance from A along the cylinder axis towards B.
    barrel_center_of_mass: "barrelCenterOfMass", MECHANISM_BARREL_CENTER_OF_MASS, Finite;
    /// Mass of the piston and rod (link 3).
    rod_mass: "rodMass", MECHANISM_ROD_MASS, NonNegative;
    /// Moment of inertia of piston and rod about their centre of mass.
    rod_inertia: "rodInertia", MECHANISM_ROD_INERTIA, NonNegative;
    /// Piston-and-rod centre of mass: distance from B along the axis towards A.
    rod_center_of_mass: "rodCenterOfMass", MECHANISM_ROD_CENTER_OF_MASS, Finite;
    /// Mass of the crank (link 4).
    crank_mass: "crankMass", MECHANISM_CRANK_MASS, NonNegative;
    /// Moment of inertia of the crank about its centre of mass.
    crank_inertia: "crankInertia", MECHANISM_CRANK_INERTIA, NonNegative;
    /// Crank centre of mass: distance from O4.
    crank_center_of_mass_radius: "crankCenterOfMassRadius", MECHANISM_CRANK_CENTER_OF_MASS_RADIUS, NonNegative;
    /// Crank centre of mass: angle from O4–C, counter-clockwise.
    crank_center_of_mass_angle: "crankCenterOfMassAngle", MECHANISM_CRANK_CENTER_OF_MASS_ANGLE, Finite;
    /// Mass of the coupler (link 5).
    coupler_mass: "couplerMass", MECHANISM_COUPLER_MASS, NonNegative;
    /// Moment of inertia of the coupler about its centre of mass.
    coupler_inertia: "couplerInertia", MECHANISM_COUPLER_INERTIA, NonNegative;
    /// Coupler centre of mass: distance from C along C–D.
    coupler_center_of_mass: "couplerCenterOfMass", MECHANISM_COUPLER_CENTER_OF_MASS, Finite;
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_valid_and_every_name_round_trips() {
        let mut p = MechanismParams::default();
        assert!(p.validate().is_ok());
        for (i, &name) in MechanismParams::NAMES.iter().enumerate() {
            assert!(name.starts_with("mechanism."));
            let value = 1.0 + i as f64;
            p.set(name, value).unwrap();
            assert_eq!(p.get(name), Some(value), "{name}");
        }
        assert!(p.set("mechanism.noSuchThing", 1.0).is_err());
        assert_eq!(p.get("couplerLength"), None);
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
            let mut p = MechanismParams::default();
            p.set(name, value).unwrap();
            let err = p.validate().unwrap_err().to_string();
            assert!(err.starts_with(name), "{err}");
        }
    }
}
