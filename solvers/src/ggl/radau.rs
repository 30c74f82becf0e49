//! Coefficients of the 3-stage Radau IIA method (order 5), derived here from their definitions
//! rather than typed in, so that the tests can check every derived number against its definition.
//!
//! References: E. Hairer, G. Wanner, *Solving Ordinary Differential Equations II*, 2nd ed.,
//! Springer 1996, sect. IV.5 (Table 5.6: the coefficients), IV.8 (the transformed Newton
//! iteration, eqs. 8.16-8.20 for the error estimate).

use nalgebra::{Complex, Matrix2, Matrix3, Vector3};

/// The Radau IIA(5) tableau and the quantities the simplified Newton iteration needs.
#[derive(Clone, Debug)]
pub(super) struct Radau5 {
    /// Collocation nodes c_i (c_3 = 1: the last stage is the step's end point).
    pub c: [f64; 3],
    /// Weights b_i = a_3i (stiffly accurate): the quadrature of the collocation solution.
    pub b: [f64; 3],
    /// W = A⁻¹: stage derivatives are K_i = (1/h) Σ_j W_ij Z_j.
    pub w: Matrix3<f64>,
    /// Real T with T⁻¹ W T = diag(γ, B): decouples the 3 stages into one real and one complex system.
    pub t: Matrix3<f64>,
    /// T⁻¹.
    pub ti: Matrix3<f64>,
    /// The real eigenvalue γ of W.
    pub gamma: f64,
    /// The 2x2 block B = [[α, -β], [β, α]] of the complex pair α ± iβ of W.
    pub block: Matrix2<f64>,
    /// Error-estimate weights d = Wᵀ(b̂ - b) / γ0 (HW IV.8 eqs. 8.19-8.20, γ0 = 1/γ).
    pub dd: [f64; 3],
}

/// Bilinear (unconjugated) cross product: orthogonal to both rows in the sense rᵀv = 0.
fn cross_c(a: &Vector3<Complex<f64>>, b: &Vector3<Complex<f64>>) -> Vector3<Complex<f64>> {
    Vector3::new(
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    )
}

/// Null vector of the rank-2 matrix `w - mu I` as the cross product of its first two rows.
fn eigenvector(w: &Matrix3<f64>, mu: Complex<f64>) -> Vector3<Complex<f64>> {
    let row = |i: usize| {
        Vector3::from_fn(|j, _| {
            let d = if i == j { mu } else { Complex::new(0.0, 0.0) };
            Complex::new(w[(i, j)], 0.0) - d
        })
    };
    cross_c(&row(0), &row(1))
}

impl Radau5 {
    pub fn new() -> Self {
        let (c, a) = tableau();
        // A is a fixed, well-conditioned constant matrix: inversion cannot fail.
        let w = a.try_inverse().expect("Radau IIA matrix is invertible");
        // Eigenvalues of W are the roots of det(I - zA) = 1 - 3z/5 + 3z²/20 - z³/60 (the
        // denominator of the stability function), i.e. of z³ - 9z² + 36z - 60; Cardano's formula:
        let (c81, c9) = (81f64.cbrt(), 9f64.cbrt());
        let gamma = 30.0 / (6.0 + c81 - c9);
        let (ar, ai) = ((12.0 - c81 + c9) / 60.0, (c81 + c9) * 3f64.sqrt() / 60.0);
        let mu = Complex::new(ar, ai).inv();
        let v1 = eigenvector(&w, Complex::new(gamma, 0.0));
        let v2 = eigenvector(&w, mu);
        let t = Matrix3::from_columns(&[v1.map(|x| x.re), v2.map(|x| x.re), v2.map(|x| -x.im)]);
        let ti = t
            .try_inverse()
            .expect("eigenvectors of distinct eigenvalues are independent");
        let lam = ti * w * t;
        let block = Matrix2::new(lam[(1, 1)], lam[(1, 2)], lam[(2, 1)], lam[(2, 2)]);
        let dd = error_weights(&c, &a, &w, gamma);
        let b = [a[(2, 0)], a[(2, 1)], a[(2, 2)]];
        Self {
            c,
            b,
            w,
            t,
            ti,
            gamma,
            block,
            dd,
        }
    }
}

/// Nodes c and matrix A of Radau IIA(5) (HW IV.5, Table 5.6).
fn tableau() -> ([f64; 3], Matrix3<f64>) {
    let s6 = 6f64.sqrt();
    let c = [(4.0 - s6) / 10.0, (4.0 + s6) / 10.0, 1.0];
    #[rustfmt::skip]
    let a = Matrix3::new(
        (88.0 - 7.0 * s6) / 360.0, (296.0 - 169.0 * s6) / 1800.0, (-2.0 + 3.0 * s6) / 225.0,
        (296.0 + 169.0 * s6) / 1800.0, (88.0 + 7.0 * s6) / 360.0, (-2.0 - 3.0 * s6) / 225.0,
        (16.0 - s6) / 36.0, (16.0 + s6) / 36.0, 1.0 / 9.0,
    );
    (c, a)
}

/// Weights of the embedded order-3 estimate (HW IV.8 eq. 8.19): b̂_0 = γ0 = 1/γ and b̂ with
/// Σ b̂_i c_i^(k-1) = 1/k - [k = 1] γ0 for k = 1..3; then e = (b̂ - b)ᵀ W and d = e / γ0.
fn error_weights(c: &[f64; 3], a: &Matrix3<f64>, w: &Matrix3<f64>, gamma: f64) -> [f64; 3] {
    let gamma0 = 1.0 / gamma;
    let v = Matrix3::from_fn(|k, j| c[j].powi(k as i32));
    let rhs = Vector3::new(1.0 - gamma0, 0.5, 1.0 / 3.0);
    let bhat = v
        .lu()
        .solve(&rhs)
        .expect("distinct nodes give a regular Vandermonde matrix");
    let b = a.row(2).transpose();
    let e = w.transpose() * (bhat - b);
    [e[0] / gamma0, e[1] / gamma0, e[2] / gamma0]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tableau_satisfies_collocation_conditions() {
        let (c, a) = tableau();
        // C(3): Σ_j a_ij c_j^(k-1) = c_i^k / k, k = 1..3 (HW IV.5 eq. 5.3).
        for i in 0..3 {
            for k in 1..=3 {
                let s: f64 = (0..3).map(|j| a[(i, j)] * c[j].powi(k - 1)).sum();
                assert!(
                    (s - c[i].powi(k) / k as f64).abs() < 1e-15,
                    "C({k}) row {i}"
                );
            }
        }
        // Nodes: roots of the Radau polynomial d²/dx² (x²(x-1)³) up to a factor: 10x²-8x+1 = 0.
        for ci in &c[..2] {
            assert!((10.0 * ci * ci - 8.0 * ci + 1.0).abs() < 1e-14);
        }
    }

    #[test]
    fn transformation_block_diagonalizes_the_inverse_tableau() {
        let r = Radau5::new();
        let lam = r.ti * r.w * r.t;
        for (i, j) in [(0, 1), (0, 2), (1, 0), (2, 0)] {
            assert!(
                lam[(i, j)].abs() < 1e-12,
                "off-block entry ({i},{j}) = {}",
                lam[(i, j)]
            );
        }
        assert!((lam[(0, 0)] - r.gamma).abs() < 1e-12);
        let (al, be) = (r.block[(0, 0)], r.block[(1, 0)]);
        assert!((r.block[(1, 1)] - al).abs() < 1e-12 && (r.block[(0, 1)] + be).abs() < 1e-12);
        // Every eigenvalue is a root of z³ - 9z² + 36z - 60.
        let p = |z: Complex<f64>| z * z * z - z * z * 9.0 + z * 36.0 - 60.0;
        assert!(p(Complex::new(r.gamma, 0.0)).norm() < 1e-11);
        assert!(p(Complex::new(al, be)).norm() < 1e-11);
        // Published values of HW IV.8 (Table 8.x / RADAU5): γ ≈ 3.637834, α ≈ 2.681083, β ≈ 3.050430.
        assert!((r.gamma - 3.637834252744496).abs() < 1e-12);
        assert!(
            (al - 2.681082873627752).abs() < 1e-12 && (be.abs() - 3.050430199247411).abs() < 1e-12
        );
    }

    #[test]
    fn error_weights_match_the_published_closed_form() {
        // HW IV.8 (and RADAU5): d = (-(13 + 7√6)/3, (-13 + 7√6)/3, -1/3).
        let r = Radau5::new();
        let s6 = 6f64.sqrt();
        let expect = [
            -(13.0 + 7.0 * s6) / 3.0,
            (-13.0 + 7.0 * s6) / 3.0,
            -1.0 / 3.0,
        ];
        for (d, e) in r.dd.iter().zip(expect) {
            assert!((d - e).abs() < 1e-12, "{d} vs {e}");
        }
    }
}
