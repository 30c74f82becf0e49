//! Quadratures along the solution, ∫ g(t, q, z) dt (e.g. dissipated energy), integrated with
//! the Radau stages of each accepted step: Q += h Σ b_i g(t + c_i h, Y_i). This is what the
//! collocation method gives for the appended equation Q' = g(t, y), so the quadrature has the
//! method's order without entering the Newton iteration or the error test.

use super::solver::GglSolver;
use super::system::GglSystem;

impl GglSolver {
    /// Adds the accepted step's contribution (call before `accept` moves the state).
    pub(super) fn integrate_quadratures<S: GglSystem + ?Sized>(&mut self, sys: &mut S, h: f64) {
        let (ws, state) = (&mut self.ws, &mut self.state);
        if state.quad.is_empty() {
            return;
        }
        for i in 0..3 {
            ws.p.set(&state.y, Some(&ws.zs[i]));
            let t = state.t + self.coef.c[i] * h;
            sys.quadrature_integrands(t, &ws.p.q, &ws.p.z, &mut ws.quad_g);
            state.quad.axpy(h * self.coef.b[i], &ws.quad_g, 1.0);
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::ggl::{GglSolver, GglSystem, Tolerances};
    use nalgebra::{DMatrix, DVector};

    /// A unit mass pushed along x by a constant force on the line y = 0; the integrands are
    /// x² and xdot·x.
    struct Pushed {
        force: f64,
    }

    impl GglSystem for Pushed {
        fn dim(&self) -> usize {
            2
        }
        fn constraints(&self) -> usize {
            1
        }
        fn mass_matrix(&mut self, _q: &DVector<f64>, m: &mut DMatrix<f64>) {
            m.fill_with_identity();
        }
        fn forces(&mut self, _t: f64, _q: &DVector<f64>, _z: &DVector<f64>, h: &mut DVector<f64>) {
            h[0] = self.force;
            h[1] = 0.0;
        }
        fn constraint(&mut self, q: &DVector<f64>, f: &mut DVector<f64>) {
            f[0] = q[1];
        }
        fn constraint_jacobian(&mut self, _q: &DVector<f64>, fq: &mut DMatrix<f64>) {
            fq[(0, 0)] = 0.0;
            fq[(0, 1)] = 1.0;
        }
        fn quadratures(&self) -> usize {
            2
        }
        fn quadrature_integrands(
            &mut self,
            _t: f64,
            q: &DVector<f64>,
            z: &DVector<f64>,
            g: &mut DVector<f64>,
        ) {
            g[0] = q[0] * q[0];
            g[1] = z[0] * q[0];
        }
    }

    /// x = a t²/2 is reproduced exactly by the collocation polynomial, and the Radau weights
    /// integrate degree 4 exactly: ∫ x² = a² T⁵/20 and ∫ xdot x = x(T)²/2 to round-off.
    #[test]
    fn quadratures_of_a_polynomial_motion_are_exact() {
        let a = 3.0;
        let mut sys = Pushed { force: a };
        let tol = Tolerances {
            rtol: 1e-6,
            atol: 1e-9,
        };
        let mut s = GglSolver::new(&mut sys, 0.0, DVector::zeros(2), DVector::zeros(2), tol)
            .expect("consistent");
        let t_end = 0.7;
        for k in 1..=7 {
            s.advance_to(&mut sys, 0.1 * k as f64).expect("step");
        }
        let x = a * t_end * t_end / 2.0;
        let exact = [a * a * t_end.powi(5) / 20.0, x * x / 2.0];
        for (got, want) in s.quadratures().iter().zip(exact) {
            assert!((got - want).abs() < 1e-12 * want, "{got} vs {want}");
        }
    }
}
