//! The Jacobian J = ∂ψ/∂y of the GGL system for the simplified Newton iteration, and the mass
//! matrix B(q) it was taken with. Differentiated numerically (forward differences) except where
//! the system provides `forces_jacobian` and in the multiplier columns, which are exact (-Fᵀ).

use super::eval::{Layout, Point, Solution};
use super::system::GglSystem;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

/// Relative increment of the forward differences: √ε balances truncation and round-off.
const FD_RELATIVE_STEP: f64 = 1.4901161193847656e-8;
/// Magnitude below which a coordinate's increment stops scaling with it (coordinate units).
const FD_MIN_MAGNITUDE: f64 = 1.0;

/// Where a linearization or a factorization was made, seen from the current point.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub(super) enum Age {
    /// Not to be used: made again before the next use.
    Stale,
    /// Made at an earlier point of the solution, still good enough to use.
    Earlier,
    /// Made at the current point: making it again would give the same.
    Current,
}

impl Age {
    /// The age once the state has moved on.
    pub fn moved(self) -> Self {
        match self {
            Age::Current => Age::Earlier,
            age => age,
        }
    }
}

/// J at some point and M(q) there: together they define the iteration matrices. Part of the
/// state: it is kept across steps and calls while Newton contracts well, so the next step's
/// iterates depend on it bit for bit.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub(super) struct Jacobian {
    pub jac: DMatrix<f64>,
    pub mass: DMatrix<f64>,
    pub age: Age,
}

/// Scratch for the differences.
#[derive(Clone, Debug)]
pub(super) struct FdWork {
    base: DVector<f64>,
    pert: DVector<f64>,
    /// (q', z') guess about which ψ is linearized: (z, z').
    k0: DVector<f64>,
    hq: DMatrix<f64>,
    hz: DMatrix<f64>,
}

impl FdWork {
    pub fn new(lay: Layout) -> Self {
        Self {
            base: DVector::zeros(lay.size()),
            pert: DVector::zeros(lay.size()),
            k0: DVector::zeros(lay.nd()),
            hq: DMatrix::zeros(lay.n, lay.n),
            hz: DMatrix::zeros(lay.n, lay.n),
        }
    }
}

impl Jacobian {
    pub fn new(lay: Layout) -> Self {
        Self {
            jac: DMatrix::zeros(lay.size(), lay.size()),
            mass: DMatrix::zeros(lay.n, lay.n),
            age: Age::Stale,
        }
    }

    /// Evaluates J at (t, s), the current point, with zdot the current acceleration estimate.
    ///
    /// ψ is linearized about k = (z, ż) so that J includes ∂M/∂q · ż and ∂(Fᵀλ)/∂q, which keeps
    /// the Newton contraction good when M(q) changes quickly (the arm's mass matrix does).
    pub fn evaluate<S: GglSystem + ?Sized>(
        &mut self,
        sys: &mut S,
        t: f64,
        s: &Solution,
        zdot: &DVector<f64>,
        p: &mut Point,
        w: &mut FdWork,
    ) {
        let (n, m) = (s.q.len(), s.lambda1.len());
        let analytic = sys.forces_jacobian(t, &s.q, &s.z, &mut w.hq, &mut w.hz);
        w.k0.rows_mut(0, n).copy_from(&s.z);
        w.k0.rows_mut(n, n).copy_from(zdot);
        p.set(s, None);
        p.psi(sys, t, &w.k0, !analytic, &mut w.base);
        self.mass.copy_from(&p.mass);
        for j in 0..2 * n {
            let x = if j < n { s.q[j] } else { s.z[j - n] };
            let dx = FD_RELATIVE_STEP * x.abs().max(FD_MIN_MAGNITUDE);
            p.set(s, None);
            if j < n {
                p.q[j] += dx;
            } else {
                p.z[j - n] += dx;
            }
            p.psi(sys, t, &w.k0, !analytic, &mut w.pert);
            let mut col = self.jac.column_mut(j);
            col.copy_from(&w.pert);
            col -= &w.base;
            col /= dx;
        }
        if analytic {
            let mut hq = self.jac.view_mut((n, 0), (n, n));
            hq += &w.hq;
            let mut hz = self.jac.view_mut((n, n), (n, n));
            hz += &w.hz;
        }
        // Multiplier columns, exact: ∂ψ/∂λ1 = (0, -Fᵀ, 0, 0), ∂ψ/∂λ2 = (-Fᵀ, 0, 0, 0).
        p.set(s, None);
        sys.constraint_jacobian(&p.q, &mut p.fq);
        self.jac.columns_mut(2 * n, 2 * m).fill(0.0);
        for i in 0..m {
            for r in 0..n {
                self.jac[(n + r, 2 * n + i)] = -p.fq[(i, r)];
                self.jac[(r, 2 * n + m + i)] = -p.fq[(i, r)];
            }
        }
        self.age = Age::Current;
    }

    /// J and M of the sizes of `lay` (a decoded state may hold any).
    pub fn fits(&self, lay: Layout) -> bool {
        self.jac.shape() == (lay.size(), lay.size()) && self.mass.shape() == (lay.n, lay.n)
    }
}
