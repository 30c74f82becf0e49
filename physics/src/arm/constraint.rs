//! The root constraint, eq. 18 in its scalar meaning (model notes): the arm's root tangent keeps
//! the fixed angle alpha = `base.attachmentAngle` to the rigid base,
//! f(q) = theta + atan(s) − theta6 − alpha = 0, s = sum psi_r'(0) q_r.
//! Eq. 18 as printed is a vector sum of two unit vectors, which cannot vanish for s != 0.

use super::equations::{BASE, FIRST_MODE, FRAME};
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// f(q), its gradient F(q) and the derivatives an index-2 or index-1 solver needs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RootConstraint {
    /// psi_r'(0)
    root_slope: DVector<f64>,
    /// alpha (rad)
    attachment_angle: f64,
}

impl RootConstraint {
    /// From the modes' root slopes psi_r'(0) and alpha.
    pub fn new(root_slope: DVector<f64>, attachment_angle: f64) -> Self {
        Self {
            root_slope,
            attachment_angle,
        }
    }

    fn modes(&self) -> usize {
        self.root_slope.len()
    }

    /// s = sum psi_r'(0) x_r for x = q or z.
    fn root(&self, x: &[f64]) -> f64 {
        (0..self.modes())
            .map(|r| self.root_slope[r] * x[FIRST_MODE + r])
            .sum()
    }

    /// Elastic root slope angle atan(s): the root tangent is at theta + atan(s).
    pub fn root_angle(&self, q: &[f64]) -> f64 {
        self.root(q).atan()
    }

    /// f(q) of eq. 24 (rad).
    pub fn residual(&self, q: &[f64]) -> f64 {
        q[FRAME] + self.root_angle(q) - q[BASE] - self.attachment_angle
    }

    /// F(q) = df/dq, length n + 2.
    pub fn gradient(&self, q: &[f64], out: &mut [f64]) {
        let s = self.root(q);
        out[BASE] = -1.0;
        out[FRAME] = 1.0;
        for r in 0..self.modes() {
            out[FIRST_MODE + r] = self.root_slope[r] / (1.0 + s * s);
        }
    }

    /// d(F(q) z)/dq, length n + 2: the Jacobian of the velocity constraint 25 in q.
    pub fn velocity_jacobian(&self, q: &[f64], z: &[f64], out: &mut [f64]) {
        let s = self.root(q);
        let factor = -2.0 * s * self.root(z) / (1.0 + s * s).powi(2);
        out[BASE] = 0.0;
        out[FRAME] = 0.0;
        for r in 0..self.modes() {
            out[FIRST_MODE + r] = factor * self.root_slope[r];
        }
    }

    /// z' (d²f/dq²) z = d/dt (F z) − F zdot, the acceleration-level term.
    pub fn curvature(&self, q: &[f64], z: &[f64]) -> f64 {
        let s = self.root(q);
        let sd = self.root(z);
        -2.0 * s * sd * sd / (1.0 + s * s).powi(2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> (RootConstraint, Vec<f64>, Vec<f64>) {
        let c = RootConstraint::new(DVector::from_vec(vec![-1.2, 0.7, 2.1]), -0.4);
        (
            c,
            vec![0.3, -0.2, 0.05, -0.1, 0.02],
            vec![0.9, -0.5, 0.4, 0.3, -0.6],
        )
    }

    /// F, d(Fz)/dq and the curvature term agree with central differences of f and F z.
    #[test]
    fn derivatives_match_finite_differences() {
        let (c, q, z) = sample();
        let d = 1e-6;
        let mut grad = vec![0.0; 5];
        let mut jac = vec![0.0; 5];
        c.gradient(&q, &mut grad);
        c.velocity_jacobian(&q, &z, &mut jac);
        let fz = |q: &[f64]| {
            let mut g = vec![0.0; 5];
            c.gradient(q, &mut g);
            g.iter().zip(&z).map(|(a, b)| a * b).sum::<f64>()
        };
        for i in 0..5 {
            let (mut qp, mut qm) = (q.clone(), q.clone());
            qp[i] += d;
            qm[i] -= d;
            let fd = (c.residual(&qp) - c.residual(&qm)) / (2.0 * d);
            assert!((fd - grad[i]).abs() < 1e-9, "F[{i}]");
            let fd = (fz(&qp) - fz(&qm)) / (2.0 * d);
            assert!((fd - jac[i]).abs() < 1e-8, "d(Fz)/dq[{i}]");
        }
        let along: f64 = jac.iter().zip(&z).map(|(a, b)| a * b).sum();
        assert!((along - c.curvature(&q, &z)).abs() < 1e-14);
    }

    /// An undeformed arm satisfies f = 0 exactly when theta = theta6 + alpha.
    #[test]
    fn undeformed_arm_sits_at_the_attachment_angle() {
        let (c, _, _) = sample();
        assert_eq!(c.residual(&[0.5, 0.1, 0.0, 0.0, 0.0]), 0.0);
        assert!((c.residual(&[0.5, 0.2, 0.0, 0.0, 0.0]) - 0.1).abs() < 1e-15);
    }
}
