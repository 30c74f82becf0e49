//! The small ODE interface the stiff integrator works on.

use nalgebra::{SMatrix, SVector};

/// Relative finite-difference increment for the default Jacobian (about sqrt(machine epsilon)).
const FD_RELATIVE_STEP: f64 = 1.5e-8;

/// An ODE `dy/dt = f(t, y)` of `N` stiff states plus `Q` quadratures `dq/dt = g(t, y)`.
///
/// Quadratures are integrals that the states do not depend on (accumulated masses, work, ...).
/// The integrator advances them with the same Runge-Kutta weights as the states, evaluated at
/// the stage values, so every linear relation `c·g(t, y) = 0` that holds for all `y` is kept
/// exactly (to round-off) by the discrete solution, whatever the Newton iterates are.
pub trait StiffOde<const N: usize, const Q: usize> {
    /// Writes `f(t, y)` into `dy` and `g(t, y)` into `dq`.
    fn rhs(&self, t: f64, y: &SVector<f64, N>, dy: &mut SVector<f64, N>, dq: &mut SVector<f64, Q>);

    /// Whether `y` lies in the model's domain (e.g. positive pressures). A stage outside it
    /// makes the integrator reject the step and retry with a smaller one.
    fn admissible(&self, _y: &SVector<f64, N>) -> bool {
        true
    }

    /// `df/dy` at `(t, y)`; by default forward differences of [`StiffOde::rhs`].
    fn jacobian(&self, t: f64, y: &SVector<f64, N>, jac: &mut SMatrix<f64, N, N>) {
        let mut f0 = SVector::<f64, N>::zeros();
        let mut q = SVector::<f64, Q>::zeros();
        self.rhs(t, y, &mut f0, &mut q);
        let mut yp = *y;
        let mut fp = SVector::<f64, N>::zeros();
        for j in 0..N {
            let dj = FD_RELATIVE_STEP * (1.0 + y[j].abs());
            yp[j] = y[j] + dj;
            self.rhs(t, &yp, &mut fp, &mut q);
            yp[j] = y[j];
            jac.set_column(j, &((fp - f0) / dj));
        }
    }
}
