//! The initial state (`initial.state`) and `rod.staticForce` (paper III-C: the system starts at
//! rest at mid-stroke, held there by the chamber pressures).

use super::equations::{BASE, FRAME};
use super::statics::static_equilibrium;
use super::system::ArmSystem;
use crate::error::Error;
use serde::{Deserialize, Serialize};

/// How the arm starts (contract enumeration `initial.state`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum InitialState {
    /// At rest and sagged under gravity, held by `rod.staticForce` (the default).
    StaticEquilibrium,
    /// At rest with every q_r = 0 and theta from the root constraint: the arm is released.
    Undeformed,
}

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
            q[FRAME] = theta6_0 + sys.bar.params.base_attachment_angle;
            q
        }
    };
    Ok(Start { q, static_force })
}

impl From<crate::defaults::arm::InitialState> for InitialState {
    fn from(item: crate::defaults::arm::InitialState) -> Self {
        match item {
            crate::defaults::arm::InitialState::StaticEquilibrium => {
                InitialState::StaticEquilibrium
            }
            crate::defaults::arm::InitialState::Undeformed => InitialState::Undeformed,
        }
    }
}
