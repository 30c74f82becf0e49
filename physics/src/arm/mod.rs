//! The flexible bar and rigid base of the FlexibleArm (paper II-A to II-C).
//!
//! - [`types`]: the parameters, inputs and outputs, generated from the declaration.
//! - [`params`]: what the bar's and base's parameters give, and their checks.
//! - [`modes`]: assumed modes psi_r (II-B).
//! - [`integrals`]: coefficient integrals of eqs. 9–16, once, by Gauss–Legendre quadrature.
//! - [`equations`]: M(q) zdot = h(q, z) + Q, re-derived from eqs. 1–5 (see its doc).
//! - [`constraint`]: the scalar root constraint, eq. 18.
//! - [`locked`]: natural frequencies and modal damping with the base locked.
//! - [`statics`]: static equilibrium under gravity with the base locked.
//! - [`mechanism`]: the driving six-bar linkage (II-E).
//! - [`linkage`]: the linkage as functions of theta6, tabulated for speed.
//! - [`system`]: bar, base, mechanism and end stops as one GGL system (eqs. 22–25).
//! - [`initial`], [`outputs`], [`model`]: the FlexibleArm model, its start and its outputs.

pub mod constraint;
pub mod equations;
pub mod initial;
pub mod integrals;
pub mod linkage;
pub mod locked;
pub mod mechanism;
pub mod model;
pub mod modes;
pub mod outputs;
pub mod params;
pub mod statics;
pub mod system;
pub mod types;

use crate::error::Error;
use constraint::RootConstraint;
use equations::{ArmEquations, BaseInertia, FIRST_MODE};
use integrals::Coefficients;
use locked::LockedModes;
use modes::{AssumedModes, ModeShapes};
use serde::{Deserialize, Serialize};
use types::Parameters;

/// Everything about the bar and base that is fixed once the parameters are: modes, coefficient
/// integrals, equations, constraint and locked-base modes.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct FlexibleBar {
    /// The validated parameters (the bar reads `arm.*`, `base.*` and `gravity`).
    pub params: Parameters,
    /// psi_r of eq. 2.
    pub modes: AssumedModes,
    /// M(q), h(q, z), energies.
    pub equations: ArmEquations,
    /// f(q) of eq. 24.
    pub constraint: RootConstraint,
    /// Locked-base frequencies and shapes.
    pub locked: LockedModes,
    /// psi_r(L), for the tip outputs of every step.
    tip_shape: Vec<f64>,
}

impl FlexibleBar {
    /// Validates the parameters and precomputes everything (integrals, eigen-analysis).
    pub fn new(params: &Parameters) -> Result<Self, Error> {
        params.validate_bar()?;
        let (arm, base) = (&params.arm, &params.base);
        let n = arm.mode_count()?;
        let modes = AssumedModes::new(arm.mode_family, n, arm.length);
        let coefficients = Coefficients::compute(
            &modes,
            arm.mass_per_length(),
            arm.bending_stiffness(),
            arm.length,
            base.radius,
            params.gravity,
        );
        let locked = LockedModes::compute(&coefficients, arm.damping_ratio)?;
        let constraint =
            RootConstraint::new(coefficients.root_slope.clone(), base.attachment_angle);
        let inertia = BaseInertia {
            inertia: base.inertia,
            mass: base.mass,
            center_of_mass: base.center_of_mass,
        };
        let equations = ArmEquations::new(coefficients, inertia, locked.damping.clone());
        let tip_shape = (0..n).map(|r| modes.eval(r, arm.length).value).collect();
        Ok(Self {
            params: *params,
            modes,
            equations,
            constraint,
            locked,
            tip_shape,
        })
    }

    /// v(x) of eq. 2 (m).
    pub fn deflection(&self, x: f64, q: &[f64]) -> f64 {
        self.sum_modes(q, |r| self.modes.eval(r, x).value)
    }

    /// v''(x) (1/m); the surface strain of eq. 48 on the +v side is −(D/2) v''.
    pub fn curvature(&self, x: f64, q: &[f64]) -> f64 {
        self.sum_modes(q, |r| self.modes.eval(r, x).curvature)
    }

    /// Transverse offset of the free end from the root tangent line (m), −L sin b + v(L) cos b
    /// with b = atan(v'(0)); the foreshortening u(L) would add a third-order term, dropped.
    pub fn tip_deflection_from_root(&self, q: &[f64]) -> f64 {
        let b = self.constraint.root_angle(q);
        let tip = self.sum_modes(q, |r| self.tip_shape[r]);
        -self.params.arm.length * b.sin() + tip * b.cos()
    }

    fn sum_modes(&self, q: &[f64], f: impl Fn(usize) -> f64) -> f64 {
        (0..self.modes.count())
            .map(|r| f(r) * q[FIRST_MODE + r])
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn invalid_parameters_are_reported_not_panicked() {
        let mut p = Parameters::default();
        p.arm.outer_diameter = -1.0;
        let err = FlexibleBar::new(&p).unwrap_err().to_string();
        assert!(err.starts_with("arm.outerDiameter"), "{err}");
    }

    /// The whole bundle survives a serialisation round trip (FMU state snapshots).
    #[test]
    fn serialises_and_restores() {
        let bar = FlexibleBar::new(&Parameters::default()).expect("defaults");
        let bytes = postcard::to_stdvec(&bar).expect("serialise");
        let back: FlexibleBar = postcard::from_bytes(&bytes).expect("deserialise");
        let q = [1.5, 0.0, 0.01, -0.002, 0.0005, 0.0];
        assert_eq!(
            bar.tip_deflection_from_root(&q),
            back.tip_deflection_from_root(&q)
        );
        assert_eq!(
            bar.equations.potential_energy(&q),
            back.equations.potential_energy(&q)
        );
    }

    /// v(x) and v''(x) are the modal sums of eq. 2 and its second derivative; tip offset from
    /// the root tangent is v(L) − L v'(0) to first order.
    #[test]
    fn shape_outputs_follow_eq_2() {
        let bar = FlexibleBar::new(&Parameters::default()).expect("defaults");
        let q = [0.0, 0.0, 1e-6, -2e-7, 0.0, 3e-8];
        let l = bar.params.arm.length;
        let slope: f64 = (0..4)
            .map(|r| bar.modes.eval(r, 0.0).slope * q[2 + r])
            .sum();
        let linear = bar.deflection(l, &q) - l * slope;
        assert!((bar.tip_deflection_from_root(&q) - linear).abs() < 1e-12 * linear.abs().max(1e-9));
        let h = 1e-4;
        let x = 0.6;
        let fd = (bar.deflection(x + h, &q) - 2.0 * bar.deflection(x, &q)
            + bar.deflection(x - h, &q))
            / (h * h);
        assert!((fd - bar.curvature(x, &q)).abs() < 1e-6 * bar.curvature(x, &q).abs());
    }
}
