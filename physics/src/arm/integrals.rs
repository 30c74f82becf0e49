//! Coefficient integrals of eqs. 9–16, computed once by composite Gauss–Legendre quadrature.
//!
//! The double integrals of eqs. 9, 12 and 14, int_0^L w(x) int_0^x psi_r' psi_s' dsigma dx, are
//! turned into single ones by exchanging the order of integration (exact, Fubini):
//! int_0^L psi_r'(s) psi_s'(s) W(s) ds with W(s) = int_s^L w dx, i.e. mu r0 (L - s) for J,
//! mu (L^2 - s^2) / 2 for H and mu g0 (L - s) for G. That avoids a nested quadrature.

use super::modes::ModeShapes;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Gauss–Legendre points per panel: exact for polynomials of degree 19.
const POINTS_PER_PANEL: usize = 10;
/// Panels over the length. The fastest integrand (two 8th pinned-free modes) turns through
/// 2 x 26 rad over L, about 3.3 rad per panel, where 10 points leave an error below 1e-14.
const PANELS: usize = 16;

/// Nodes and weights of the m-point Gauss–Legendre rule on [-1, 1] (Newton on P_m).
pub fn gauss_legendre(m: usize) -> (Vec<f64>, Vec<f64>) {
    let mut nodes = Vec::with_capacity(m);
    let mut weights = Vec::with_capacity(m);
    for i in 0..m {
        // Tricomi's initial guess, then Newton to round-off.
        let mut x = (PI * (i as f64 + 0.75) / (m as f64 + 0.5)).cos();
        for _ in 0..100 {
            let (p, d) = legendre(m, x);
            let dx = p / d;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        let (_, dp) = legendre(m, x);
        nodes.push(x);
        weights.push(2.0 / ((1.0 - x * x) * dp * dp));
    }
    (nodes, weights)
}

/// P_m(x) and P_m'(x) by the three-term recurrence.
fn legendre(m: usize, x: f64) -> (f64, f64) {
    if m == 0 {
        return (1.0, 0.0);
    }
    let (mut p0, mut p1) = (1.0, x);
    for j in 2..=m {
        let p2 = ((2 * j - 1) as f64 * x * p1 - (j - 1) as f64 * p0) / j as f64;
        p0 = p1;
        p1 = p2;
    }
    (p1, m as f64 * (x * p1 - p0) / (x * x - 1.0))
}

/// Composite Gauss–Legendre nodes and weights on [0, L].
pub fn composite_rule(length: f64) -> (Vec<f64>, Vec<f64>) {
    let (t, w) = gauss_legendre(POINTS_PER_PANEL);
    let h = length / PANELS as f64;
    let mut nodes = Vec::with_capacity(PANELS * POINTS_PER_PANEL);
    let mut weights = Vec::with_capacity(PANELS * POINTS_PER_PANEL);
    for p in 0..PANELS {
        let mid = (p as f64 + 0.5) * h;
        for (ti, wi) in t.iter().zip(&w) {
            nodes.push(mid + 0.5 * h * ti);
            weights.push(0.5 * h * wi);
        }
    }
    (nodes, weights)
}

/// The coefficients of the equations of motion (eqs. 9–16) and the rigid-arm constants.
/// Uniform bar: mu and EI constant along x.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Coefficients {
    /// mu, mass per length (kg/m).
    pub mu: f64,
    /// L (m).
    pub length: f64,
    /// r0 = `base.radius` (m), as it enters J and b.
    pub r0: f64,
    /// g0 (m/s2), as it enters G and g.
    pub g0: f64,
    /// I0 = mu L^3 / 3, the rigid arm's inertia about the moving frame's origin.
    pub i0: f64,
    /// Eq. 9, J_rs = int mu r0 int_0^x psi_r' psi_s'.
    pub j: DMatrix<f64>,
    /// Eq. 10, b_r = int mu r0 psi_r.
    pub b: DVector<f64>,
    /// Eq. 11, M_rs = int mu psi_r psi_s.
    pub m: DMatrix<f64>,
    /// Eq. 12, H_rs = int mu x int_0^x psi_r' psi_s'.
    pub h: DMatrix<f64>,
    /// Eq. 13, a_r = int mu x psi_r.
    pub a: DVector<f64>,
    /// Eq. 14, G_rs = int mu g0 int_0^x psi_r' psi_s'.
    pub g_mat: DMatrix<f64>,
    /// Eq. 15, g_r = int mu g0 psi_r.
    pub g_vec: DVector<f64>,
    /// Eq. 16, K_rs = int EI psi_r'' psi_s''.
    pub k: DMatrix<f64>,
    /// psi_r'(0), the root slopes that enter constraint 18.
    pub root_slope: DVector<f64>,
}

impl Coefficients {
    /// Integrates eqs. 9–16 for the given modes on a uniform bar.
    pub fn compute(
        modes: &impl ModeShapes,
        mu: f64,
        bending_stiffness: f64,
        length: f64,
        r0: f64,
        g0: f64,
    ) -> Self {
        let n = modes.count();
        let mut c = Self::zero(n, mu, length, r0, g0);
        let (nodes, weights) = composite_rule(length);
        let mut values = vec![Default::default(); n];
        for (&x, &w) in nodes.iter().zip(&weights) {
            for (r, v) in values.iter_mut().enumerate() {
                *v = modes.eval(r, x);
            }
            c.accumulate(&values, x, w, bending_stiffness);
        }
        for r in 0..n {
            c.root_slope[r] = modes.eval(r, 0.0).slope;
        }
        c
    }

    /// All-zero coefficients for n modes (the caller fills them, e.g. from a fixture).
    pub fn zero(n: usize, mu: f64, length: f64, r0: f64, g0: f64) -> Self {
        Self {
            mu,
            length,
            r0,
            g0,
            i0: mu * length.powi(3) / 3.0,
            j: DMatrix::zeros(n, n),
            b: DVector::zeros(n),
            m: DMatrix::zeros(n, n),
            h: DMatrix::zeros(n, n),
            a: DVector::zeros(n),
            g_mat: DMatrix::zeros(n, n),
            g_vec: DVector::zeros(n),
            k: DMatrix::zeros(n, n),
            root_slope: DVector::zeros(n),
        }
    }

    /// Number of modes n.
    pub fn modes(&self) -> usize {
        self.b.len()
    }

    /// Adds one quadrature node's contribution (weight w at x).
    fn accumulate(&mut self, values: &[super::modes::ModeValue], x: f64, w: f64, ei: f64) {
        let (mu, l) = (self.mu, self.length);
        for (r, vr) in values.iter().enumerate() {
            self.b[r] += w * mu * self.r0 * vr.value;
            self.a[r] += w * mu * x * vr.value;
            self.g_vec[r] += w * mu * self.g0 * vr.value;
            for (s, vs) in values.iter().enumerate() {
                let slopes = vr.slope * vs.slope;
                self.m[(r, s)] += w * mu * vr.value * vs.value;
                self.k[(r, s)] += w * ei * vr.curvature * vs.curvature;
                self.j[(r, s)] += w * mu * self.r0 * (l - x) * slopes;
                self.h[(r, s)] += w * mu * 0.5 * (l * l - x * x) * slopes;
                self.g_mat[(r, s)] += w * mu * self.g0 * (l - x) * slopes;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::modes::{AssumedModes, ModeValue};
    use super::super::types::ModeFamily;
    use super::*;

    /// psi_r(x) = x^p_r: every integral has a closed form.
    struct Monomials(Vec<i32>);

    impl ModeShapes for Monomials {
        fn count(&self) -> usize {
            self.0.len()
        }
        fn eval(&self, r: usize, x: f64) -> ModeValue {
            let p = self.0[r];
            let pf = p as f64;
            ModeValue {
                value: x.powi(p),
                slope: pf * x.powi(p - 1),
                curvature: pf * (pf - 1.0) * x.powi(p - 2),
            }
        }
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * b.abs().max(1e-300)
    }

    #[test]
    fn gauss_legendre_integrates_degree_2m_minus_1_exactly() {
        for m in [1, 2, 5, 10] {
            let (x, w) = gauss_legendre(m);
            for d in 0..(2 * m) as i32 {
                let quad: f64 = x.iter().zip(&w).map(|(x, w)| w * x.powi(d)).sum();
                let exact = if d % 2 == 0 {
                    2.0 / (d + 1) as f64
                } else {
                    0.0
                };
                assert!((quad - exact).abs() < 1e-14, "m {m} degree {d}");
            }
        }
    }

    #[test]
    fn polynomial_modes_give_exact_integrals() {
        let (mu, ei, l, r0, g0) = (0.3, 40.0, 1.5, 0.12, 9.81);
        let powers = [2, 3, 4];
        let c = Coefficients::compute(&Monomials(powers.to_vec()), mu, ei, l, r0, g0);
        let tol = 1e-13;
        for (r, &p) in powers.iter().enumerate() {
            let p = p as f64;
            assert!(close(c.b[r], mu * r0 * l.powf(p + 1.0) / (p + 1.0), tol));
            assert!(close(
                c.g_vec[r],
                mu * g0 * l.powf(p + 1.0) / (p + 1.0),
                tol
            ));
            assert!(close(c.a[r], mu * l.powf(p + 2.0) / (p + 2.0), tol));
            for (s, &q) in powers.iter().enumerate() {
                let q = q as f64;
                let e = p + q;
                assert!(close(c.m[(r, s)], mu * l.powf(e + 1.0) / (e + 1.0), tol));
                let pq = p * q;
                // int_0^x psi_r' psi_s' = pq x^(e-1) / (e-1), then integrate against w(x).
                let inner = pq / (e - 1.0);
                assert!(close(c.j[(r, s)], mu * r0 * inner * l.powf(e) / e, tol));
                assert!(close(c.g_mat[(r, s)], mu * g0 * inner * l.powf(e) / e, tol));
                assert!(close(
                    c.h[(r, s)],
                    mu * inner * l.powf(e + 1.0) / (e + 1.0),
                    tol
                ));
                let kk = ei * pq * (p - 1.0) * (q - 1.0) * l.powf(e - 3.0) / (e - 3.0);
                assert!(close(c.k[(r, s)], kk, tol));
            }
        }
        assert!(close(c.i0, mu * l.powi(3) / 3.0, tol));
    }

    /// Clamped family: chi_r orthogonal with int chi^2 = L and int x chi = 2 / beta^2, so
    /// M_rs = mu (L delta_rs - c_r c_s L^3 / 3) with c_r = 6 / (beta_r^2 L^3), and
    /// K_rs = EI beta_r^4 L delta_rs. Eq. 17: a = 0.
    #[test]
    fn clamped_modes_match_closed_forms() {
        let (mu, ei, l) = (0.2694, 43.76, 1.5);
        let modes = AssumedModes::new(ModeFamily::Clamped, 8, l);
        let c = Coefficients::compute(&modes, mu, ei, l, 0.1, 9.81);
        for r in 0..8 {
            let br = modes.beta(r);
            let cr = 6.0 / (br * br * l.powi(3));
            assert!(close(modes.rotation(r), cr, 1e-11));
            assert!(
                c.a[r].abs() < 1e-12 * mu * l * l,
                "eq. 17 mode {r}: {}",
                c.a[r]
            );
            for s in 0..8 {
                let bs = modes.beta(s);
                let cs = 6.0 / (bs * bs * l.powi(3));
                let delta = if r == s { 1.0 } else { 0.0 };
                let m = mu * (l * delta - cr * cs * l.powi(3) / 3.0);
                assert!((c.m[(r, s)] - m).abs() < 1e-12 * mu * l, "M {r}{s}");
                let k = ei * br.powi(4) * l * delta;
                let scale = ei * br.powi(2) * bs.powi(2) * l;
                assert!((c.k[(r, s)] - k).abs() < 1e-11 * scale, "K {r}{s}");
            }
        }
    }

    /// Pinned-free family: orthogonal to each other and to x (eq. 17), unit mean square,
    /// K = EI beta^4 M.
    #[test]
    fn pinned_free_modes_are_orthonormal() {
        let (mu, ei, l) = (0.2694, 43.76, 1.5);
        let modes = AssumedModes::new(ModeFamily::PinnedFree, 8, l);
        let c = Coefficients::compute(&modes, mu, ei, l, 0.1, 9.81);
        for r in 0..8 {
            assert!(c.a[r].abs() < 1e-12 * mu * l * l);
            let br = modes.beta(r);
            for s in 0..8 {
                let bs = modes.beta(s);
                let delta = if r == s { 1.0 } else { 0.0 };
                assert!(
                    (c.m[(r, s)] - mu * l * delta).abs() < 1e-12 * mu * l,
                    "M {r}{s}"
                );
                let scale = ei * br.powi(2) * bs.powi(2) * l;
                let k = ei * br.powi(4) * l * delta;
                assert!((c.k[(r, s)] - k).abs() < 1e-11 * scale, "K {r}{s}");
            }
        }
    }

    /// The exchanged-order single integrals agree with the nested form of eqs. 9 and 12,
    /// integrated independently by the trapezoidal rule on a fine grid.
    #[test]
    fn foreshortening_integrals_match_nested_trapezoid() {
        let (mu, l, r0) = (0.2694, 1.5, 0.1);
        let modes = AssumedModes::new(ModeFamily::Clamped, 3, l);
        let c = Coefficients::compute(&modes, mu, 1.0, l, r0, 9.81);
        let steps = 20_000;
        let dx = l / steps as f64;
        for (r, s) in [(0, 0), (1, 2), (2, 2)] {
            let f = |x: f64| modes.eval(r, x).slope * modes.eval(s, x).slope;
            let (mut inner, mut j, mut h) = (0.0, 0.0, 0.0);
            let mut prev = f(0.0);
            for i in 1..=steps {
                let x = i as f64 * dx;
                let cur = f(x);
                let new_inner = inner + 0.5 * dx * (prev + cur);
                j += 0.5 * dx * mu * r0 * (inner + new_inner);
                h += 0.5 * dx * mu * ((x - dx) * inner + x * new_inner);
                inner = new_inner;
                prev = cur;
            }
            assert!(
                close(c.j[(r, s)], j, 1e-6),
                "J {r}{s}: {} vs {j}",
                c.j[(r, s)]
            );
            assert!(
                close(c.h[(r, s)], h, 1e-6),
                "H {r}{s}: {} vs {h}",
                c.h[(r, s)]
            );
        }
    }
}
