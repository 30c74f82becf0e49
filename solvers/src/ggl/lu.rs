//! A small in-place LU factorization with partial pivoting: nalgebra's `LU` consumes its matrix,
//! which would allocate a copy every time the iteration matrix is refactored inside a step.

use nalgebra::DMatrix;
use nalgebra::DVector;

use crate::SolverError;

/// A square matrix and, after [`DenseLu::factor`], its LU factors (unit L below the diagonal).
#[derive(Clone, Debug)]
pub(super) struct DenseLu {
    /// Fill this with the matrix, then call `factor`.
    pub a: DMatrix<f64>,
    /// Row interchanges: at elimination step k, row k was swapped with row `piv[k]`.
    piv: Vec<usize>,
}

impl DenseLu {
    pub fn new(dim: usize) -> Self {
        Self {
            a: DMatrix::zeros(dim, dim),
            piv: vec![0; dim],
        }
    }

    /// Overwrites `a` with its LU factors. Fails on a zero or non-finite pivot.
    ///
    /// Works on the column-major storage directly (contiguous column updates the compiler can
    /// vectorize) and skips the updates with a zero multiplier: the iteration matrices are
    /// largely zero (constraint rows, multiplier columns, the off-diagonal mass blocks).
    pub fn factor(&mut self, what: &'static str) -> Result<(), SolverError> {
        let n = self.a.nrows();
        let a = self.a.as_mut_slice();
        for k in 0..n {
            let col = &a[k * n..(k + 1) * n];
            let mut p = k;
            for i in k + 1..n {
                if col[i].abs() > col[p].abs() {
                    p = i;
                }
            }
            let pivot = col[p];
            if pivot == 0.0 || !pivot.is_finite() {
                return Err(SolverError::Singular { what, column: k });
            }
            self.piv[k] = p;
            if p != k {
                for j in 0..n {
                    a.swap(j * n + k, j * n + p);
                }
            }
            let inv = 1.0 / pivot;
            a[k * n + k + 1..(k + 1) * n]
                .iter_mut()
                .for_each(|l| *l *= inv);
            let (left, right) = a.split_at_mut((k + 1) * n);
            let lower = &left[k * n + k + 1..];
            for col_j in right.chunks_exact_mut(n) {
                let akj = col_j[k];
                if akj != 0.0 {
                    for (x, l) in col_j[k + 1..].iter_mut().zip(lower) {
                        *x -= l * akj;
                    }
                }
            }
        }
        Ok(())
    }

    /// Solves A x = b in place (b becomes x).
    pub fn solve(&self, b: &mut DVector<f64>) {
        let n = self.a.nrows();
        let a = self.a.as_slice();
        let b = b.as_mut_slice();
        for (k, &p) in self.piv.iter().enumerate() {
            b.swap(k, p);
        }
        for k in 0..n {
            let bk = b[k];
            if bk != 0.0 {
                let lower = &a[k * n + k + 1..(k + 1) * n];
                for (bi, l) in b[k + 1..].iter_mut().zip(lower) {
                    *bi -= l * bk;
                }
            }
        }
        for k in (0..n).rev() {
            b[k] /= a[k * n + k];
            let bk = b[k];
            if bk != 0.0 {
                let upper = &a[k * n..k * n + k];
                for (bi, u) in b[..k].iter_mut().zip(upper) {
                    *bi -= u * bk;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_system_that_needs_pivoting() {
        // Zero leading entry: fails without row interchanges.
        let m = DMatrix::from_row_slice(3, 3, &[0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 4.0]);
        let x = DVector::from_vec(vec![1.0, -2.0, 0.5]);
        let mut b = &m * &x;
        let mut lu = DenseLu::new(3);
        lu.a.copy_from(&m);
        lu.factor("test matrix").expect("regular");
        lu.solve(&mut b);
        assert!((b - x).amax() < 1e-14);
    }

    #[test]
    fn reports_a_singular_matrix() {
        let mut lu = DenseLu::new(2);
        lu.a.copy_from(&DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 4.0]));
        let err = lu.factor("iteration matrix").unwrap_err();
        assert_eq!(
            err,
            SolverError::Singular {
                what: "iteration matrix",
                column: 1
            }
        );
        assert!(err.to_string().contains("iteration matrix"));
    }
}
