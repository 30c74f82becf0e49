//! Seal friction of paper eq. 45 with sgn(Xdot) regularised over a tiny velocity band.
//!
//! Eq. 45 jumps by 2 (Kc + alpha) = 6 N at Xdot = 0. A one-step method with error control
//! cannot step over a jump of the right-hand side at an unknown time without shrinking the
//! step to round-off, and the monolithic reference has no event location. So it takes the
//! physics' own eq. 45 regularised (`Friction::force_regularised`):
//! `sgn(v) -> v / sqrt(v^2 + eps^2)` and `|v| -> v sgn_eps(v)`, with eps = [`SIGN_BAND`]: the
//! law is smooth and equals eq. 45 to a relative 1e-6 for |v| >= 1e-3 m/s. The price: "stuck"
//! becomes a very stiff viscous creep, |v| <= eps |F_net| / (Kc + alpha), i.e. below
//! 1e-6 m/s for net forces up to the breakaway force; Radau IIA, being L-stable, integrates
//! that stiffness without instability.

/// Velocity band of the regularised sign, m/s (the module's doc says what it costs), for
/// `physics`' own [`force_regularised`](physics::actuator::types::parameters::Friction::force_regularised).
pub const SIGN_BAND: f64 = 1e-6;

#[cfg(test)]
mod tests {
    use super::*;
    use physics::actuator::types::parameters::Friction;

    fn friction_force(f: &Friction, v: f64) -> f64 {
        f.force_regularised(v, SIGN_BAND)
    }

    /// Away from the band the law is eq. 45 (the actuator's own implementation).
    #[test]
    fn equals_eq_45_outside_the_band() {
        let f = Friction::default();
        for v in [1e-3, 1e-2, 0.3, -0.05] {
            let exact = f.force(v);
            assert!(((friction_force(&f, v) - exact) / exact).abs() < 1e-6);
        }
        assert_eq!(friction_force(&f, 0.0), 0.0);
    }

    /// Inside the band it is odd and monotone: a smooth stand-in for the jump.
    #[test]
    fn is_odd_and_monotone_through_rest() {
        let f = Friction::default();
        let vs: Vec<f64> = (-40..=40).map(|k| k as f64 * 0.1 * SIGN_BAND).collect();
        for w in vs.windows(2) {
            assert!(friction_force(&f, w[1]) > friction_force(&f, w[0]));
        }
        for &v in &vs {
            assert_eq!(friction_force(&f, -v), -friction_force(&f, v));
        }
    }
}
