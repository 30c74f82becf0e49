//! What the bar's and base's parameters (`arm.*`, `base.*`, `gravity`) give and how they are
//! checked, on the generated [`Parameters`].

use super::types::{name, parameters::Arm, Parameters};
use crate::error::Error;
use std::f64::consts::PI;

/// Largest number of assumed modes the contract allows (`arm.q[1]` … `arm.q[8]`).
pub const MAX_MODES: usize = 8;

impl Arm {
    /// Mass per unit length mu (kg/m) of the tube.
    pub fn mass_per_length(&self) -> f64 {
        self.density * PI / 4.0 * (self.outer_diameter.powi(2) - self.inner_diameter.powi(2))
    }

    /// Bending stiffness EI (N.m2) of the tube.
    pub fn bending_stiffness(&self) -> f64 {
        self.youngs_modulus * PI / 64.0
            * (self.outer_diameter.powi(4) - self.inner_diameter.powi(4))
    }

    /// `arm.modes` as the count the modes are built with: 1…[`MAX_MODES`].
    pub fn mode_count(&self) -> Result<usize, Error> {
        usize::try_from(self.modes)
            .ok()
            .filter(|n| (1..=MAX_MODES).contains(n))
            .ok_or_else(|| {
                Error::parameter(
                    name::ARM_MODES,
                    format!("must be 1…{MAX_MODES}, got {}", self.modes),
                )
            })
    }

    fn validate(&self) -> Result<(), Error> {
        positive(name::ARM_LENGTH, self.length)?;
        positive(name::ARM_OUTER_DIAMETER, self.outer_diameter)?;
        non_negative(name::ARM_INNER_DIAMETER, self.inner_diameter)?;
        if self.inner_diameter >= self.outer_diameter {
            return Err(Error::parameter(
                name::ARM_INNER_DIAMETER,
                format!("must be less than {}", name::ARM_OUTER_DIAMETER),
            ));
        }
        positive(name::ARM_YOUNGS_MODULUS, self.youngs_modulus)?;
        positive(name::ARM_DENSITY, self.density)?;
        non_negative(name::ARM_DAMPING_RATIO, self.damping_ratio)?;
        if self.damping_ratio >= 1.0 {
            return Err(Error::parameter(
                name::ARM_DAMPING_RATIO,
                "must be less than 1 (underdamped modes)",
            ));
        }
        self.mode_count().map(|_| ())
    }
}

impl Parameters {
    /// Checks the bar's and base's parameters; the message names the offending one.
    pub fn validate_bar(&self) -> Result<(), Error> {
        self.arm.validate()?;
        non_negative(name::GRAVITY, self.gravity)?;
        let base = &self.base;
        non_negative(name::BASE_MASS, base.mass)?;
        non_negative(name::BASE_INERTIA, base.inertia)?;
        positive(name::BASE_RADIUS, base.radius)?;
        finite(name::BASE_CENTER_OF_MASS, base.center_of_mass)?;
        finite(name::BASE_ATTACHMENT_ANGLE, base.attachment_angle)
    }
}

fn finite(name: &'static str, value: f64) -> Result<(), Error> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(Error::parameter(
            name,
            format!("must be finite, got {value}"),
        ))
    }
}

fn positive(name: &'static str, value: f64) -> Result<(), Error> {
    finite(name, value)?;
    if value > 0.0 {
        Ok(())
    } else {
        Err(Error::parameter(
            name,
            format!("must be positive, got {value}"),
        ))
    }
}

fn non_negative(name: &'static str, value: f64) -> Result<(), Error> {
    finite(name, value)?;
    if value >= 0.0 {
        Ok(())
    } else {
        Err(Error::parameter(
            name,
            format!("must not be negative, got {value}"),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_match_the_notes_reference_numbers() {
        let p = Parameters::default();
        assert!(p.validate_bar().is_ok());
        // Model notes: mu = 0.2694 kg/m, EI = 43.76 N.m2.
        assert!((p.arm.mass_per_length() - 0.2694).abs() < 5e-5);
        assert!((p.arm.bending_stiffness() - 43.76).abs() < 5e-3);
    }

    #[test]
    fn validate_names_the_parameter() {
        let mut p = Parameters::default();
        p.arm.inner_diameter = 0.03;
        let err = p.validate_bar().unwrap_err();
        assert_eq!(
            err.to_string(),
            "arm.innerDiameter must be less than arm.outerDiameter"
        );
        assert!(matches!(
            err,
            crate::Error::InvalidParameter {
                name: "arm.innerDiameter",
                index: None,
                ..
            }
        ));
        type Change = fn(&mut Parameters);
        let cases: [(Change, &str); 4] = [
            (|p| p.arm.modes = 9, "arm.modes"),
            (|p| p.arm.modes = 0, "arm.modes"),
            (|p| p.arm.length = f64::NAN, "arm.length"),
            (|p| p.base.radius = 0.0, "base.radius"),
        ];
        for (set, name) in cases {
            let mut p = Parameters::default();
            set(&mut p);
            let err = p.validate_bar().unwrap_err().to_string();
            assert!(err.starts_with(name), "{err}");
        }
    }
}
