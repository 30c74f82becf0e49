//! The driving mechanism of paper section II-E: the pneumatic cylinder as an oscillating
//! slider-crank pinned to a four-bar that turns the rigid base.
//!
//! Links: 1 ground; 2 barrel, pinned to the ground at A; 3 piston and rod, sliding in the barrel;
//! 4 crank, pinned to the ground at O4 and driven at B by the rod end; 5 coupler from C on the
//! crank to D on the base; 6 the rigid base, pinned at the origin O. One degree of freedom.
//!
//! θ6 is the coordinate, because the arm model's Lagrangian uses it: [`Mechanism::pose`] gives the
//! piston position X(θ6) with dX/dθ6 and d²X/dθ6², [`Mechanism::reduced_inertia`] the links 2–5
//! reduced to θ6 (kinetic energy ½ J θ̇6², gravity potential V). The Newton–Euler equations of
//! eq. 47 for links 2–5 with ideal pins are equivalent to the virtual-work form
//! `J θ̈6 + ½ J' θ̇6² + V' = F · dX/dθ6 + (torque of the base and arm)`, which the arm model
//! assembles; the rod force F enters through dX/dθ6. Link 6's own mass is the arm model's.

mod dynamics;
mod end_stops;
mod geometry;
mod jet;
mod kinematics;

pub use dynamics::Reduced;
pub use end_stops::{end_stop_dissipation, end_stop_force, end_stop_potential, validate_end_stop};
pub use jet::Jet;
pub use kinematics::Pose;

use crate::arm::types::{name, parameters};
use crate::error::Error;
use kinematics::{assemble_four_bar, check_branch, pose_at};
use serde::{Deserialize, Serialize};

/// Standard gravity (m/s²), the default until [`Mechanism::with_gravity`] sets the arm's.
pub const STANDARD_GRAVITY: f64 = 9.81;
/// θ6 of the reference configuration: the arm horizontal, the design's mid-stroke.
const REFERENCE_THETA6: f64 = 0.0;
/// No θ6 farther than this (rad) from the reference has a pose: a rocker linkage cannot turn
/// the base by half a revolution.
const MAX_SPAN: f64 = std::f64::consts::PI;
/// Points at which `new` checks the linkage over the stroke and its margins.
const SCAN_POINTS: usize = 64;
/// Tolerance (m) on X when inverting X(θ6).
const POSITION_TOLERANCE: f64 = 1e-13;
/// Largest Newton step in θ6 (rad) when inverting X(θ6).
const MAX_THETA6_STEP: f64 = 0.2;
/// Distance (m) inside each end of the stroke that bounds [`Mechanism::contact_free_range`]:
/// far above the inversion's tolerance, so X(θ6) is surely inside the stroke there.
const CONTACT_GUARD: f64 = 1e-6;
/// Newton iterations when inverting X(θ6).
const MAX_INVERSE_ITERATIONS: usize = 50;

/// The mechanism with its parameters.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Mechanism {
    params: parameters::Mechanism,
    stroke: f64,
    gravity: f64,
    /// θ6 at X = −margin and at X = stroke + margin.
    theta6_range: (f64, f64),
    /// θ6 at X = `CONTACT_GUARD` and at X = stroke − `CONTACT_GUARD`.
    contact_free: (f64, f64),
}

impl Mechanism {
    /// Builds the mechanism and checks that it assembles, without a toggle and with the rod
    /// extending as θ6 grows, over the whole stroke plus `mechanism.strokeMargin` at each end.
    /// The reference configuration, where the inversion of X(θ6) starts, is θ6 = 0 (the arm
    /// level).
    pub fn new(params: parameters::Mechanism, stroke: f64) -> Result<Self, Error> {
        params.validate()?;
        if !(stroke.is_finite() && stroke > 0.0) {
            return Err(Error::parameter(
                name::CYLINDER_STROKE,
                format!("must be finite and positive, got {stroke}"),
            ));
        }
        let margin = params.stroke_margin;
        let mut mechanism = Self {
            params,
            stroke,
            gravity: STANDARD_GRAVITY,
            theta6_range: (REFERENCE_THETA6, REFERENCE_THETA6),
            contact_free: (REFERENCE_THETA6, REFERENCE_THETA6),
        };
        mechanism.check_extends_upward(&mechanism.pose(REFERENCE_THETA6)?)?;
        let reach = |x: f64| {
            mechanism.theta6_at(x).map_err(|e| Error::Unreachable {
                x,
                source: Box::new(e),
            })
        };
        let range = (reach(-margin)?, reach(stroke + margin)?);
        mechanism.scan(range)?;
        mechanism.contact_free = (reach(CONTACT_GUARD)?, reach(stroke - CONTACT_GUARD)?);
        mechanism.theta6_range = range;
        Ok(mechanism)
    }

    /// Uses the arm's gravity (m/s², along −Y) for the links' potential.
    pub fn with_gravity(mut self, gravity: f64) -> Result<Self, Error> {
        if !(gravity.is_finite() && gravity >= 0.0) {
            return Err(Error::parameter(
                name::GRAVITY,
                format!("must be finite and not negative, got {gravity}"),
            ));
        }
        self.gravity = gravity;
        Ok(self)
    }

    pub fn params(&self) -> &parameters::Mechanism {
        &self.params
    }

    pub fn stroke(&self) -> f64 {
        self.stroke
    }

    pub fn gravity(&self) -> f64 {
        self.gravity
    }

    /// θ6 at X = −margin and at X = stroke + margin: where `new` guarantees a working linkage.
    pub fn theta6_range(&self) -> (f64, f64) {
        self.theta6_range
    }

    /// θ6 interval strictly inside which the piston touches neither end stop (X rises with θ6
    /// over the working range, which `new` checks): there the stops need no pose.
    pub fn contact_free_range(&self) -> (f64, f64) {
        self.contact_free
    }

    /// Piston position and its first two derivatives with respect to θ6, by loop closure in
    /// closed form (the crank pin C where the circles about O4 and D meet, on the side of the
    /// chosen assembly mode): no iteration, so every θ6 costs the same few operations.
    pub fn pose(&self, theta6: f64) -> Result<Pose, Error> {
        if !theta6.is_finite() {
            return Err(Error::Linkage(format!(
                "mechanism: theta6 must be finite, got {theta6}"
            )));
        }
        if (theta6 - REFERENCE_THETA6).abs() > MAX_SPAN {
            return Err(Error::Linkage(format!(
                "mechanism: theta6 = {theta6} rad is beyond any position the linkage can reach"
            )));
        }
        let (theta4, theta5) = assemble_four_bar(&self.params, theta6)?;
        check_branch(&self.params, theta4, theta5)?;
        Ok(pose_at(&self.params, theta6, theta4, theta5))
    }

    /// θ6 at which the piston is at `x` (Newton on X(θ6)), for initialisation.
    pub fn theta6_at(&self, x: f64) -> Result<f64, Error> {
        if !x.is_finite() {
            return Err(Error::Linkage(format!(
                "mechanism: piston position must be finite, got {x}"
            )));
        }
        let mut theta6 = REFERENCE_THETA6;
        for _ in 0..MAX_INVERSE_ITERATIONS {
            let pose = self.pose(theta6)?;
            let error = pose.x - x;
            if error.abs() <= POSITION_TOLERANCE {
                return Ok(theta6);
            }
            self.check_extends_upward(&pose)?;
            let step = -error / pose.dx_dtheta6;
            theta6 += step.clamp(-MAX_THETA6_STEP, MAX_THETA6_STEP);
        }
        Err(Error::Linkage(format!(
            "mechanism: no theta6 found for piston position {x} m"
        )))
    }

    /// Extending the rod must raise the arm: dX/dθ6 > 0.
    fn check_extends_upward(&self, pose: &Pose) -> Result<(), Error> {
        if pose.dx_dtheta6 > 0.0 {
            return Ok(());
        }
        Err(Error::Linkage(format!(
            "mechanism: dX/dtheta6 = {:.4e} m/rad at theta6 = {:.4} rad; extending the rod must \
             raise the arm (check {}, {}/Y)",
            pose.dx_dtheta6,
            pose.theta6,
            name::MECHANISM_CRANK_ROD_ANGLE,
            name::MECHANISM_BARREL_PIVOT_X
        )))
    }

    /// Checks the linkage at evenly spaced θ6 over `range`.
    fn scan(&self, range: (f64, f64)) -> Result<(), Error> {
        for i in 0..=SCAN_POINTS {
            let theta6 = range.0 + (range.1 - range.0) * (i as f64 / SCAN_POINTS as f64);
            self.check_extends_upward(&self.pose(theta6)?)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;
