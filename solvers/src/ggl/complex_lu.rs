//! In-place LU with partial pivoting of a complex matrix kept as separate real and imaginary
//! parts. The complex-pair iteration matrix (α + iβ)/h B - J of size N costs 8/3 N³ real
//! operations to factor this way against 16/3 N³ for its real 2N form; the solves cost the same.

use nalgebra::{DMatrix, DVector};

use crate::SolverError;

/// A square complex matrix re + i im and, after [`ComplexLu::factor`], its LU factors (unit L
/// below the diagonal), column-major like [`super::lu::DenseLu`].
#[derive(Clone, Debug)]
pub(super) struct ComplexLu {
    /// Fill these with the matrix, then call `factor`.
    pub re: DMatrix<f64>,
    pub im: DMatrix<f64>,
    /// Row interchanges: at elimination step k, row k was swapped with row `piv[k]`.
    piv: Vec<usize>,
}

/// (a_re + i a_im) (b_re + i b_im).
fn mul(a: (f64, f64), b: (f64, f64)) -> (f64, f64) {
    (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0)
}

/// x -= l · s over a column, for complex l (two slices) and scalar s.
fn axpy_neg(x: (&mut [f64], &mut [f64]), l: (&[f64], &[f64]), s: (f64, f64)) {
    for (((xr, xi), lr), li) in x.0.iter_mut().zip(x.1.iter_mut()).zip(l.0).zip(l.1) {
        *xr -= lr * s.0 - li * s.1;
        *xi -= lr * s.1 + li * s.0;
    }
}

impl ComplexLu {
    pub fn new(dim: usize) -> Self {
        Self {
            re: DMatrix::zeros(dim, dim),
            im: DMatrix::zeros(dim, dim),
            piv: vec![0; dim],
        }
    }

    /// Overwrites `re`, `im` with the LU factors. Fails on a zero or non-finite pivot.
    pub fn factor(&mut self, what: &'static str) -> Result<(), SolverError> {
        let n = self.re.nrows();
        let (re, im) = (self.re.as_mut_slice(), self.im.as_mut_slice());
        for k in 0..n {
            let c = k * n;
            // |re| + |im| as LAPACK's zgetrf pivots (izamax): as good a choice, no square root.
            let modulus = |i: usize| re[c + i].abs() + im[c + i].abs();
            let p = (k + 1..n).fold(k, |p, i| if modulus(i) > modulus(p) { i } else { p });
            let (pr, pi) = (re[c + p], im[c + p]);
            let norm2 = pr * pr + pi * pi;
            if norm2 == 0.0 || !norm2.is_finite() {
                return Err(SolverError::Singular { what, column: k });
            }
            self.piv[k] = p;
            if p != k {
                for j in 0..n {
                    re.swap(j * n + k, j * n + p);
                    im.swap(j * n + k, j * n + p);
                }
            }
            let inv = (pr / norm2, -pi / norm2);
            for i in c + k + 1..c + n {
                (re[i], im[i]) = mul((re[i], im[i]), inv);
            }
            let (lre, rre) = re.split_at_mut(c + n);
            let (lim, rim) = im.split_at_mut(c + n);
            let lower = (&lre[c + k + 1..], &lim[c + k + 1..]);
            for (cr, ci) in rre.chunks_exact_mut(n).zip(rim.chunks_exact_mut(n)) {
                let s = (cr[k], ci[k]);
                if s != (0.0, 0.0) {
                    axpy_neg((&mut cr[k + 1..], &mut ci[k + 1..]), lower, s);
                }
            }
        }
        Ok(())
    }

    /// Solves A x = b in place for b = br + i bi.
    pub fn solve(&self, br: &mut DVector<f64>, bi: &mut DVector<f64>) {
        let n = self.re.nrows();
        let (re, im) = (self.re.as_slice(), self.im.as_slice());
        let (br, bi) = (br.as_mut_slice(), bi.as_mut_slice());
        for (k, &p) in self.piv.iter().enumerate() {
            br.swap(k, p);
            bi.swap(k, p);
        }
        for k in 0..n {
            let s = (br[k], bi[k]);
            if s != (0.0, 0.0) {
                let c = k * n;
                let l = (&re[c + k + 1..c + n], &im[c + k + 1..c + n]);
                axpy_neg((&mut br[k + 1..], &mut bi[k + 1..]), l, s);
            }
        }
        for k in (0..n).rev() {
            let c = k * n;
            let (dr, di) = (re[c + k], im[c + k]);
            let d2 = dr * dr + di * di;
            let s = mul((br[k], bi[k]), (dr / d2, -di / d2));
            (br[k], bi[k]) = s;
            if s != (0.0, 0.0) {
                let u = (&re[c..c + k], &im[c..c + k]);
                axpy_neg((&mut br[..k], &mut bi[..k]), u, s);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Complex;

    #[test]
    fn solves_a_complex_system_that_needs_pivoting() {
        // Zero leading entry; the product A x is formed in complex arithmetic independently.
        let c = |r: f64, i: f64| Complex::new(r, i);
        #[rustfmt::skip]
        let a = nalgebra::DMatrix::from_row_slice(3, 3, &[
            c(0.0, 0.0), c(2.0, 1.0), c(1.0, -1.0),
            c(1.0, 0.5), c(1.0, 0.0), c(0.0, 3.0),
            c(3.0, -2.0), c(0.0, 1.0), c(4.0, 0.0),
        ]);
        let x = nalgebra::DVector::from_vec(vec![c(1.0, 2.0), c(-2.0, 0.5), c(0.5, -1.0)]);
        let b = &a * &x;
        let mut lu = ComplexLu::new(3);
        lu.re.copy_from(&a.map(|v| v.re));
        lu.im.copy_from(&a.map(|v| v.im));
        lu.factor("test matrix").expect("regular");
        let (mut br, mut bi) = (b.map(|v| v.re), b.map(|v| v.im));
        lu.solve(&mut br, &mut bi);
        assert!((br - x.map(|v| v.re)).amax() < 1e-14);
        assert!((bi - x.map(|v| v.im)).amax() < 1e-14);
    }

    #[test]
    fn reports_a_singular_matrix() {
        let mut lu = ComplexLu::new(2);
        lu.re
            .copy_from(&DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]));
        lu.im
            .copy_from(&DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]));
        let err = lu.factor("pair matrix").unwrap_err();
        assert!(matches!(
            err,
            SolverError::Singular {
                what: "pair matrix",
                ..
            }
        ));
        assert!(err.to_string().contains("pair matrix"));
    }
}
