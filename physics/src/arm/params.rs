//! Parameters of the flexible bar and its rigid base (contract names `arm.*`, `base.*`, `gravity`).

use crate::error::Error;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Largest number of assumed modes the contract allows (`arm.q[1]` … `arm.q[8]`).
pub const MAX_MODES: usize = 8;

/// The two assumed-mode families of `arm.modeFamily` (paper II-B).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum ModeFamily {
    /// Clamped-free eigenfunctions with their rigid rotation about the root removed (eq. 17 exact).
    Clamped,
    /// Pinned-free eigenfunctions, the textbook choice; slow convergence (zero root curvature).
    PinnedFree,
}

/// Flexible bar (link 7 of the chain) and rigid base (link 6). SI units throughout.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArmParams {
    /// `arm.length`, L (m). Paper III-A: 1.5 m.
    pub length: f64,
    /// `arm.outerDiameter`, D (m). Paper III-A: a 27 mm PVC pipe.
    pub outer_diameter: f64,
    /// `arm.innerDiameter` (m). 22 mm: the reference value of the model notes (2.5 mm wall).
    pub inner_diameter: f64,
    /// `arm.youngsModulus`, E (Pa). 3.0 GPa, rigid PVC (model notes).
    pub youngs_modulus: f64,
    /// `arm.density`, rho (kg/m3). 1400 kg/m3, rigid PVC (model notes).
    pub density: f64,
    /// `arm.dampingRatio`, modal zeta with the base locked (0 allowed). Default 0.01: rigid PVC
    /// has a loss factor of about 0.02 at a few Hz, and zeta = loss factor / 2.
    pub damping_ratio: f64,
    /// `arm.modes`, n (1…8). The paper uses four.
    pub modes: usize,
    /// `arm.modeFamily`.
    pub mode_family: ModeFamily,
    /// `gravity`, g0 (m/s2), acting along −Y.
    pub gravity: f64,
    /// `base.mass`, m6 (kg).
    pub base_mass: f64,
    /// `base.inertia`, I6 (kg.m2) about the pivot (the inertial origin).
    pub base_inertia: f64,
    /// `base.radius`, r0 (m): pivot to the arm's root, along the base direction theta6.
    pub base_radius: f64,
    /// `base.centerOfMass`, r6G (m): pivot to the base's mass centre, along theta6.
    pub base_center_of_mass: f64,
    /// `base.attachmentAngle`, alpha (rad): the arm's root tangent is at theta6 + alpha.
    pub base_attachment_angle: f64,
}

impl Default for ArmParams {
    /// The documented defaults: the start values of `modelDescription/FlexibleArm.toml`, where
    /// each one's source is given.
    fn default() -> Self {
        use crate::defaults::arm as d;
        ArmParams {
            length: d::ARM_LENGTH,
            outer_diameter: d::ARM_OUTER_DIAMETER,
            inner_diameter: d::ARM_INNER_DIAMETER,
            youngs_modulus: d::ARM_YOUNGS_MODULUS,
            density: d::ARM_DENSITY,
            damping_ratio: d::ARM_DAMPING_RATIO,
            modes: d::ARM_MODES as usize,
            mode_family: d::ARM_MODE_FAMILY.into(),
            gravity: d::GRAVITY,
            base_mass: d::BASE_MASS,
            base_inertia: d::BASE_INERTIA,
            base_radius: d::BASE_RADIUS,
            base_center_of_mass: d::BASE_CENTER_OF_MASS,
            base_attachment_angle: d::BASE_ATTACHMENT_ANGLE,
        }
    }
}

impl From<crate::defaults::arm::ModeFamily> for ModeFamily {
    fn from(item: crate::defaults::arm::ModeFamily) -> Self {
        match item {
            crate::defaults::arm::ModeFamily::Clamped => ModeFamily::Clamped,
            crate::defaults::arm::ModeFamily::PinnedFree => ModeFamily::PinnedFree,
        }
    }
}

impl ArmParams {
    /// Mass per unit length mu (kg/m) of the tube.
    pub fn mass_per_length(&self) -> f64 {
        self.density * PI / 4.0 * (self.outer_diameter.powi(2) - self.inner_diameter.powi(2))
    }

    /// Bending stiffness EI (N.m2) of the tube.
    pub fn bending_stiffness(&self) -> f64 {
        self.youngs_modulus * PI / 64.0
            * (self.outer_diameter.powi(4) - self.inner_diameter.powi(4))
    }

    /// Checks every parameter; the message names the offending contract parameter.
    pub fn validate(&self) -> Result<(), Error> {
        positive("arm.length", self.length)?;
        positive("arm.outerDiameter", self.outer_diameter)?;
        non_negative("arm.innerDiameter", self.inner_diameter)?;
        if self.inner_diameter >= self.outer_diameter {
            return Err(Error::parameter(
                "arm.innerDiameter",
                "must be less than arm.outerDiameter",
            ));
        }
        positive("arm.youngsModulus", self.youngs_modulus)?;
        positive("arm.density", self.density)?;
        non_negative("arm.dampingRatio", self.damping_ratio)?;
        if self.damping_ratio >= 1.0 {
            return Err(Error::parameter(
                "arm.dampingRatio",
                "must be less than 1 (underdamped modes)",
            ));
        }
        if !(1..=MAX_MODES).contains(&self.modes) {
            return Err(Error::parameter(
                "arm.modes",
                format!("must be 1…{MAX_MODES}, got {}", self.modes),
            ));
        }
        non_negative("gravity", self.gravity)?;
        non_negative("base.mass", self.base_mass)?;
        non_negative("base.inertia", self.base_inertia)?;
        positive("base.radius", self.base_radius)?;
        finite("base.centerOfMass", self.base_center_of_mass)?;
        finite("base.attachmentAngle", self.base_attachment_angle)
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
        let p = ArmParams::default();
        assert!(p.validate().is_ok());
        // Model notes: mu = 0.2694 kg/m, EI = 43.76 N.m2.
        assert!((p.mass_per_length() - 0.2694).abs() < 5e-5);
        assert!((p.bending_stiffness() - 43.76).abs() < 5e-3);
    }

    #[test]
    fn validate_names_the_parameter() {
        let mut p = ArmParams {
            inner_diameter: 0.03,
            ..ArmParams::default()
        };
        let err = p.validate().unwrap_err();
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
        p.inner_diameter = 0.022;
        p.modes = 9;
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("arm.modes"));
        p.modes = 0;
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("arm.modes"));
        p.modes = 4;
        p.length = f64::NAN;
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("arm.length"));
        p.length = 1.5;
        p.base_radius = 0.0;
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("base.radius"));
    }
}
