//! The rod force as a law of the piston's motion, linearized about the piston state it belongs
//! to: what the actuator reports besides the force itself so that the arm integrates the
//! pneumatic spring and the seal friction's slope inside its own implicit step (linearly
//! implicit coupling: Arnold 2010, "Stability of sequential modular time integration methods
//! for coupled multibody system models"; Sicklinger et al. 2014, interface-Jacobian
//! co-simulation). Carried by ordinary signals, so a master that connects them gets it.

use crate::error::Error;
use serde::{Deserialize, Serialize};

/// `F(t, X, V) = force + rate (t − time) − stiffness (X − position) − damping (V − velocity)`.
///
/// All zero but `force`: the force held over the step, as a partner that does not report its
/// law (or a master that does not connect it) leaves it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ForceLaw {
    /// F0 (N): the force at (`time`, `position`, `velocity`).
    pub force: f64,
    /// ∂F/∂t at fixed piston motion (N/s): the flows into the chambers.
    pub rate: f64,
    /// T0 (s): the time the force belongs to.
    pub time: f64,
    /// −∂F/∂X (N/m): the pneumatic spring, positive when it resists extension.
    pub stiffness: f64,
    /// −∂F/∂V (N.s/m): the seal friction's slope, positive when it resists motion.
    pub damping: f64,
    /// X0 (m): the piston position the force belongs to.
    pub position: f64,
    /// V0 (m/s): the piston velocity the force belongs to.
    pub velocity: f64,
    /// The velocity band (m/s) about V0 within which the force falls with `damping`; beyond
    /// it, with `far_damping` (0: no band, linear in V). Eq. 45's slope is steep at V = 0
    /// (19 339 N.s/m at the defaults) and shallow a few cm/s away: linear over a step, it
    /// would brake a breakaway the seal does not.
    #[serde(default)]
    pub damping_band: f64,
    /// −∂F/∂V beyond the band (N.s/m).
    #[serde(default)]
    pub far_damping: f64,
}

impl ForceLaw {
    /// The force `force` held, whatever the piston does.
    pub fn held(force: f64) -> Self {
        ForceLaw {
            force,
            ..ForceLaw::default()
        }
    }

    /// The force at time `t` with the piston at `x`, moving at `v`.
    pub fn at(&self, t: f64, x: f64, v: f64) -> f64 {
        self.force + self.rate * (t - self.time)
            - self.stiffness * (x - self.position)
            - self.velocity_term(v - self.velocity)
    }

    /// The force's fall with the velocity's departure `dv` from V0 (N).
    fn velocity_term(&self, dv: f64) -> f64 {
        let w = self.damping_band;
        if w > 0.0 {
            self.far_damping * dv + (self.damping - self.far_damping) * w * (dv / w).tanh()
        } else {
            self.damping * dv
        }
    }

    /// The same law with its time moved by `dt` (to another clock).
    pub fn shifted(self, dt: f64) -> Self {
        ForceLaw {
            time: self.time + dt,
            ..self
        }
    }

    /// Every coefficient finite, or the first that is not, by its role.
    pub fn check_finite(&self) -> Result<(), Error> {
        let named = [
            ("force", self.force),
            ("rate", self.rate),
            ("time", self.time),
            ("stiffness", self.stiffness),
            ("damping", self.damping),
            ("position", self.position),
            ("velocity", self.velocity),
            ("damping band", self.damping_band),
            ("far damping", self.far_damping),
        ];
        match named.iter().find(|(_, v)| !v.is_finite()) {
            Some((role, v)) => Err(Error::InvalidArgument(format!(
                "the rod force law's {role} is not finite ({v})"
            ))),
            None => Ok(()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::ForceLaw;

    #[test]
    fn the_law_is_its_force_at_its_own_point_and_linear_in_each_argument() {
        let law = ForceLaw {
            force: 100.0,
            rate: 2000.0,
            time: 1.0,
            stiffness: 5e4,
            damping: 300.0,
            position: 0.05,
            velocity: 0.2,
            ..ForceLaw::default()
        };
        assert_eq!(law.at(1.0, 0.05, 0.2), 100.0);
        assert!((law.at(1.001, 0.05, 0.2) - 102.0).abs() < 1e-9);
        assert!((law.at(1.0, 0.051, 0.2) - 50.0).abs() < 1e-9);
        assert!((law.at(1.0, 0.05, 0.3) - 70.0).abs() < 1e-9);
        assert_eq!(law.shifted(-1.0).at(0.0, 0.05, 0.2), 100.0);
        assert_eq!(ForceLaw::held(7.0).at(3.0, 1.0, -2.0), 7.0);
    }

    /// With a band, the slope at V0 is `damping` and far from it `far_damping`, and the
    /// force is odd in the velocity's departure.
    #[test]
    fn a_banded_damping_has_its_two_slopes() {
        let law = ForceLaw {
            damping: 2e4,
            velocity: 0.0,
            damping_band: 0.01,
            far_damping: 100.0,
            ..ForceLaw::default()
        };
        let slope =
            |v: f64, dv: f64| -(law.at(0.0, 0.0, v + dv) - law.at(0.0, 0.0, v - dv)) / (2.0 * dv);
        assert!((slope(0.0, 1e-7) - 2e4).abs() < 1e-3 * 2e4);
        assert!((slope(0.5, 1e-4) - 100.0).abs() < 1e-6 * 100.0);
        assert_eq!(law.at(0.0, 0.0, 0.3), -law.at(0.0, 0.0, -0.3));
    }
}
