//! A small in-place LU factorization with partial pivoting: nalgebra's `LU` consumes its matrix,
//! which would allocate a copy every time the iteration matrix is refactored inside a step.

use nalgebra::DMatrix;
use nalgebra::DVector;
use serde::{Deserialize, Serialize};

/// A square matrix and, after [`DenseLu::factor`], its LU factors (unit L below the diagonal).
#[derive(Clone, Debug, Serialize, Deserialize)]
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
    pub fn factor(&mut self, what: &str) -> Result<(), String> {
        let n = self.a.nrows();
        for k in 0..n {
            let mut p = k;
            for i in k + 1..n {
                if self.a[(i, k)].abs() > self.a[(p, k)].abs() {
                    p = i;
                }
            }
            let pivot = self.a[(p, k)];
            if pivot == 0.0 || !pivot.is_finite() {
                return Err(format!("{what} is singular or not finite (column {k})"));
            }
            self.piv[k] = p;
            if p != k {
                self.a.swap_rows(k, p);
            }
            let inv = 1.0 / pivot;
            for i in k + 1..n {
                self.a[(i, k)] *= inv;
            }
            for j in k + 1..n {
                let akj = self.a[(k, j)];
                for i in k + 1..n {
                    self.a[(i, j)] -= self.a[(i, k)] * akj;
                }
            }
        }
        Ok(())
    }

    /// Solves A x = b in place (b becomes x).
    pub fn solve(&self, b: &mut DVector<f64>) {
        let n = self.a.nrows();
        for k in 0..n {
            b.swap_rows(k, self.piv[k]);
        }
        for k in 0..n {
            let bk = b[k];
            for i in k + 1..n {
                b[i] -= self.a[(i, k)] * bk;
            }
        }
        for k in (0..n).rev() {
            b[k] /= self.a[(k, k)];
            let bk = b[k];
            for i in 0..k {
                b[i] -= self.a[(i, k)] * bk;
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
        assert!(err.contains("iteration matrix"));
    }
}
