//! The mode values the FlexibleArm's outputs read, computed once.

use super::equations::{BASE, FIRST_MODE, FRAME};
use super::integrals::composite_rule;
use super::modes::ModeShapes;
use super::params::MAX_MODES;
use super::FlexibleBar;
use serde::{Deserialize, Serialize};

/// Number of strain gauges (`gauge.position[1…8]`, `strain[1…8]`).
pub const GAUGES: usize = 8;

/// Mode values at the free end and at the gauges.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Probes {
    modes: usize,
    length: f64,
    base_radius: f64,
    /// D/2 (m): the gauges sit on the outer surface.
    half_diameter: f64,
    /// psi_r(L).
    tip_value: [f64; MAX_MODES],
    /// psi_r'(L).
    tip_slope: [f64; MAX_MODES],
    /// S_rs = int_0^L psi_r' psi_s' dx: the foreshortening of the free end is u(L) = −q'Sq/2.
    tip_stretch: [[f64; MAX_MODES]; MAX_MODES],
    /// psi_r''(x_i) per gauge i.
    gauge_curvature: [[f64; MAX_MODES]; GAUGES],
}

/// Point kinematics along the moving frame's axes (e(theta), e(theta + 90°)).
struct FrameVector {
    along: f64,
    across: f64,
}

impl Probes {
    /// Evaluates the modes at x = L and at the gauges; integrates S by Gauss–Legendre.
    pub fn new(bar: &FlexibleBar, gauges: &[f64; GAUGES]) -> Self {
        let n = bar.modes.count();
        let l = bar.params.arm.length;
        let mut p = Self {
            modes: n,
            length: l,
            base_radius: bar.params.base.radius,
            half_diameter: bar.params.arm.outer_diameter / 2.0,
            tip_value: [0.0; MAX_MODES],
            tip_slope: [0.0; MAX_MODES],
            tip_stretch: [[0.0; MAX_MODES]; MAX_MODES],
            gauge_curvature: [[0.0; MAX_MODES]; GAUGES],
        };
        for r in 0..n {
            let tip = bar.modes.eval(r, l);
            p.tip_value[r] = tip.value;
            p.tip_slope[r] = tip.slope;
            for (i, &x) in gauges.iter().enumerate() {
                p.gauge_curvature[i][r] = bar.modes.eval(r, x).curvature;
            }
        }
        let (nodes, weights) = composite_rule(l);
        for (&x, &w) in nodes.iter().zip(&weights) {
            let slopes: Vec<f64> = (0..n).map(|r| bar.modes.eval(r, x).slope).collect();
            for r in 0..n {
                for s in 0..n {
                    p.tip_stretch[r][s] += w * slopes[r] * slopes[s];
                }
            }
        }
        p
    }

    fn elastic<'a>(&self, x: &'a [f64]) -> &'a [f64] {
        &x[FIRST_MODE..FIRST_MODE + self.modes]
    }

    /// v(L) of eq. 2 (m).
    pub fn tip_deflection(&self, q: &[f64]) -> f64 {
        dot(&self.tip_value, self.elastic(q))
    }

    /// strain_i = −(D/2) v''(x_i) (eq. 48 with h = −D/2).
    pub fn strains(&self, q: &[f64]) -> [f64; GAUGES] {
        let e = self.elastic(q);
        std::array::from_fn(|i| -self.half_diameter * dot(&self.gauge_curvature[i], e))
    }

    /// a'Sb over the elastic coordinates.
    fn stretch(&self, a: &[f64], b: &[f64]) -> f64 {
        (0..self.modes)
            .map(|r| a[r] * dot(&self.tip_stretch[r], b))
            .sum()
    }

    /// Inertial acceleration of the free end (second time derivative of r_p(L), eq. 1) along
    /// the beam's transverse unit normal there (m/s2), gravity not included.
    ///
    /// With P = L + u(L), v = v(L), w = thetadot, phi = theta − theta6, in the frame axes:
    /// arm part (P'' − 2 v' w − v wdot − P w², 2 P' w + P wdot + v'' − v w²) (dots in time),
    /// base part r0 (w6dot sin phi − w6² cos phi, w6dot cos phi + w6² sin phi).
    pub fn tip_acceleration(&self, q: &[f64], z: &[f64], zdot: &[f64]) -> f64 {
        let (e, ed, edd) = (self.elastic(q), self.elastic(z), self.elastic(zdot));
        let p = self.length - 0.5 * self.stretch(e, e);
        let pd = -self.stretch(e, ed);
        let pdd = -(self.stretch(ed, ed) + self.stretch(e, edd));
        let (v, vd, vdd) = (
            dot(&self.tip_value, e),
            dot(&self.tip_value, ed),
            dot(&self.tip_value, edd),
        );
        let (w, wd) = (z[FRAME], zdot[FRAME]);
        let (w6, w6d) = (z[BASE], zdot[BASE]);
        let (sin_phi, cos_phi) = (q[FRAME] - q[BASE]).sin_cos();
        let r0 = self.base_radius;
        let a = FrameVector {
            along: pdd - 2.0 * vd * w - v * wd - p * w * w
                + r0 * (w6d * sin_phi - w6 * w6 * cos_phi),
            across: 2.0 * pd * w + p * wd + vdd - v * w * w
                + r0 * (w6d * cos_phi + w6 * w6 * sin_phi),
        };
        let normal = self.tip_normal(e);
        a.along * normal.along + a.across * normal.across
    }

    /// Unit normal of the deformed centre line at x = L: the tangent (1 + u', v') turned by
    /// +90°, with u'(L) = −v'(L)²/2.
    fn tip_normal(&self, e: &[f64]) -> FrameVector {
        let slope = dot(&self.tip_slope, e);
        let stretch = 1.0 - 0.5 * slope * slope;
        let norm = slope.hypot(stretch);
        FrameVector {
            along: -slope / norm,
            across: stretch / norm,
        }
    }

    /// Inertial position of the free end (X, Y), r_p(L) of eq. 1 (m), for tests.
    #[cfg(test)]
    pub fn tip_position(&self, q: &[f64]) -> [f64; 2] {
        let e = self.elastic(q);
        let p = self.length - 0.5 * self.stretch(e, e);
        let v = dot(&self.tip_value, e);
        let (s6, c6) = q[BASE].sin_cos();
        let (s, c) = q[FRAME].sin_cos();
        [
            self.base_radius * c6 + p * c - v * s,
            self.base_radius * s6 + p * s + v * c,
        ]
    }

    /// Inertial unit normal at the free end, for tests.
    #[cfg(test)]
    pub fn tip_normal_inertial(&self, q: &[f64]) -> [f64; 2] {
        let n = self.tip_normal(self.elastic(q));
        let (s, c) = q[FRAME].sin_cos();
        [n.along * c - n.across * s, n.along * s + n.across * c]
    }
}

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}
