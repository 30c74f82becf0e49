//! Seal friction, paper eq. 45, and its implicit solution against the load's admittance.

use super::types::{name, parameters::Friction};
use crate::error::Error;
use std::f64::consts::FRAC_2_PI;

/// Relative bracket width at which the scalar root search stops.
const ROOT_REL_TOL: f64 = 1e-14;
/// Absolute velocity resolution of the root search, m/s.
const ROOT_ABS_TOL: f64 = 1e-16;
/// Iteration cap of the safeguarded Newton/bisection search (bisection alone needs < 110).
const ROOT_MAX_ITER: usize = 200;

/// The friction force and the velocity it goes with, from [`Friction::solve_implicit`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrictionSolution {
    /// F_dv, N.
    pub force: f64,
    /// The piston velocity at the end of the interval, m/s (0 when stuck).
    pub velocity: f64,
    /// The piston sticks: `velocity == 0` and `|force| <= kc + alpha`.
    pub stuck: bool,
}

impl Friction {
    /// Checks that every constant is finite and non-negative.
    pub fn validate(&self) -> Result<(), Error> {
        let named = [
            (name::FRICTION_KV, self.kv),
            (name::FRICTION_KC, self.kc),
            (name::FRICTION_KS, self.ks),
            (name::FRICTION_ALPHA, self.alpha),
            (name::FRICTION_BETA, self.beta),
            (name::FRICTION_DELTA, self.delta),
        ];
        for (name, v) in named {
            if !(v.is_finite() && v >= 0.0) {
                return Err(Error::parameter(
                    name,
                    format!("must be finite and >= 0 (got {v})"),
                ));
            }
        }
        Ok(())
    }

    /// Eq. 45 with sgn(0) = 0: `Kv v + Kc sgn v + (alpha sgn v + Ks (2/pi) atan(beta v)) / (1 + delta |v|)`.
    pub fn force(&self, v: f64) -> f64 {
        let sgn = if v > 0.0 {
            1.0
        } else if v < 0.0 {
            -1.0
        } else {
            0.0
        };
        self.law(v, sgn, v.abs())
    }

    /// Eq. 45 with sgn regularised over the velocity `band`: `sgn v -> v / sqrt(v^2 + band^2)`
    /// and `|v| -> v sgn v`. Smooth and odd, it equals eq. 45 to a relative `band / |v|`, for an
    /// integrator that cannot locate the jump at rest (the monolithic reference of `cosim`).
    pub fn force_regularised(&self, v: f64, band: f64) -> f64 {
        let sgn = v / v.hypot(band);
        self.law(v, sgn, v * sgn)
    }

    /// Eq. 45 for a sign `sgn` and a speed `speed` of `v`.
    fn law(&self, v: f64, sgn: f64, speed: f64) -> f64 {
        self.kv * v
            + self.kc * sgn
            + (self.alpha * sgn + self.ks * FRAC_2_PI * (self.beta * v).atan())
                / (1.0 + self.delta * speed)
    }

    /// d F_dv / d v away from v = 0 (the jump of the sgn terms excluded); at v = 0 the limit
    /// from either side, `Kv + (2/pi) Ks beta - alpha delta`.
    pub fn slope(&self, v: f64) -> f64 {
        let a = v.abs();
        let den = 1.0 + self.delta * a;
        let num = self.alpha + self.ks * FRAC_2_PI * (self.beta * a).atan();
        let dnum = self.ks * FRAC_2_PI * self.beta / (1.0 + (self.beta * a).powi(2));
        self.kv + (dnum * den - num * self.delta) / (den * den)
    }

    /// Largest friction force the piston can hold at rest, `Kc + alpha`.
    pub fn breakaway(&self) -> f64 {
        self.kc + self.alpha
    }

    /// Friction consistent with the motion it produces over the next `h`.
    ///
    /// The load accelerates as `a_free + F / m` with the rod force `F = f_p - F_dv(v1)`, so
    /// the velocity after `h` is `v1 = v* - h F_dv(v1) / m`, `v* = v0 + h (a_free + f_p / m)`.
    /// The residual `(m/h)(v1 - v*) + F_dv(v1)` has a root for `v1 > 0` iff
    /// `(m/h) v* > Kc + alpha`, one for `v1 < 0` iff `(m/h) v* < -(Kc + alpha)`; otherwise
    /// the piston sticks (`v1 = 0`, `F_dv = (m/h) v*`). Requires `m > 0`, `h > 0`.
    pub fn solve_implicit(
        &self,
        f_p: f64,
        v0: f64,
        m: f64,
        a_free: f64,
        h: f64,
    ) -> FrictionSolution {
        let stiffness = m / h;
        let v_star = v0 + h * (a_free + f_p / m);
        let hold = stiffness * v_star;
        if hold.abs() <= self.breakaway() {
            return FrictionSolution {
                force: hold,
                velocity: 0.0,
                stuck: true,
            };
        }
        // The residual is negative at 0 (on v*'s side) and positive at v* (F_dv(v*) has v*'s
        // sign), so [0, v*] brackets a root.
        let residual = |v: f64| stiffness * (v - v_star) + self.force(v);
        let v1 = self.bracketed_root(residual, v_star, stiffness);
        FrictionSolution {
            force: self.force(v1),
            velocity: v1,
            stuck: false,
        }
    }

    /// Safeguarded Newton on `g` over the bracket between 0 (excluded) and `v_star`.
    fn bracketed_root(&self, g: impl Fn(f64) -> f64, v_star: f64, stiffness: f64) -> f64 {
        let sign = v_star.signum();
        let (mut lo, mut hi) = (0.0, v_star.abs()); // in |v|; g(sign*lo) < 0 < g(sign*hi)
        let mut x = 0.5 * hi;
        for _ in 0..ROOT_MAX_ITER {
            let gx = sign * g(sign * x);
            if gx == 0.0 {
                return sign * x;
            }
            if gx < 0.0 {
                lo = x;
            } else {
                hi = x;
            }
            if hi - lo <= ROOT_REL_TOL * hi + ROOT_ABS_TOL {
                break;
            }
            let newton = x - gx / (stiffness + self.slope(x));
            x = if newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
        }
        sign * x
    }

    /// Partial derivatives of F_dv from [`Self::solve_implicit`] with respect to
    /// `(v0, m, a_free)`. With the hold force `H = (m/h) v* = (m/h) v0 + m a_free + f_p`:
    /// stuck, `F_dv = H`; slipping, the residual `g = (m/h) v1 - H + F_dv(v1) = 0` gives by
    /// the implicit function theorem `dF_dv = F'(v1) (dH - v1/h dm) / (m/h + F'(v1))`.
    pub fn implicit_partials(
        &self,
        sol: &FrictionSolution,
        v0: f64,
        m: f64,
        a_free: f64,
        h: f64,
    ) -> [f64; 3] {
        let d_hold = [m / h, v0 / h + a_free, m];
        if sol.stuck {
            return d_hold;
        }
        let fprime = self.slope(sol.velocity);
        let scale = fprime / (m / h + fprime);
        [
            scale * d_hold[0],
            scale * (d_hold[1] - sol.velocity / h),
            scale * d_hold[2],
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn fig3_curve_from_the_formula() {
        let f = Friction::default();
        // Eq. 45 by hand with the Fig. 3 constants.
        for v in [1e-4f64, 1e-3, 0.01, 0.1, 0.5] {
            let by_hand = 250.0 * v
                + 2.0
                + (1.0 + 30.0 * 2.0 / std::f64::consts::PI * (1000.0 * v).atan())
                    / (1.0 + 10.0 * v);
            assert_relative_eq!(f.force(v), by_hand, max_relative = 1e-14);
            assert_eq!(f.force(-v), -f.force(v));
        }
        assert_eq!(f.force(0.0), 0.0);
        // Far from rest the Stribeck term dies out: F -> Kv v + Kc.
        assert!((f.force(100.0) - (250.0 * 100.0 + 2.0)).abs() < 31.0 / 1001.0 + 1e-9);
    }

    #[test]
    fn slope_at_rest() {
        let f = Friction::default();
        let h = 1e-9;
        let fd = (f.force(2.0 * h) - f.force(h)) / h;
        assert!((fd - 19_350.0).abs() < 0.001 * 19_350.0, "slope {fd}");
        assert_relative_eq!(
            f.slope(0.0),
            250.0 + 2.0 / std::f64::consts::PI * 30.0 * 1000.0 - 10.0,
            epsilon = 1e-9
        );
        for v in [1e-3, 0.02, -0.3] {
            let d = 1e-7;
            let fd = (f.force(v + d) - f.force(v - d)) / (2.0 * d);
            assert_relative_eq!(f.slope(v), fd, max_relative = 1e-5);
        }
    }

    #[test]
    fn implicit_solution_satisfies_its_equations() {
        let f = Friction::default();
        let (m, h) = (3.0, 1e-3);
        for (f_p, v0, a) in [
            (200.0, 0.01, 0.0),
            (-80.0, 0.0, 5.0),
            (1.0, 0.0, 0.0),
            (0.0, -0.2, 0.0),
        ] {
            let s = f.solve_implicit(f_p, v0, m, a, h);
            let v1 = v0 + h * (a + (f_p - s.force) / m);
            if s.stuck {
                assert_eq!(s.velocity, 0.0);
                assert!(v1.abs() < 1e-15, "stuck but v1 = {v1}");
                assert!(s.force.abs() <= f.breakaway());
            } else {
                assert_relative_eq!(v1, s.velocity, epsilon = 1e-14);
                assert_relative_eq!(s.force, f.force(s.velocity), epsilon = 1e-12);
            }
        }
    }

    #[test]
    fn implicit_partials_match_finite_differences() {
        let f = Friction::default();
        let h = 1e-3;
        for (f_p, v0, m, a) in [
            (200.0, 0.01, 3.0, 1.0),
            (1.0, 0.0, 3.0, 0.2),
            (-50.0, -0.05, 0.5, 0.0),
        ] {
            let s = f.solve_implicit(f_p, v0, m, a, h);
            let p = f.implicit_partials(&s, v0, m, a, h);
            let at = |v0: f64, m: f64, a: f64| f.solve_implicit(f_p, v0, m, a, h).force;
            let (dv, dm, da) = (1e-7, 1e-6, 1e-4);
            let fd = [
                (at(v0 + dv, m, a) - at(v0 - dv, m, a)) / (2.0 * dv),
                (at(v0, m + dm, a) - at(v0, m - dm, a)) / (2.0 * dm),
                (at(v0, m, a + da) - at(v0, m, a - da)) / (2.0 * da),
            ];
            for i in 0..3 {
                assert_relative_eq!(p[i], fd[i], max_relative = 1e-5, epsilon = 1e-6);
            }
        }
    }

    #[test]
    fn negative_constant_is_rejected_by_name() {
        let f = Friction {
            kv: -1.0,
            ..Default::default()
        };
        let err = f.validate().unwrap_err();
        assert!(matches!(
            err,
            crate::Error::InvalidParameter {
                name: "friction.Kv",
                ..
            }
        ));
        assert_eq!(
            err.to_string(),
            "friction.Kv must be finite and >= 0 (got -1)"
        );
    }
}
