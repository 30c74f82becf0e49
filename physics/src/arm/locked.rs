//! The arm's modes with the base locked (theta6 fixed), for `arm.naturalFrequency[*]` and the
//! modal damping matrix.
//!
//! theta is eliminated by the constraint linearised about the undeformed arm,
//! theta = theta6 + alpha − d'q with d = psi'(0). The reduced kinetic energy 1/2 qdot'M_red qdot
//! has M_red = M − d a' − a d' + I0 d d'; the stiffness is the elastic K (eq. 16). Gravity adds
//! no linear stiffness for a horizontal arm and is left out, so the frequencies do not depend on
//! the pose. The generalised symmetric eigenproblem K phi = omega² M_red phi is solved by a
//! Cholesky factor of M_red and a symmetric eigen-decomposition.

use super::integrals::Coefficients;
use super::params::MAX_MODES;
use crate::error::Error;
use nalgebra::{DMatrix, DVector, SymmetricEigen};
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// Locked-base natural frequencies, mass-normalised mode shapes and the damping matrix.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LockedModes {
    /// Circular frequencies omega_k (rad/s), ascending.
    pub omega: DVector<f64>,
    /// Mode shapes in q (columns), Phi' M_red Phi = I.
    pub shapes: DMatrix<f64>,
    /// M_red.
    pub reduced_mass: DMatrix<f64>,
    /// C = M_red Phi diag(2 zeta omega) Phi' M_red: Phi' C Phi = diag(2 zeta omega).
    pub damping: DMatrix<f64>,
}

impl LockedModes {
    /// Eigen-analysis with modal damping ratio zeta in every mode.
    pub fn compute(c: &Coefficients, zeta: f64) -> Result<Self, Error> {
        let d = &c.root_slope;
        let reduced_mass =
            &c.m - d * c.a.transpose() - &c.a * d.transpose() + d * d.transpose() * c.i0;
        let chol = reduced_mass.clone().cholesky().ok_or(Error::Modes(
            "the reduced modal mass matrix is not positive definite",
        ))?;
        let l = chol.l();
        let l_inv_k = l
            .solve_lower_triangular(&c.k)
            .ok_or(Error::Modes("singular reduced modal mass matrix"))?;
        let a = l
            .solve_lower_triangular(&l_inv_k.transpose())
            .ok_or(Error::Modes("singular reduced modal mass matrix"))?;
        let eigen = SymmetricEigen::new((&a + a.transpose()) * 0.5);
        let mut order: Vec<usize> = (0..eigen.eigenvalues.len()).collect();
        order.sort_by(|&i, &j| eigen.eigenvalues[i].total_cmp(&eigen.eigenvalues[j]));
        let n = order.len();
        let omega = DVector::from_fn(n, |k, _| eigen.eigenvalues[order[k]].max(0.0).sqrt());
        let y = DMatrix::from_fn(n, n, |i, k| eigen.eigenvectors[(i, order[k])]);
        let shapes = l
            .transpose()
            .solve_upper_triangular(&y)
            .ok_or(Error::Modes("singular reduced modal mass matrix"))?;
        let modal = DMatrix::from_diagonal(&omega.map(|w| 2.0 * zeta * w));
        let m_phi = &reduced_mass * &shapes;
        let damping = &m_phi * modal * m_phi.transpose();
        Ok(Self {
            omega,
            shapes,
            reduced_mass,
            damping,
        })
    }

    /// Natural frequencies in Hz, ascending; 0 above the number of modes (no allocation: the
    /// arm's outputs read them at every step).
    pub fn frequencies_hz(&self) -> [f64; MAX_MODES] {
        std::array::from_fn(|r| self.omega.get(r).map_or(0.0, |w| w / (2.0 * PI)))
    }
}

#[cfg(test)]
mod tests {
    use super::super::modes::{clamped_free_root, AssumedModes};
    use super::super::types::{ModeFamily, Parameters};
    use super::*;

    fn locked(family: ModeFamily, n: usize, zeta: f64) -> (LockedModes, Coefficients) {
        let p = Parameters::default();
        let modes = AssumedModes::new(family, n, p.arm.length);
        let c = Coefficients::compute(
            &modes,
            p.arm.mass_per_length(),
            p.arm.bending_stiffness(),
            p.arm.length,
            p.base.radius,
            p.gravity,
        );
        (
            LockedModes::compute(&c, zeta).expect("positive definite"),
            c,
        )
    }

    /// Cantilever frequencies f_r = (beta_r L)^2 / (2 pi L^2) sqrt(EI / mu).
    fn cantilever_hz(r: usize) -> f64 {
        let p = Parameters::default().arm;
        let k = clamped_free_root(r);
        k * k / (2.0 * PI * p.length.powi(2)) * (p.bending_stiffness() / p.mass_per_length()).sqrt()
    }

    #[test]
    fn clamped_family_reproduces_cantilever_frequencies() {
        let (m, _) = locked(ModeFamily::Clamped, 4, 0.0);
        let f = m.frequencies_hz();
        let notes = [3.170, 19.87, 55.63, 109.0]; // model notes, 4 significant digits
        println!("locked-base frequencies, clamped family, 4 modes:");
        for r in 0..4 {
            let exact = cantilever_hz(r + 1);
            println!(
                "  mode {}: {:.4} Hz (beam theory {:.4} Hz)",
                r + 1,
                f[r],
                exact
            );
            assert!((f[r] / exact - 1.0).abs() < 1e-9);
            assert!((f[r] / notes[r] - 1.0).abs() < 1e-3);
        }
    }

    #[test]
    fn pinned_free_first_frequency_converges_from_above() {
        let exact = cantilever_hz(1);
        let mut previous = f64::INFINITY;
        println!("pinned-free family, first locked-base frequency vs clamped {exact:.4} Hz:");
        let mut excess = Vec::new();
        for n in 1..=8 {
            let f1 = locked(ModeFamily::PinnedFree, n, 0.0).0.frequencies_hz()[0];
            let e = f1 / exact - 1.0;
            println!("  n = {n}: {f1:.4} Hz, {:+.1} %", 100.0 * e);
            assert!(f1 > exact && f1 < previous);
            previous = f1;
            excess.push(e);
        }
        // Model notes: +34 % at n = 1, +9.7 % at 4, +5.0 % at 8.
        for (n, e) in [(1, 0.34), (4, 0.097), (8, 0.050)] {
            assert!(
                (excess[n - 1] - e).abs() < 0.006,
                "n = {n}: {}",
                excess[n - 1]
            );
        }
    }

    /// Phi' M_red Phi = I, Phi' K Phi = diag(omega²), Phi' C Phi = diag(2 zeta omega).
    #[test]
    fn shapes_diagonalise_mass_stiffness_and_damping() {
        let zeta = 0.02;
        let (m, c) = locked(ModeFamily::PinnedFree, 5, zeta);
        let phi = &m.shapes;
        let mm = phi.transpose() * &m.reduced_mass * phi;
        let kk = phi.transpose() * &c.k * phi;
        let cc = phi.transpose() * &m.damping * phi;
        for i in 0..5 {
            for j in 0..5 {
                let delta = if i == j { 1.0 } else { 0.0 };
                let w2 = m.omega[i] * m.omega[i];
                assert!((mm[(i, j)] - delta).abs() < 1e-10);
                assert!((kk[(i, j)] - delta * w2).abs() < 1e-9 * w2.max(1.0));
                assert!((cc[(i, j)] - delta * 2.0 * zeta * m.omega[i]).abs() < 1e-9 * m.omega[i]);
            }
        }
    }
}
