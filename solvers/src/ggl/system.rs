//! What the solver integrates (the system of paper eqs. 22-25) and to what accuracy.

use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// A mechanical system in the form of paper eqs. 22-25.
pub trait GglSystem {
    /// n: number of coordinates q (and velocities z).
    fn dim(&self) -> usize;
    /// m: number of constraints f.
    fn constraints(&self) -> usize;
    /// M(q), n x n, symmetric positive definite.
    fn mass_matrix(&mut self, q: &DVector<f64>, m: &mut DMatrix<f64>);
    /// h(t, q, z): applied, elastic, damping and velocity-dependent inertial forces.
    fn forces(&mut self, t: f64, q: &DVector<f64>, z: &DVector<f64>, h: &mut DVector<f64>);
    /// M(q) and h(t, q, z) at one point (what every stage evaluation needs). The default calls
    /// `mass_matrix` and `forces`; a system whose two share work (trigonometry, kinematics)
    /// evaluates them together.
    fn mass_and_forces(
        &mut self,
        t: f64,
        q: &DVector<f64>,
        z: &DVector<f64>,
        m: &mut DMatrix<f64>,
        h: &mut DVector<f64>,
    ) {
        self.mass_matrix(q, m);
        self.forces(t, q, z, h);
    }
    /// f(q), m entries (paper eq. 24).
    fn constraint(&mut self, q: &DVector<f64>, f: &mut DVector<f64>);
    /// F(q) = ∂f/∂q, m x n.
    fn constraint_jacobian(&mut self, q: &DVector<f64>, fq: &mut DMatrix<f64>);
    /// ∂h/∂q and ∂h/∂z (n x n each). Return false (the default) to have the solver use
    /// finite differences of `forces`; returning true promises both are filled.
    fn forces_jacobian(
        &mut self,
        _t: f64,
        _q: &DVector<f64>,
        _z: &DVector<f64>,
        _hq: &mut DMatrix<f64>,
        _hz: &mut DMatrix<f64>,
    ) -> bool {
        false
    }
    /// (∂(F(q) z)/∂q) z, m entries: the curvature term of the acceleration constraint. Return
    /// false (the default) to have the solver use a central difference of F along z.
    fn constraint_curvature(
        &mut self,
        _q: &DVector<f64>,
        _z: &DVector<f64>,
        _c: &mut DVector<f64>,
    ) -> bool {
        false
    }
    /// Frequencies ω_i (1/s, positive) that turn the absolute tolerance of q_i into that of
    /// z_i: the error of z_i is weighed against atol ω_i, so a coordinate oscillating at ω_i
    /// counts errors in position and velocity alike (as its energy does). Asked at the start
    /// of every step, at its q. Default: 1 for all.
    fn velocity_scales(&mut self, _q: &DVector<f64>, scales: &mut [f64]) {
        scales.fill(1.0);
    }
    /// Number of quadratures ∫ g(t, q, z) dt the solver integrates along the solution (default
    /// none); see [`super::GglSolver::quadratures`].
    fn quadratures(&self) -> usize {
        0
    }
    /// The integrands g(t, q, z), `quadratures()` entries.
    fn quadrature_integrands(
        &mut self,
        _t: f64,
        _q: &DVector<f64>,
        _z: &DVector<f64>,
        _g: &mut DVector<f64>,
    ) {
    }
}

/// Error tolerances for q and z: the local error of q_i is held below atol + rtol |q_i|, that of
/// z_i below atol ω_i + rtol |z_i| with the system's [`GglSystem::velocity_scales`] ω_i (in the
/// scaled RMS norm). The multipliers are not error-controlled.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Tolerances {
    pub rtol: f64,
    pub atol: f64,
}
