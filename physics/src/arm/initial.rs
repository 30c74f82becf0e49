//! The initial state (`initial.state`) and `rod.staticForce` (paper III-C: the system starts at
//! rest at mid-stroke, held there by the chamber pressures).

use super::equations::{BASE, FRAME};
use super::statics::static_equilibrium;
use super::system::ArmSystem;
use super::types::InitialState;
use crate::error::Error;

/// Coordinates at t = 0 (at rest) and the rod force of the static equilibrium.
pub struct Start {
    pub q: Vec<f64>,
    /// F_static (N): with it, the theta6 row balances at rest: F X' = dV/dtheta6 − lambda1 + V'.
    pub static_force: f64,
}

/// The static equilibrium at theta6_0 (statics.rs) gives `rod.staticForce` in both cases: for
/// `undeformed` it is the force of the equilibrium about which the released arm oscillates.
pub fn start(sys: &mut ArmSystem, theta6_0: f64, state: InitialState) -> Result<Start, Error> {
    let equilibrium = static_equilibrium(&sys.bar, theta6_0)?;
    let linkage = sys.linkage(theta6_0)?;
    // Inside the stroke the end stops exert no force at rest.
    let static_force = (equilibrium.base_torque + linkage.dv) / linkage.dx;
    let q = match state {
        InitialState::StaticEquilibrium => equilibrium.q,
        InitialState::Undeformed => {
            let mut q = vec![0.0; sys.coordinates()];
            q[BASE] = theta6_0;
            q[FRAME] = theta6_0 + sys.bar.params.base.attachment_angle;
            q
        }
    };
    Ok(Start { q, static_force })
}
