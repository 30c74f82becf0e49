//! Position, velocity and acceleration analysis of the six-bar (paper II-E, Raven's method).
//!
//! Loop closure of the four-bar ground–4–5–6, written with θ6 as the input:
//! `r_D e(θ6 + α_D) = O4 + r_C e(θ4) + l5 e(θ5)`, two equations for θ4 and θ5, solved in closed
//! form (C is where the circles of radius r_C about O4 and l5 about D meet). The slider-crank
//! loop `A + (l_ret + X) e(θ2) = B(θ4)` is then explicit: X and θ2 are the length and direction
//! of B − A. Differentiating the four-bar loop once and twice gives two 2×2 linear systems with
//! the matrix `[r_C e⊥(θ4), l5 e⊥(θ5)]`.

use super::jet::{acute_angle, cross, unit, unit_perp, Jet, PointJet};
use crate::arm::types::{name, parameters};
use crate::error::Error;
use nalgebra::Vector2;

/// |sin(θ5 − θ4)| below this is a toggle position of the four-bar: θ6 cannot move on.
const TOGGLE_SINE: f64 = 1e-6;

/// The mechanism's configuration at one θ6, with derivatives with respect to θ6.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// The coordinate this pose was computed for (rad).
    pub theta6: f64,
    /// Piston position X (m): |B − A| − retracted length.
    pub x: f64,
    /// dX/dθ6 (m/rad): the lever arm of the rod force on θ6 (virtual work).
    pub dx_dtheta6: f64,
    /// d²X/dθ6² (m/rad²).
    pub d2x_dtheta6: f64,
    /// Direction of the cylinder axis A → B: the angle of links 2 and 3.
    pub theta2: Jet,
    /// Angle of the crank line O4 → C (link 4).
    pub theta4: Jet,
    /// Angle of the coupler C → D (link 5).
    pub theta5: Jet,
    /// Acute angle between the rod axis and the crank arm O4–B (rad).
    pub transmission_rod_crank: f64,
    /// Acute angle between the coupler and the base's arm O–D (rad): the four-bar's
    /// transmission angle with the crank driving the base.
    pub transmission_coupler_base: f64,
    /// Acute angle between the coupler and the crank arm O4–C (rad); zero is the toggle where θ6
    /// reaches an extreme.
    pub transmission_coupler_crank: f64,
    /// |loop-closure residual| of the four-bar at the solution (m).
    pub loop_residual: f64,
    pub(crate) b: PointJet,
    pub(crate) c: PointJet,
}

impl Pose {
    /// Ẋ for a given θ̇6.
    pub fn x_dot(&self, theta6_dot: f64) -> f64 {
        self.dx_dtheta6 * theta6_dot
    }

    /// Ẍ for given θ̇6 and θ̈6.
    pub fn x_ddot(&self, theta6_dot: f64, theta6_ddot: f64) -> f64 {
        self.dx_dtheta6 * theta6_ddot + self.d2x_dtheta6 * theta6_dot * theta6_dot
    }
}

fn crank_pivot(p: &parameters::Mechanism) -> Vector2<f64> {
    Vector2::new(p.crank_pivot_x, p.crank_pivot_y)
}

fn barrel_pivot(p: &parameters::Mechanism) -> Vector2<f64> {
    Vector2::new(p.barrel_pivot_x, p.barrel_pivot_y)
}

/// The base's coupler pin D as a function of θ6.
fn base_pin(p: &parameters::Mechanism, theta6: f64) -> PointJet {
    PointJet::fixed(Vector2::zeros()).offset(
        p.base_pin_radius,
        Jet::coordinate(theta6).shifted(p.base_pin_angle),
    )
}

/// Solves `m4 a + m5 b = rhs` for (a, b) by Cramer's rule.
fn solve2(m4: &Vector2<f64>, m5: &Vector2<f64>, rhs: &Vector2<f64>) -> (f64, f64) {
    let det = cross(m4, m5);
    (cross(rhs, m5) / det, cross(m4, rhs) / det)
}

/// The four-bar loop residual D − O4 − r_C e(θ4) − l5 e(θ5).
fn residual(p: &parameters::Mechanism, d: &Vector2<f64>, theta4: f64, theta5: f64) -> Vector2<f64> {
    d - crank_pivot(p) - p.crank_radius * unit(theta4) - p.coupler_length * unit(theta5)
}

/// Checks that the four-bar is away from a toggle and in the chosen assembly mode.
pub fn check_branch(p: &parameters::Mechanism, theta4: f64, theta5: f64) -> Result<(), Error> {
    let sine = (theta5 - theta4).sin();
    if sine.abs() < TOGGLE_SINE {
        return Err(Error::Linkage(
            "the four-bar is at a toggle position (coupler along the crank)".into(),
        ));
    }
    if sine.signum() != p.assembly_mode {
        return Err(Error::Linkage(
            "the four-bar is in the other assembly mode".into(),
        ));
    }
    Ok(())
}

/// Closed-form assembly of the four-bar at θ6 (intersection of the circles about O4 and D) in
/// the chosen assembly mode.
pub fn assemble_four_bar(p: &parameters::Mechanism, theta6: f64) -> Result<(f64, f64), Error> {
    let d = base_pin(p, theta6).p;
    let w = d - crank_pivot(p);
    let dist = w.norm();
    let (rc, l5) = (p.crank_radius, p.coupler_length);
    if dist > rc + l5 {
        return Err(Error::Linkage(format!(
            "{} = {l5} m is too short: with {} = {rc} m \
             it cannot reach from the crank to the base pin {dist:.4} m away at theta6 = {theta6}",
            name::MECHANISM_COUPLER_LENGTH,
            name::MECHANISM_CRANK_RADIUS
        )));
    }
    if dist < (rc - l5).abs() {
        return Err(Error::Linkage(format!(
            "{} = {l5} m does not fit {} = {rc} m: the base \
             pin is only {dist:.4} m from the crank pivot at theta6 = {theta6}",
            name::MECHANISM_COUPLER_LENGTH,
            name::MECHANISM_CRANK_RADIUS
        )));
    }
    let along = (rc * rc - l5 * l5 + dist * dist) / (2.0 * dist);
    let across = (rc * rc - along * along).max(0.0).sqrt();
    let (w_hat, w_perp) = (w / dist, Vector2::new(-w.y, w.x) / dist);
    // (C − O4) × (D − C) = −side · across · dist, so this side gives the chosen mode.
    let side = -p.assembly_mode;
    let c_rel = along * w_hat + side * across * w_perp;
    let theta4 = c_rel.y.atan2(c_rel.x);
    let coupler = w - c_rel;
    Ok((theta4, coupler.y.atan2(coupler.x)))
}

/// The full pose at θ6 from a solved four-bar (θ4, θ5): rates, accelerations, piston position.
pub fn pose_at(p: &parameters::Mechanism, theta6: f64, theta4: f64, theta5: f64) -> Pose {
    let d = base_pin(p, theta6);
    let m4 = p.crank_radius * unit_perp(theta4);
    let m5 = p.coupler_length * unit_perp(theta5);
    let (d4, d5) = solve2(&m4, &m5, &d.d1);
    let centripetal =
        p.crank_radius * d4 * d4 * unit(theta4) + p.coupler_length * d5 * d5 * unit(theta5);
    let (dd4, dd5) = solve2(&m4, &m5, &(d.d2 + centripetal));
    let theta4 = Jet {
        value: theta4,
        d1: d4,
        d2: dd4,
    };
    let theta5 = Jet {
        value: theta5,
        d1: d5,
        d2: dd5,
    };
    let o4 = PointJet::fixed(crank_pivot(p));
    let c = o4.offset(p.crank_radius, theta4);
    let b = o4.offset(p.crank_rod_radius, theta4.shifted(p.crank_rod_angle));
    let axis = b.minus(&PointJet::fixed(barrel_pivot(p)));
    let length = axis.norm();
    let coupler = d.p - c.p;
    Pose {
        theta6,
        x: length.value - p.retracted_length,
        dx_dtheta6: length.d1,
        d2x_dtheta6: length.d2,
        theta2: axis.angle(),
        theta4,
        theta5,
        transmission_rod_crank: acute_angle(&axis.p, &(b.p - o4.p)),
        transmission_coupler_base: acute_angle(&coupler, &d.p),
        transmission_coupler_crank: acute_angle(&coupler, &(c.p - o4.p)),
        loop_residual: residual(p, &d.p, theta4.value, theta5.value).norm(),
        b,
        c,
    }
}
