//! Mass flow through an orifice, paper eqs. 27-28 (isentropic converging nozzle).

use serde::{Deserialize, Serialize};

/// Pressure ratio above which eq. 28 is replaced by a smooth polynomial that reaches zero
/// linearly at equal pressures. Eq. 28 behaves like `sqrt(1 - pr)` there, whose infinite
/// slope at `pr = 1` would wreck Newton's method. The switch sits at `1 - 1e-5` (3 Pa at
/// 3 bar) rather than a coarser 0.999: the linear branch conducts less than the nozzle law
/// it replaces, and with 0.999 an open cushion gap dropped ~10 Pa while the valve filled a
/// chamber, against ~1 Pa now (the nozzle law's own drop is about the dynamic pressure).
pub const LAMINAR_RATIO: f64 = 0.99999;

/// The flow function `mdot = CdA * gamma(pr) * sqrt(k / (R T0)) * p_up` of eqs. 27-28 for one
/// gas, with its constants precomputed.
///
/// `gamma(pr)`, `pr = p_down / p_up`:
/// - choked, `pr < b = (2/(k+1))^(k/(k-1))`: `gamma* = (2/(k+1))^((k+1)/(2(k-1)))`
///   (0.5787 for k = 1.4, as the paper says);
/// - subsonic, eq. 28: `gamma = sqrt(2/(k-1) * (pr^(2/k) - pr^((k+1)/k)))`;
/// - `pr > LAMINAR_RATIO`: `gamma = a s + c s^2`, `s = 1 - pr`, matched to eq. 28 in value and
///   slope (C1), so the flow is linear in the pressure difference at equal pressures.
///
/// Continuous at the critical ratio (eq. 28 has its maximum `gamma*` there) and at equal
/// pressures; flow runs from the higher to the lower pressure.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct FlowFunction {
    kappa: f64,
    /// `sqrt(k / (R T0))`, s/m.
    flow_factor: f64,
    critical_ratio: f64,
    choked_gamma: f64,
    laminar_a: f64,
    laminar_c: f64,
}

impl FlowFunction {
    /// Constants for ratio of specific heats `kappa`, gas constant `r` and inlet temperature `t0`.
    pub fn new(kappa: f64, r: f64, t0: f64) -> Self {
        let mut f = Self {
            kappa,
            flow_factor: (kappa / (r * t0)).sqrt(),
            critical_ratio: (2.0 / (kappa + 1.0)).powf(kappa / (kappa - 1.0)),
            choked_gamma: (2.0 / (kappa + 1.0)).powf((kappa + 1.0) / (2.0 * (kappa - 1.0))),
            laminar_a: 0.0,
            laminar_c: 0.0,
        };
        let s = 1.0 - LAMINAR_RATIO;
        let (g, dg_dpr) = f.nozzle_gamma(LAMINAR_RATIO);
        let dg_ds = -dg_dpr;
        f.laminar_c = (dg_ds * s - g) / (s * s);
        f.laminar_a = (2.0 * g - dg_ds * s) / s;
        f
    }

    /// The critical pressure ratio `b`.
    pub fn critical_ratio(&self) -> f64 {
        self.critical_ratio
    }

    /// `gamma` in the choked regime.
    pub fn choked_gamma(&self) -> f64 {
        self.choked_gamma
    }

    /// Eq. 28 and its derivative with respect to `pr`, for `b <= pr < 1`.
    fn nozzle_gamma(&self, pr: f64) -> (f64, f64) {
        let k = self.kappa;
        let t = pr.powf(1.0 / k); // pr^(1/k)
        let inner = 2.0 / (k - 1.0) * (t * t - pr * t);
        let g = inner.max(0.0).sqrt();
        let d_inner = 2.0 / (k - 1.0) * (2.0 / k * t * t / pr - (k + 1.0) / k * t);
        (g, 0.5 * d_inner / g)
    }

    /// `gamma(pr)` and `d gamma / d pr` for `0 <= pr <= 1` (all three branches).
    pub fn gamma(&self, pr: f64) -> (f64, f64) {
        if pr < self.critical_ratio {
            (self.choked_gamma, 0.0)
        } else if pr <= LAMINAR_RATIO {
            self.nozzle_gamma(pr)
        } else {
            let s = 1.0 - pr;
            (
                s * (self.laminar_a + self.laminar_c * s),
                -(self.laminar_a + 2.0 * self.laminar_c * s),
            )
        }
    }

    /// Mass flow (kg/s) through effective area `cda` (Cd A, m^2) from pressure `pa` to `pb`
    /// (Pa); negative when `pb > pa`. Antisymmetric: `mass_flow(A, a, b) = -mass_flow(A, b, a)`.
    pub fn mass_flow(&self, cda: f64, pa: f64, pb: f64) -> f64 {
        if pa >= pb {
            self.directed(cda, pa, pb)
        } else {
            -self.directed(cda, pb, pa)
        }
    }

    /// Flow from `up` to `down`, `up >= down`.
    fn directed(&self, cda: f64, up: f64, down: f64) -> f64 {
        if up <= 0.0 || cda <= 0.0 {
            return 0.0;
        }
        let (g, _) = self.gamma((down / up).max(0.0));
        cda * g * self.flow_factor * up
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    const R: f64 = 287.05;
    const T0: f64 = 293.15;

    fn air() -> FlowFunction {
        FlowFunction::new(1.4, R, T0)
    }

    /// Eq. 28 exactly as printed, typed independently of the implementation.
    fn eq28(pr: f64, k: f64) -> f64 {
        (2.0 / (k - 1.0)).sqrt()
            * pr.powf((1.0 + k) / (2.0 * k))
            * (pr.powf((1.0 - k) / k) - 1.0).sqrt()
    }

    #[test]
    fn critical_ratio_and_choked_gamma() {
        let f = air();
        assert_relative_eq!(
            f.critical_ratio(),
            (2.0f64 / 2.4).powf(3.5),
            epsilon = 1e-15
        );
        assert!((f.critical_ratio() - 0.52828).abs() < 1e-5);
        assert!((f.choked_gamma() - 0.5787).abs() < 5e-5);
        // The choked value is eq. 28's maximum, reached at the critical ratio.
        assert_relative_eq!(
            eq28(f.critical_ratio(), 1.4),
            f.choked_gamma(),
            epsilon = 1e-12
        );
        assert_relative_eq!(f.gamma(f.critical_ratio()).1, 0.0, epsilon = 1e-7);
    }

    #[test]
    fn subsonic_branch_is_eq28() {
        let f = air();
        for pr in [0.53, 0.7, 0.9, 0.99, 0.999] {
            assert_relative_eq!(f.gamma(pr).0, eq28(pr, 1.4), max_relative = 1e-12);
        }
    }

    #[test]
    fn continuous_at_critical_ratio_and_laminar_switch() {
        let f = air();
        let eps = 1e-12;
        for x in [f.critical_ratio(), LAMINAR_RATIO] {
            let (gl, dl) = f.gamma(x - eps);
            let (gr, dr) = f.gamma(x + eps);
            assert!((gl - gr).abs() < 1e-9, "value jump at {x}");
            assert!(
                (dl - dr).abs() < 1e-3 * dl.abs().max(1.0),
                "slope jump at {x}: {dl} {dr}"
            );
        }
    }

    #[test]
    fn gamma_slope_matches_finite_differences() {
        let f = air();
        for pr in [0.6, 0.95, 0.9995] {
            let h = 1e-7;
            let fd = (f.gamma(pr + h).0 - f.gamma(pr - h).0) / (2.0 * h);
            assert_relative_eq!(f.gamma(pr).1, fd, max_relative = 1e-5);
        }
    }

    #[test]
    fn flow_continuous_and_antisymmetric_at_equal_pressure() {
        let f = air();
        let (a, p) = (1e-5, 3e5);
        assert_eq!(f.mass_flow(a, p, p), 0.0);
        // Flow -> 0 linearly from both sides, with the same slope (C1 through zero flow).
        let d = 1e-4;
        let left = f.mass_flow(a, p - d, p);
        let right = f.mass_flow(a, p + d, p);
        assert!(left < 0.0 && right > 0.0);
        assert_relative_eq!(
            f.mass_flow(a, p + 1e-2, p) / 1e-2,
            right / d,
            max_relative = 1e-2
        );
        assert_relative_eq!(-left / d, right / d, max_relative = 1e-6);
        for (pa, pb) in [(3e5, 1e5), (2e5, 1.9e5), (1e5, 4e5)] {
            assert_eq!(f.mass_flow(a, pa, pb), -f.mass_flow(a, pb, pa));
        }
    }

    #[test]
    fn choked_flow_by_hand() {
        // 10 mm^2 from 0.31 MPa into 0.1 MPa: pr = 0.32 < 0.528, choked.
        let m = air().mass_flow(1e-5, 3.1e5, 1e5);
        let by_hand = 1e-5 * 0.578_704 * (1.4 / (R * T0)).sqrt() * 3.1e5;
        assert_relative_eq!(m, by_hand, max_relative = 1e-5);
    }
}
