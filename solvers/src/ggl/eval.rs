//! Evaluation of the GGL system (paper eqs. 22-25) at one point, in the form the Radau
//! iteration uses: with y = (q, z, λ1, λ2) and B(q) = diag(M, M, 0, 0) the system reads
//! B(q) y' = φ(t, y), φ = (M z - Fᵀλ2, h - Fᵀλ1, f, F z).

use super::system::GglSystem;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Sizes: n coordinates, m constraints; y = (q, z, λ1, λ2) has 2n + 2m entries.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Layout {
    pub n: usize,
    pub m: usize,
}

impl Layout {
    /// Length of y.
    pub fn size(&self) -> usize {
        2 * self.n + 2 * self.m
    }
    /// Number of differential entries (q, z): the only ones in error and Newton norms.
    pub fn nd(&self) -> usize {
        2 * self.n
    }
}

/// The solution y = (q, z, λ1, λ2).
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(super) struct Solution {
    pub q: DVector<f64>,
    pub z: DVector<f64>,
    pub lambda1: DVector<f64>,
    pub lambda2: DVector<f64>,
}

/// Scratch for one evaluation: the point and everything the system returns there.
#[derive(Clone, Debug)]
pub(super) struct Point {
    pub q: DVector<f64>,
    pub z: DVector<f64>,
    pub l1: DVector<f64>,
    pub l2: DVector<f64>,
    pub mass: DMatrix<f64>,
    pub fq: DMatrix<f64>,
    pub h: DVector<f64>,
    pub f: DVector<f64>,
}

impl Point {
    pub fn new(lay: Layout) -> Self {
        let (n, m) = (lay.n, lay.m);
        Self {
            q: DVector::zeros(n),
            z: DVector::zeros(n),
            l1: DVector::zeros(m),
            l2: DVector::zeros(m),
            mass: DMatrix::zeros(n, n),
            fq: DMatrix::zeros(m, n),
            h: DVector::zeros(n),
            f: DVector::zeros(m),
        }
    }

    /// Sets the point to `s` (plus the increment `dy` in y layout, if given).
    pub fn set(&mut self, s: &Solution, dy: Option<&DVector<f64>>) {
        self.q.copy_from(&s.q);
        self.z.copy_from(&s.z);
        self.l1.copy_from(&s.lambda1);
        self.l2.copy_from(&s.lambda2);
        if let Some(d) = dy {
            let (n, m) = (self.q.len(), self.l1.len());
            self.q += d.rows(0, n);
            self.z += d.rows(n, n);
            self.l1 += d.rows(2 * n, m);
            self.l2 += d.rows(2 * n + m, m);
        }
    }

    /// ψ(t, y; k) = φ(t, y) - B(q) k, with k = (k_q, k_z) a guess of (q', z').
    ///
    /// With k the stage derivative, -ψ is the Radau stage residual; with k = 0 it is φ itself.
    /// `with_forces = false` leaves h out (when the system supplies its Jacobian analytically).
    pub fn psi<S: GglSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        k: &DVector<f64>,
        with_forces: bool,
        out: &mut DVector<f64>,
    ) {
        self.phi(sys, t, with_forces, out);
        subtract_inertia(&self.mass, k, out);
    }

    /// φ(t, y) into `out`; M(q), F(q), f(q) and h stay in the point.
    pub fn phi<S: GglSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        with_forces: bool,
        out: &mut DVector<f64>,
    ) {
        let (n, m) = (self.q.len(), self.l1.len());
        if with_forces {
            sys.mass_and_forces(t, &self.q, &self.z, &mut self.mass, &mut self.h);
        } else {
            sys.mass_matrix(&self.q, &mut self.mass);
            self.h.fill(0.0);
        }
        sys.constraint(&self.q, &mut self.f);
        sys.constraint_jacobian(&self.q, &mut self.fq);
        {
            // Paper eq. 22: M z - Fᵀ λ2
            let mut o = out.rows_mut(0, n);
            o.gemv(1.0, &self.mass, &self.z, 0.0);
            o.gemv_tr(-1.0, &self.fq, &self.l2, 1.0);
        }
        {
            // Paper eq. 23: h - Fᵀ λ1
            let mut o = out.rows_mut(n, n);
            o.copy_from(&self.h);
            o.gemv_tr(-1.0, &self.fq, &self.l1, 1.0);
        }
        // Paper eqs. 24 and 25 (printed as Fᵀ z; F z is meant: F is m x n).
        out.rows_mut(2 * n, m).copy_from(&self.f);
        out.rows_mut(2 * n + m, m).gemv(1.0, &self.fq, &self.z, 0.0);
    }
}

/// out -= B(q) k, i.e. M k_q and M k_z off the q and z rows, in one pass over M's columns
/// (nalgebra's `gemv` on views costs more than the n² products at these sizes).
pub(super) fn subtract_inertia(mass: &DMatrix<f64>, k: &DVector<f64>, out: &mut DVector<f64>) {
    let n = mass.nrows();
    let (kq, kz) = k.as_slice().split_at(n);
    let (oq, rest) = out.as_mut_slice().split_at_mut(n);
    let oz = &mut rest[..n];
    for ((col, &a), &b) in mass.as_slice().chunks_exact(n).zip(kq).zip(kz) {
        for ((yq, yz), &mij) in oq.iter_mut().zip(oz.iter_mut()).zip(col) {
            *yq -= mij * a;
            *yz -= mij * b;
        }
    }
}
