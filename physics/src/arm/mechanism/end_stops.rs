//! The cylinder's mechanical end stops at X = 0 and X = stroke as a penalty contact law.
//!
//! With penetration δ (−X below 0, X − stroke above the stroke) and its rate δ̇, the normal force is
//! `F_n = max(0, k δ + c s(δ) δ̇)`, `s(δ) = min(δ / δ_ramp, 1)`. The ramp s makes the force
//! continuous in (X, Ẋ) at first contact (a plain k δ + c δ̇ would jump by c δ̇ there), and the
//! max keeps the stop from pulling the piston back as it leaves (no sticking). The force is C0,
//! not C1, at δ = 0. Power balance: F Ẋ = −d/dt(½ k δ²) − (F_n − k δ) δ̇, and (F_n − k δ) δ̇ ≥ 0
//! in every case, so the law only stores (½ k δ²) and dissipates.

use crate::arm::types::name;
use crate::error::Error;

/// Penetration over which the damping is ramped in (m): small against the penetrations of
/// 1e5…1e7 N/m stops under the arm's load (millimetres), large against round-off.
pub const DAMPING_RAMP_DEPTH: f64 = 1e-4;

/// Penetration δ ≥ 0, its rate, and the direction (+1 at X = 0, −1 at the stroke end) in which
/// the stop pushes the piston.
fn penetration(x: f64, xdot: f64, stroke: f64) -> Option<(f64, f64, f64)> {
    if x < 0.0 {
        Some((-x, -xdot, 1.0))
    } else if x > stroke {
        Some((x - stroke, xdot, -1.0))
    } else {
        None
    }
}

/// The state of one contact.
#[derive(Default)]
struct Contact {
    /// Normal force F_n ≥ 0 (N).
    normal: f64,
    /// F_n − k δ: the damping part, and minus the spring where the max cuts the force off (N).
    beyond_spring: f64,
    /// Penetration rate δ̇ (m/s).
    rate: f64,
    /// +1 at X = 0, −1 at X = stroke: the direction of the force on the piston along X.
    direction: f64,
}

fn contact(x: f64, xdot: f64, stroke: f64, stiffness: f64, damping: f64) -> Contact {
    let Some((delta, rate, direction)) = penetration(x, xdot, stroke) else {
        return Contact::default();
    };
    let ramp = (delta / DAMPING_RAMP_DEPTH).min(1.0);
    let normal = (stiffness * delta + damping * ramp * rate).max(0.0);
    Contact {
        normal,
        beyond_spring: normal - stiffness * delta,
        rate,
        direction,
    }
}

/// Force of the end stops on the piston along +X (N): zero inside the stroke, pushing the
/// piston back inside beyond either end.
pub fn end_stop_force(x: f64, xdot: f64, stroke: f64, stiffness: f64, damping: f64) -> f64 {
    let c = contact(x, xdot, stroke, stiffness, damping);
    c.direction * c.normal
}

/// Energy stored in the end-stop spring, ½ k δ² (J).
pub fn end_stop_potential(x: f64, stroke: f64, stiffness: f64) -> f64 {
    penetration(x, 0.0, stroke).map_or(0.0, |(delta, _, _)| 0.5 * stiffness * delta * delta)
}

/// Power taken out by the end stops (W, never negative): end_stop_force · Ẋ plus
/// d/dt end_stop_potential, with the sign reversed.
pub fn end_stop_dissipation(x: f64, xdot: f64, stroke: f64, stiffness: f64, damping: f64) -> f64 {
    let c = contact(x, xdot, stroke, stiffness, damping);
    c.beyond_spring * c.rate
}

/// Checks `endStop.stiffness` and `endStop.damping`.
pub fn validate_end_stop(stiffness: f64, damping: f64) -> Result<(), Error> {
    for (name, value) in [
        (name::END_STOP_STIFFNESS, stiffness),
        (name::END_STOP_DAMPING, damping),
    ] {
        if !(value.is_finite() && value >= 0.0) {
            return Err(Error::parameter(
                name,
                format!("must be finite and not negative, got {value}"),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const STROKE: f64 = 0.102;
    const STIFFNESS: f64 = 1e6;
    const MASS: f64 = 5.0;

    #[test]
    fn no_force_inside_the_stroke() {
        for x in [0.0, 1e-9, 0.05, STROKE] {
            for v in [-2.0, 0.0, 2.0] {
                assert_eq!(end_stop_force(x, v, STROKE, STIFFNESS, 1e3), 0.0);
                assert_eq!(end_stop_dissipation(x, v, STROKE, STIFFNESS, 1e3), 0.0);
            }
        }
    }

    #[test]
    fn force_opposes_penetration_and_never_pulls() {
        let delta = 1e-3;
        let spring = STIFFNESS * delta;
        let lower = end_stop_force(-delta, 0.0, STROKE, STIFFNESS, 0.0);
        let upper = end_stop_force(STROKE + delta, 0.0, STROKE, STIFFNESS, 0.0);
        assert!((lower - spring).abs() < 1e-9 && (upper + spring).abs() < 1e-9);
        // Leaving faster than the spring can push: the stop lets go instead of pulling.
        assert_eq!(end_stop_force(-delta, 100.0, STROKE, STIFFNESS, 1e5), 0.0);
        assert_eq!(
            end_stop_force(STROKE + delta, -100.0, STROKE, STIFFNESS, 1e5),
            0.0
        );
        // Continuous at first contact even when arriving fast.
        assert!(end_stop_force(-1e-12, -2.0, STROKE, STIFFNESS, 1e5).abs() < 1e-2);
    }

    /// A mass dropped onto a stop at 0.5 m/s, by RK4 with the dissipated energy as a third state.
    fn bounce(damping: f64, at_upper_end: bool) -> (f64, f64) {
        let (x0, v0) = if at_upper_end {
            (STROKE - 1e-3, 0.5)
        } else {
            (1e-3, -0.5)
        };
        let rhs = |s: [f64; 3]| {
            [
                s[1],
                end_stop_force(s[0], s[1], STROKE, STIFFNESS, damping) / MASS,
                end_stop_dissipation(s[0], s[1], STROKE, STIFFNESS, damping),
            ]
        };
        let add =
            |s: [f64; 3], k: [f64; 3], h: f64| [s[0] + h * k[0], s[1] + h * k[1], s[2] + h * k[2]];
        let h = 1e-7;
        let mut s = [x0, v0, 0.0];
        let energy = |s: [f64; 3]| {
            0.5 * MASS * s[1] * s[1] + end_stop_potential(s[0], STROKE, STIFFNESS) + s[2]
        };
        let mut worst: f64 = 0.0;
        while s[1] * v0 > 0.0 || !(0.0..=STROKE).contains(&s[0]) {
            let k1 = rhs(s);
            let k2 = rhs(add(s, k1, h / 2.0));
            let k3 = rhs(add(s, k2, h / 2.0));
            let k4 = rhs(add(s, k3, h));
            for i in 0..3 {
                s[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
            }
            worst = worst.max((energy(s) - 0.5 * MASS * v0 * v0).abs());
        }
        (s[1] / v0, worst / (0.5 * MASS * v0 * v0))
    }

    #[test]
    fn undamped_stop_returns_the_energy() {
        for upper in [false, true] {
            let (ratio, balance) = bounce(0.0, upper);
            assert!((ratio + 1.0).abs() < 1e-6, "rebound ratio {ratio}");
            assert!(balance < 1e-6, "{balance}");
        }
    }

    #[test]
    fn damping_dissipates_and_the_balance_closes() {
        for upper in [false, true] {
            let (ratio, balance) = bounce(2e3, upper);
            eprintln!("damped rebound ratio {ratio:.4}, energy balance {balance:e}");
            assert!(ratio < 0.0 && ratio > -0.95, "rebound ratio {ratio}");
            assert!(balance < 1e-6, "{balance}");
        }
    }

    #[test]
    fn bad_parameters_are_named() {
        assert!(validate_end_stop(-1.0, 0.0)
            .unwrap_err()
            .to_string()
            .starts_with("endStop.stiffness must be finite and not negative"));
        assert!(validate_end_stop(1.0, f64::NAN)
            .unwrap_err()
            .to_string()
            .starts_with("endStop.damping"));
        assert!(validate_end_stop(1e6, 1e3).is_ok());
    }
}
