//! Assumed modes psi_r(x) of eq. 2 (paper II-B), both families of `arm.modeFamily`.
//!
//! Normalisation: the underlying eigenfunction (chi_r or phi_r below) has unit mean square,
//! int_0^L chi^2 dx = L, so q_r is in metres and modal masses are of order mu L. The textbook
//! clamped-free form already has this norm (tip value ±2); the pinned-free one is scaled to it.
//!
//! Stability: with beta L up to 26, cosh(beta x) reaches 1e11 and the textbook forms lose all
//! digits by cancellation. Every hyperbolic term is written as a decaying exponential, e^{-y} or
//! e^{y - beta L}, with the large cancelling parts removed analytically.

use super::types::ModeFamily;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A mode's value and its first two derivatives in x at one point.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ModeValue {
    /// psi_r(x)
    pub value: f64,
    /// psi_r'(x) (1/m)
    pub slope: f64,
    /// psi_r''(x) (1/m2)
    pub curvature: f64,
}

/// Anything that supplies n mode shapes on [0, L]; the coefficient integrals need only this.
pub trait ModeShapes {
    /// Number of modes n.
    fn count(&self) -> usize;
    /// psi_r and its derivatives at x, r = 0..n-1.
    fn eval(&self, r: usize, x: f64) -> ModeValue;
}

/// Constants of one eigenfunction in dimensionless form, y = k x / L.
///
/// Clamped-free: chi = cosh y - cos y - sigma (sinh y - sin y)
///             = p e^{y-k} + s e^{-y} - cos y + sigma sin y, with p = (1 - sigma) e^k / 2,
///               s = (1 + sigma) / 2 (exact rewrite of cosh y - sigma sinh y).
/// Pinned-free:  phi = scale (sin y + gamma sinh y), gamma = sin k / sinh k,
///               gamma sinh y = sin k (e^{y-k} - e^{-y-k}) / (1 - e^{-2k}).
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
struct Eigenfunction {
    /// k = beta L
    k: f64,
    /// Coefficient of e^{y-k}.
    grow: f64,
    /// Coefficient of e^{-y}.
    decay: f64,
    /// Coefficient of cos y.
    cos: f64,
    /// Coefficient of sin y.
    sin: f64,
}

impl Eigenfunction {
    fn clamped_free(k: f64) -> Self {
        let (sk, ck, ek) = (k.sin(), k.cos(), (-k).exp());
        // 1 - sigma = (sin k - cos k - e^{-k}) / (sinh k + sin k): sinh k - cosh k = -e^{-k}.
        let grow = (sk - ck - ek) / (1.0 - ek * ek + 2.0 * sk * ek);
        let sigma = 1.0 - 2.0 * grow * ek;
        Self {
            k,
            grow,
            decay: (1.0 + sigma) / 2.0,
            cos: -1.0,
            sin: sigma,
        }
    }

    fn pinned_free(k: f64) -> Self {
        let ek = (-k).exp();
        // gamma sinh y = c (e^{y-k} - e^{-k} e^{-y}) with c = gamma sinh k = sin k / (1 - e^{-2k}).
        let c = k.sin() / (1.0 - ek * ek);
        // At tan k = tanh k the mean square of sin y + gamma sinh y over [0, 1] is exactly
        // (1 - gamma^2) / 2: the cross term and the sin 2k terms cancel.
        let gamma = 2.0 * c * ek;
        let scale = (2.0 / (1.0 - gamma * gamma)).sqrt();
        Self {
            k,
            grow: c * scale,
            decay: -c * ek * scale,
            cos: 0.0,
            sin: scale,
        }
    }

    /// Value and the first two derivatives in y at y in [0, k].
    fn eval(&self, y: f64) -> [f64; 3] {
        let g = self.grow * (y - self.k).exp();
        let d = self.decay * (-y).exp();
        let (s, c) = y.sin_cos();
        let (a, b) = (self.cos * c + self.sin * s, self.sin * c - self.cos * s);
        [g + d + a, g - d + b, g + d - a]
    }
}

/// Bisection for the single root of `f` in [lo, hi] (f(lo), f(hi) of opposite signs).
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let f_lo = f(lo);
    while hi - lo > f64::EPSILON * hi {
        let mid = 0.5 * (lo + hi);
        if (f(mid) > 0.0) == (f_lo > 0.0) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// r-th root (r = 1, 2, ...) of cos k cosh k = -1, i.e. cos k + sech k = 0, in [(r-1) pi, r pi].
pub fn clamped_free_root(r: usize) -> f64 {
    let sech = |k: f64| 2.0 * (-k).exp() / (1.0 + (-2.0 * k).exp());
    bisect(|k| k.cos() + sech(k), (r - 1) as f64 * PI, r as f64 * PI)
}

/// r-th non-zero root (r = 1, 2, ...) of tan k = tanh k, i.e. sin k - cos k tanh k = 0, in
/// [r pi, r pi + pi/2].
pub fn pinned_free_root(r: usize) -> f64 {
    let lo = r as f64 * PI;
    bisect(|k| k.sin() - k.cos() * k.tanh(), lo, lo + PI / 2.0)
}

/// The n assumed modes of one family on a bar of length L.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct AssumedModes {
    family: ModeFamily,
    length: f64,
    shapes: Vec<Eigenfunction>,
    /// Clamped family: c_r of psi_r = chi_r - c_r x (1/m); zero for pinned-free.
    rotation: Vec<f64>,
}

impl AssumedModes {
    /// Builds the first n modes of a family on a bar of length L.
    pub fn new(family: ModeFamily, n: usize, length: f64) -> Self {
        let shapes: Vec<Eigenfunction> = (1..=n)
            .map(|r| match family {
                ModeFamily::Clamped => Eigenfunction::clamped_free(clamped_free_root(r)),
                ModeFamily::PinnedFree => Eigenfunction::pinned_free(pinned_free_root(r)),
            })
            .collect();
        let rotation = shapes
            .iter()
            .map(|e| match family {
                ModeFamily::Clamped => rigid_rotation(e, length),
                ModeFamily::PinnedFree => 0.0,
            })
            .collect();
        Self {
            family,
            length,
            shapes,
            rotation,
        }
    }

    /// The family these modes belong to.
    pub fn family(&self) -> ModeFamily {
        self.family
    }

    /// Wave number beta_r (1/m) of the underlying eigenfunction, r = 0..n-1.
    pub fn beta(&self, r: usize) -> f64 {
        self.shapes[r].k / self.length
    }

    /// c_r of psi_r = chi_r - c_r x (clamped family), 0 for pinned-free.
    pub fn rotation(&self, r: usize) -> f64 {
        self.rotation[r]
    }
}

/// c = int mu x chi dx / int mu x^2 dx for a uniform bar, in closed form: two partial
/// integrations with chi'''' = beta^4 chi and chi''(L) = chi'''(L) = 0 give
/// int_0^L x chi dx = chi''(0) / beta^4, and int_0^L x^2 dx = L^3 / 3.
fn rigid_rotation(e: &Eigenfunction, length: f64) -> f64 {
    let beta = e.k / length;
    let root_curvature = e.eval(0.0)[2] * beta * beta;
    3.0 * root_curvature / (beta.powi(4) * length.powi(3))
}

impl ModeShapes for AssumedModes {
    fn count(&self) -> usize {
        self.shapes.len()
    }

    fn eval(&self, r: usize, x: f64) -> ModeValue {
        let e = &self.shapes[r];
        let beta = e.k / self.length;
        let [f, df, ddf] = e.eval(beta * x);
        let c = self.rotation[r];
        ModeValue {
            value: f - c * x,
            slope: beta * df - c,
            curvature: beta * beta * ddf,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn eigenvalues_match_tables() {
        // Blevins, Formulas for natural frequency and mode shape, tables 8-1 (beam modes).
        let clamped = [1.875_104_07, 4.694_091_13, 7.854_757_44, 10.995_540_73];
        for (r, k) in clamped.iter().enumerate() {
            assert!((clamped_free_root(r + 1) - k).abs() < 1e-7);
        }
        // Asymptotically (2r - 1) pi / 2 for clamped, (4r + 1) pi / 4 for pinned-free.
        assert!((clamped_free_root(8) - 15.0 * PI / 2.0).abs() < 1e-9);
        let pinned = [3.926_602_31, 7.068_582_75, 10.210_176_12];
        for (r, k) in pinned.iter().enumerate() {
            assert!((pinned_free_root(r + 1) - k).abs() < 1e-7);
        }
        assert!((pinned_free_root(8) - 33.0 * PI / 4.0).abs() < 1e-9);
    }

    /// The stable form agrees with the textbook form where the latter is still accurate.
    #[test]
    fn stable_form_matches_textbook_form() {
        let length = 1.5;
        let modes = AssumedModes::new(ModeFamily::Clamped, 2, length);
        for r in 0..2 {
            let beta = modes.beta(r);
            let k = beta * length;
            let sigma = (k.cosh() + k.cos()) / (k.sinh() + k.sin());
            for i in 0..=10 {
                let x = length * i as f64 / 10.0;
                let y = beta * x;
                let chi = y.cosh() - y.cos() - sigma * (y.sinh() - y.sin());
                let psi = modes.eval(r, x).value + modes.rotation(r) * x;
                assert!((psi - chi).abs() < 1e-11, "mode {r} x {x}: {psi} vs {chi}");
            }
        }
    }

    /// Boundary conditions for all eight modes: chi(0) = chi'(0) = 0 (clamped) or
    /// phi(0) = phi''(0) = 0 (pinned), and psi'' = psi''' = 0 at the free end.
    #[test]
    fn boundary_conditions_hold_for_eight_modes() {
        let length = 1.5;
        for family in [ModeFamily::Clamped, ModeFamily::PinnedFree] {
            let modes = AssumedModes::new(family, 8, length);
            for r in 0..8 {
                let beta = modes.beta(r);
                let root = modes.eval(r, 0.0);
                let tip = modes.eval(r, length);
                assert!(root.value.abs() < 1e-12);
                assert!(tip.curvature.abs() < 1e-9 * beta * beta, "{family:?} {r}");
                // Shear by a one-sided difference of the curvature at the tip.
                let h = 1e-6;
                let shear = (tip.curvature - modes.eval(r, length - h).curvature) / h;
                assert!(shear.abs() < 1e-4 * beta.powi(3), "{family:?} {r}: {shear}");
                match family {
                    ModeFamily::Clamped => {
                        assert!((root.slope + modes.rotation(r)).abs() < 1e-10 * beta)
                    }
                    ModeFamily::PinnedFree => assert!(root.curvature.abs() < 1e-10 * beta * beta),
                }
            }
        }
    }

    /// psi' and psi'' agree with central differences of psi and psi'.
    #[test]
    fn derivatives_match_finite_differences() {
        let length = 1.5;
        let h = 1e-6;
        for family in [ModeFamily::Clamped, ModeFamily::PinnedFree] {
            let modes = AssumedModes::new(family, 8, length);
            for r in [0, 3, 7] {
                let beta = modes.beta(r);
                for x in [0.1, 0.7, 1.4] {
                    let lo = modes.eval(r, x - h);
                    let mid = modes.eval(r, x);
                    let hi = modes.eval(r, x + h);
                    let slope = (hi.value - lo.value) / (2.0 * h);
                    let curvature = (hi.slope - lo.slope) / (2.0 * h);
                    assert!((slope - mid.slope).abs() < 1e-6 * beta);
                    assert!((curvature - mid.curvature).abs() < 1e-6 * beta * beta);
                }
            }
        }
    }
}
