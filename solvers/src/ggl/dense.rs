//! The collocation polynomial of the last accepted step, kept (in the state) to predict the
//! next step's stage values (the Newton starting guess; RADAU5 does the same).

use super::radau::Radau5;
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// Newton form of the cubic through (τ, Y(τ) - y1) at τ = 0, c2-1, c1-1, -1 (τ in units of the
/// step h from its end point): p(τ) = τ (d1 + (τ - (c2-1)) (d2 + (τ - (c1-1)) d3)).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(super) struct Dense {
    d: [DVector<f64>; 3],
    /// The step the polynomial was made on; None before the first step and after a reset.
    h: Option<f64>,
}

impl Dense {
    pub fn new(size: usize) -> Self {
        Self {
            d: std::array::from_fn(|_| DVector::zeros(size)),
            h: None,
        }
    }

    /// Forgets the polynomial (its storage stays).
    pub fn forget(&mut self) {
        self.h = None;
    }

    /// Coefficients of `size` entries (a decoded state may hold any).
    pub fn fits(&self, size: usize) -> bool {
        self.d.iter().all(|d| d.len() == size)
    }

    /// Divided differences from the stage increments Z_i = Y_i - y0 of a step h.
    pub fn update(&mut self, r: &Radau5, z: &[DVector<f64>; 3], h: f64) {
        let (c1, c2) = (r.c[0], r.c[1]);
        let [d1, d2, d3] = &mut self.d;
        for i in 0..d1.len() {
            let (z1, z2, z3) = (z[0][i], z[1][i], z[2][i]);
            let a = (z2 - z3) / (c2 - 1.0);
            let ak = (z1 - z2) / (c1 - c2);
            let b = (ak - z1 / c1) / c2;
            let e = (ak - a) / (c1 - 1.0);
            d1[i] = a;
            d2[i] = e;
            d3[i] = e - b;
        }
        self.h = Some(h);
    }

    /// Stage increments predicted for a step h from the new point (Z_i = p(c_i h / h_old));
    /// false (z untouched) when there is no polynomial.
    pub fn predict(&self, r: &Radau5, h: f64, z: &mut [DVector<f64>; 3]) -> bool {
        let Some(h_old) = self.h else {
            return false;
        };
        let (c1, c2) = (r.c[0], r.c[1]);
        let [d1, d2, d3] = &self.d;
        for (zi, ci) in z.iter_mut().zip(r.c) {
            let tau = ci * h / h_old;
            for k in 0..zi.len() {
                zi[k] = tau * (d1[k] + (tau - (c2 - 1.0)) * (d2[k] + (tau - (c1 - 1.0)) * d3[k]));
            }
        }
        true
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reproduces_a_cubic_exactly() {
        // Y(s) = y0 + s³ - 2s over a step [0, 1] with y0 = 0: Z_i = c_i³ - 2 c_i; the predicted
        // increments at c_i·h' beyond the new point must follow the same cubic.
        let r = Radau5::new();
        let y = |s: f64| s * s * s - 2.0 * s;
        let z: [DVector<f64>; 3] = std::array::from_fn(|i| DVector::from_element(1, y(r.c[i])));
        let mut dense = Dense::new(1);
        dense.update(&r, &z, 1.0);
        let mut pred: [DVector<f64>; 3] = std::array::from_fn(|_| DVector::zeros(1));
        assert!(dense.predict(&r, 0.5, &mut pred));
        for (p, ci) in pred.iter().zip(r.c) {
            let exact = y(1.0 + 0.5 * ci) - y(1.0);
            assert!((p[0] - exact).abs() < 1e-13, "{} vs {exact}", p[0]);
        }
    }
}
