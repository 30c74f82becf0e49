//! Test systems with independent truth (closed forms, an accurate reference integration,
//! conservation laws) and the tests on them.

mod linear;
mod pendulum;
mod perf;
mod scales;
mod snapshot;
mod stiff;

use super::GglSystem;
use nalgebra::{DMatrix, DVector};

/// Planar pendulum in Cartesian coordinates q = (x, y): f = x² + y² - l².
pub(super) struct Pendulum {
    pub mass: f64,
    pub length: f64,
    pub gravity: f64,
    /// Provide ∂h/∂(q, z) and the curvature term analytically (else the solver differences).
    pub analytic: bool,
}

impl GglSystem for Pendulum {
    fn dim(&self) -> usize {
        2
    }
    fn constraints(&self) -> usize {
        1
    }
    fn mass_matrix(&mut self, _q: &DVector<f64>, m: &mut DMatrix<f64>) {
        m.fill_with_identity();
        *m *= self.mass;
    }
    fn forces(&mut self, _t: f64, _q: &DVector<f64>, _z: &DVector<f64>, h: &mut DVector<f64>) {
        h[0] = 0.0;
        h[1] = -self.mass * self.gravity;
    }
    fn constraint(&mut self, q: &DVector<f64>, f: &mut DVector<f64>) {
        f[0] = q[0] * q[0] + q[1] * q[1] - self.length * self.length;
    }
    fn constraint_jacobian(&mut self, q: &DVector<f64>, fq: &mut DMatrix<f64>) {
        fq[(0, 0)] = 2.0 * q[0];
        fq[(0, 1)] = 2.0 * q[1];
    }
    fn forces_jacobian(
        &mut self,
        _t: f64,
        _q: &DVector<f64>,
        _z: &DVector<f64>,
        hq: &mut DMatrix<f64>,
        hz: &mut DMatrix<f64>,
    ) -> bool {
        hq.fill(0.0);
        hz.fill(0.0);
        self.analytic
    }
    fn constraint_curvature(
        &mut self,
        _q: &DVector<f64>,
        z: &DVector<f64>,
        c: &mut DVector<f64>,
    ) -> bool {
        c[0] = 2.0 * z.norm_squared();
        self.analytic
    }
}

/// Exact pendulum from the angle form θ'' = -(g/l) sin θ (θ from the downward vertical),
/// integrated by classical RK4 with a step far below the solver's error level.
pub(super) struct AngleReference {
    theta: f64,
    omega: f64,
    t: f64,
    g_over_l: f64,
}

/// RK4 step of the reference: its error (∝ dt⁴) is ~1e-14 over the test spans.
const REFERENCE_STEP: f64 = 1e-4;

impl AngleReference {
    pub fn new(theta0: f64, g_over_l: f64) -> Self {
        Self {
            theta: theta0,
            omega: 0.0,
            t: 0.0,
            g_over_l,
        }
    }

    /// Advances to t_end (a multiple of nothing in particular: the last step is shortened).
    pub fn advance_to(&mut self, t_end: f64) -> (f64, f64) {
        while self.t < t_end {
            let dt = REFERENCE_STEP.min(t_end - self.t);
            let acc = |th: f64| -self.g_over_l * th.sin();
            let (th, om) = (self.theta, self.omega);
            let (k1t, k1o) = (om, acc(th));
            let (k2t, k2o) = (om + 0.5 * dt * k1o, acc(th + 0.5 * dt * k1t));
            let (k3t, k3o) = (om + 0.5 * dt * k2o, acc(th + 0.5 * dt * k2t));
            let (k4t, k4o) = (om + dt * k3o, acc(th + dt * k3t));
            self.theta += dt / 6.0 * (k1t + 2.0 * k2t + 2.0 * k3t + k4t);
            self.omega += dt / 6.0 * (k1o + 2.0 * k2o + 2.0 * k3o + k4o);
            self.t += dt;
        }
        (self.theta, self.omega)
    }
}

/// Two masses on a line, each on a spring to the ground, linked rigidly: f = x1 - x2 - d.
/// Closed form: x1 = x1e + A cos ωt + (B/ω) sin ωt, ω² = (k1 + k2)/(m1 + m2), x1e = k2 d/(k1 + k2).
pub(super) struct LinkedSprings {
    pub m1: f64,
    pub m2: f64,
    pub k1: f64,
    pub k2: f64,
    pub d: f64,
}

impl LinkedSprings {
    pub fn omega(&self) -> f64 {
        ((self.k1 + self.k2) / (self.m1 + self.m2)).sqrt()
    }
    pub fn x1e(&self) -> f64 {
        self.k2 * self.d / (self.k1 + self.k2)
    }
    /// (x1, v1, λ1) of the closed form.
    pub fn exact(&self, a: f64, b: f64, t: f64) -> (f64, f64, f64) {
        let w = self.omega();
        let x = self.x1e() + a * (w * t).cos() + b / w * (w * t).sin();
        let v = -a * w * (w * t).sin() + b * (w * t).cos();
        let acc = -w * w * (x - self.x1e());
        // m1 ẍ1 = -k1 x1 - λ1 (F = (1, -1)).
        (x, v, -self.k1 * x - self.m1 * acc)
    }
}

impl GglSystem for LinkedSprings {
    fn dim(&self) -> usize {
        2
    }
    fn constraints(&self) -> usize {
        1
    }
    fn mass_matrix(&mut self, _q: &DVector<f64>, m: &mut DMatrix<f64>) {
        m.fill(0.0);
        m[(0, 0)] = self.m1;
        m[(1, 1)] = self.m2;
    }
    fn forces(&mut self, _t: f64, q: &DVector<f64>, _z: &DVector<f64>, h: &mut DVector<f64>) {
        h[0] = -self.k1 * q[0];
        h[1] = -self.k2 * q[1];
    }
    fn constraint(&mut self, q: &DVector<f64>, f: &mut DVector<f64>) {
        f[0] = q[0] - q[1] - self.d;
    }
    fn constraint_jacobian(&mut self, _q: &DVector<f64>, fq: &mut DMatrix<f64>) {
        fq[(0, 0)] = 1.0;
        fq[(0, 1)] = -1.0;
    }
}
