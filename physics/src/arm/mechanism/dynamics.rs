//! Links 2–5 reduced to θ6 by virtual work (equivalent to their Newton–Euler equations, eq. 47).
//!
//! With every centre of mass p_i(θ6) and link angle θ_i(θ6) known from the position analysis,
//! the kinetic energy of links 2–5 is ½ J θ̇6² with J = Σ m_i |dp_i/dθ6|² + I_i (dθ_i/dθ6)², and
//! their gravity potential is V = Σ m_i g Y_i (zero at Y = 0). Lagrange's equation for θ6 then
//! holds the term J θ̈6 + ½ J' θ̇6² + V' on the left, which is what summing eq. 47 over the links
//! with ideal pins gives after the pin forces cancel in the virtual work.

use super::jet::{Jet, PointJet};
use super::kinematics::Pose;
use super::Mechanism;
use crate::error::Error;
use nalgebra::Vector2;

/// Links 2–5 reduced to θ6.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reduced {
    /// J(θ6), kg·m²: kinetic energy ½ J θ̇6².
    pub j: f64,
    /// dJ/dθ6, kg·m²/rad.
    pub dj_dtheta6: f64,
    /// V(θ6), J: gravity potential of links 2–5, zero at Y = 0.
    pub v: f64,
    /// dV/dθ6, N·m/rad.
    pub dv_dtheta6: f64,
}

impl Reduced {
    /// Kinetic energy of links 2–5 at θ̇6 (J).
    pub fn kinetic_energy(&self, theta6_dot: f64) -> f64 {
        0.5 * self.j * theta6_dot * theta6_dot
    }

    /// The generalised force on θ6 that links 2–5 add to the right-hand side of the arm's
    /// equation besides J θ̈6: −(½ J' θ̇6² + V') (N·m).
    pub fn generalized_force(&self, theta6_dot: f64) -> f64 {
        -(0.5 * self.dj_dtheta6 * theta6_dot * theta6_dot + self.dv_dtheta6)
    }
}

/// Mass, moment of inertia about the centre of mass, centre of mass and angle of one link.
pub(super) struct Body {
    pub mass: f64,
    pub inertia: f64,
    pub center: PointJet,
    pub angle: Jet,
}

impl Mechanism {
    /// The links 2–5 reduced to θ6: J, dJ/dθ6, V, dV/dθ6.
    pub fn reduced_inertia(&self, theta6: f64) -> Result<Reduced, Error> {
        Ok(self.reduce(&self.pose(theta6)?))
    }

    /// As [`Mechanism::reduced_inertia`], for a pose the caller already has.
    pub fn reduce(&self, pose: &Pose) -> Reduced {
        let g = self.gravity();
        self.bodies(pose)
            .iter()
            .fold(Reduced::default(), |acc, body| Reduced {
                j: acc.j
                    + body.mass * body.center.d1.norm_squared()
                    + body.inertia * body.angle.d1 * body.angle.d1,
                dj_dtheta6: acc.dj_dtheta6
                    + 2.0 * body.mass * body.center.d1.dot(&body.center.d2)
                    + 2.0 * body.inertia * body.angle.d1 * body.angle.d2,
                v: acc.v + body.mass * g * body.center.p.y,
                dv_dtheta6: acc.dv_dtheta6 + body.mass * g * body.center.d1.y,
            })
    }

    /// Links 2 (barrel), 3 (piston and rod), 4 (crank), 5 (coupler), in that order.
    pub(super) fn bodies(&self, pose: &Pose) -> [Body; 4] {
        let p = self.params();
        let a = PointJet::fixed(Vector2::new(p.barrel_pivot_x, p.barrel_pivot_y));
        let o4 = PointJet::fixed(Vector2::new(p.crank_pivot_x, p.crank_pivot_y));
        [
            Body {
                mass: p.barrel_mass,
                inertia: p.barrel_inertia,
                center: a.offset(p.barrel_center_of_mass, pose.theta2),
                angle: pose.theta2,
            },
            Body {
                mass: p.rod_mass,
                inertia: p.rod_inertia,
                center: pose.b.offset(-p.rod_center_of_mass, pose.theta2),
                angle: pose.theta2,
            },
            Body {
                mass: p.crank_mass,
                inertia: p.crank_inertia,
                center: o4.offset(
                    p.crank_center_of_mass_radius,
                    pose.theta4.shifted(p.crank_center_of_mass_angle),
                ),
                angle: pose.theta4,
            },
            Body {
                mass: p.coupler_mass,
                inertia: p.coupler_inertia,
                center: pose.c.offset(p.coupler_center_of_mass, pose.theta5),
                angle: pose.theta5,
            },
        ]
    }
}
