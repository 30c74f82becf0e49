//! Static equilibrium under gravity with the base locked (theta6 given), under constraint 18:
//! −dV/d(theta, q) − F' lambda = 0 and f(q) = 0, by Newton's method (eqs. 20 and 24 at rest).

use super::equations::{BASE, FRAME};
use super::FlexibleBar;
use crate::error::Error;
use nalgebra::{DMatrix, DVector};

/// Newton iterations before giving up.
const MAX_ITERATIONS: usize = 50;
/// Relative step of the central-difference Jacobian.
const JACOBIAN_STEP: f64 = 1e-7;
/// Convergence: Newton step in theta (rad) and in q relative to L.
const STEP_TOLERANCE: f64 = 1e-13;

/// The equilibrium and its reactions.
#[derive(Clone, Debug, PartialEq)]
pub struct StaticState {
    /// q = (theta6, theta, q_1..q_n) at rest.
    pub q: Vec<f64>,
    /// lambda1 of eq. 23. The clamp torque on the arm's root (counter-clockwise) is −lambda1.
    pub lambda: f64,
    /// Generalised force on theta6 that holds the base there: dV/dtheta6 − lambda1 (N.m).
    pub base_torque: f64,
}

/// Solves for (theta, q, lambda) at the given theta6, starting from the undeformed arm.
pub fn static_equilibrium(bar: &FlexibleBar, theta6: f64) -> Result<StaticState, Error> {
    let dim = bar.equations.dim();
    let mut x = DVector::zeros(dim); // (theta, q_1..q_n, lambda)
    x[0] = theta6 + bar.params.base.attachment_angle;
    let mut work = Workspace::new(dim);
    for _ in 0..MAX_ITERATIONS {
        let r = residual(bar, theta6, &x, &mut work);
        let jac = jacobian(bar, theta6, &x, &mut work);
        let step = jac
            .lu()
            .solve(&(-r))
            .ok_or(Error::Statics("singular Jacobian (check arm.* parameters)"))?;
        x += &step;
        let coords = step.rows(0, dim - 1);
        if coords.amax() < STEP_TOLERANCE * bar.params.arm.length.max(1.0) {
            let q = work.full(theta6, &x);
            let mut grad = vec![0.0; dim];
            bar.equations.potential_gradient(&q, &mut grad);
            let lambda = x[dim - 1];
            return Ok(StaticState {
                q,
                lambda,
                base_torque: grad[BASE] - lambda,
            });
        }
    }
    Err(Error::Statics(
        "Newton did not converge (arm too soft for its weight?)",
    ))
}

struct Workspace {
    grad: Vec<f64>,
    constraint: Vec<f64>,
}

impl Workspace {
    fn new(dim: usize) -> Self {
        Self {
            grad: vec![0.0; dim],
            constraint: vec![0.0; dim],
        }
    }

    /// Full coordinates from theta6 and the unknowns (theta, q, lambda).
    fn full(&self, theta6: f64, x: &DVector<f64>) -> Vec<f64> {
        let mut q = vec![0.0; x.len()];
        q[BASE] = theta6;
        q[FRAME..].copy_from_slice(&x.as_slice()[..x.len() - 1]);
        q
    }
}

/// R = (−dV/dtheta − F_theta lambda, −dV/dq − F_q lambda, f).
fn residual(bar: &FlexibleBar, theta6: f64, x: &DVector<f64>, w: &mut Workspace) -> DVector<f64> {
    let dim = x.len();
    let q = w.full(theta6, x);
    bar.equations.potential_gradient(&q, &mut w.grad);
    bar.constraint.gradient(&q, &mut w.constraint);
    let lambda = x[dim - 1];
    let mut r = DVector::zeros(dim);
    for i in FRAME..dim {
        r[i - FRAME] = -w.grad[i] - w.constraint[i] * lambda;
    }
    r[dim - 1] = bar.constraint.residual(&q);
    r
}

fn jacobian(bar: &FlexibleBar, theta6: f64, x: &DVector<f64>, w: &mut Workspace) -> DMatrix<f64> {
    let dim = x.len();
    let mut jac = DMatrix::zeros(dim, dim);
    for j in 0..dim {
        let h = JACOBIAN_STEP * (1.0 + x[j].abs());
        let mut xp = x.clone();
        let mut xm = x.clone();
        xp[j] += h;
        xm[j] -= h;
        let column = (residual(bar, theta6, &xp, w) - residual(bar, theta6, &xm, w)) / (2.0 * h);
        jac.set_column(j, &column);
    }
    jac
}

#[cfg(test)]
mod tests {
    use super::super::types::{ModeFamily, Parameters};
    use super::*;

    fn horizontal(modes: i32) -> (FlexibleBar, StaticState) {
        let mut p = Parameters::default();
        p.arm.modes = modes;
        let bar = FlexibleBar::new(&p).expect("valid defaults");
        let theta6 = -p.base.attachment_angle; // root tangent along +X
        let s = static_equilibrium(&bar, theta6).expect("converges");
        (bar, s)
    }

    /// Cantilever under its weight: tip deflection mu g L^4 / (8 EI) (38.2 mm, model notes) and
    /// root strain (M c / EI with M = mu g L^2 / 2). Differences: modal truncation (Ritz with
    /// n clamped modes) and the geometric nonlinearity of the model (order (v/L)^2 ~ 1e-3).
    #[test]
    fn horizontal_cantilever_matches_beam_theory() {
        let p = Parameters::default();
        let (mu, ei, l, g) = (
            p.arm.mass_per_length(),
            p.arm.bending_stiffness(),
            p.arm.length,
            p.gravity,
        );
        let tip_exact = -mu * g * l.powi(4) / (8.0 * ei);
        let strain_exact = (mu * g * l * l / 2.0) * (p.arm.outer_diameter / 2.0) / ei;
        println!("horizontal arm at rest, clamped modes (beam theory: tip {:.3} mm, root strain {:.4e}):",
            tip_exact * 1e3, strain_exact);
        let mut strain_errors = Vec::new();
        for n in [1, 2, 4, 8] {
            let (bar, s) = horizontal(n);
            let tip = bar.tip_deflection_from_root(&s.q);
            let strain = -(p.arm.outer_diameter / 2.0) * bar.curvature(0.0, &s.q);
            let (et, es) = (tip / tip_exact - 1.0, strain / strain_exact - 1.0);
            println!("  n = {n}: tip {:.3} mm ({:+.3} %), root strain {:.4e} ({:+.2} %), clamp torque {:.5} N.m (mu g L^2/2 = {:.5})",
                tip * 1e3, 100.0 * et, strain, 100.0 * es, -s.lambda, mu * g * l * l / 2.0);
            assert!(bar.constraint.residual(&s.q).abs() < 1e-14);
            if n >= 4 {
                assert!(et.abs() < 2e-3, "tip n = {n}: {et}");
                assert!((-s.lambda / (mu * g * l * l / 2.0) - 1.0).abs() < 2e-3);
            }
            strain_errors.push(es.abs());
        }
        // Root strain converges more slowly (second derivative): check it decreases with n.
        assert!(strain_errors.windows(2).all(|w| w[1] < w[0]));
        assert!(strain_errors[3] < 0.02, "{strain_errors:?}");
    }

    /// At rest, theta6 torque = weight moment of base and arm about the pivot for a rigid arm
    /// (pinned-free modes included: the same equilibrium to truncation accuracy).
    #[test]
    fn base_torque_balances_the_weight_moments() {
        let mut p = Parameters::default();
        p.arm.mode_family = ModeFamily::PinnedFree;
        let bar = FlexibleBar::new(&p).expect("valid");
        // The arm 21° below horizontal, where the sag's own moment stays below 1 %.
        let theta6 = -0.37;
        let s = static_equilibrium(&bar, theta6).expect("converges");
        let (mu, l, g) = (p.arm.mass_per_length(), p.arm.length, p.gravity);
        let root = theta6 + p.base.attachment_angle;
        // Rigid approximation: base's mass centre and the arm's centre at L/2 along its root.
        let rigid = g
            * (p.base.mass * p.base.center_of_mass * theta6.cos()
                + mu * l * (p.base.radius * theta6.cos() + l / 2.0 * root.cos()));
        assert!(
            (s.base_torque / rigid - 1.0).abs() < 0.01,
            "{} vs {rigid}",
            s.base_torque
        );
    }
}
