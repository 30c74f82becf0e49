//! The simplified Newton iteration's matrices of one Radau IIA step (HW IV.8, eqs. 8.16-8.18):
//! E1 for the real system and E2 for the complex pair, factored, reused across steps, inverted
//! once they have served enough solves; and the iteration's outcome.

use super::complex_lu::ComplexLu;
use super::eval::Layout;
use super::jacobian::Jacobian;
use super::lu::DenseLu;
use super::radau::Radau5;
use nalgebra::{DMatrix, DVector};
use serde::{Deserialize, Serialize};

use crate::SolverError;

/// Newton iterations per step before the step is retried smaller (RADAU5's default).
pub(super) const NEWTON_MAX_ITER: usize = 7;
/// Contraction rate up to which the Jacobian is kept for the next step. RADAU5 suggests 0.001
/// for cheap Jacobians and 0.1 for costly ones; ours costs 2n system evaluations plus an
/// O(N³) factorization against about three evaluations per Newton iteration, and the 1 ms
/// macro steps of the caller make a fresh Jacobian per step the dominant cost: 0.1.
pub(super) const THETA_REUSE: f64 = 0.1;
/// Relative step change up to which the factored iteration matrices are reused as they are.
const LU_REUSE_TOLERANCE: f64 = 1e-9;

/// E1 = γ/h B - J and E2 = (α + iβ)/h B - J (the complex pair; its real 2N form
/// [[α/h B - J, -β/h B], [β/h B, α/h B - J]] would cost twice as much to factor), factored and,
/// once they have served as many solves as they have rows, inverted explicitly. Why the
/// inverses: on a steady step size a factorization serves some hundred Newton iterations, and
/// a solve by matrix-vector products runs several times faster than the triangular solves,
/// whose short dependent loops dominate at this size; Newton only needs the matrices
/// approximately, so the inverse's error (about cond · ε) changes its contraction, not its
/// solution. Why not at once: where the step changes at nearly every step (variable macro
/// steps, impacts) a factorization serves a few iterations only, and the inversion, three times
/// the factorization's work, would be wasted.
///
/// A cache of the method: the state's [`Factored`] says for which step they were made from the
/// state's Jacobian and how many solves they served, which is all it takes to make them again.
#[derive(Clone, Debug)]
pub(super) struct IterationMatrices {
    e1: DenseLu,
    e2: ComplexLu,
    /// The inverses, valid while the factors have served at least as many solves as they have
    /// rows (made at the solve that reaches it).
    inv1: DMatrix<f64>,
    inv2_re: DMatrix<f64>,
    inv2_im: DMatrix<f64>,
    /// Two work vectors of the matrices' size.
    scratch: [DVector<f64>; 2],
}

/// Which iteration matrices the state's Jacobian was factored into: part of the state, as the
/// next attempt reuses them or not by their step, and a solve goes by the factors or by the
/// inverses by their count.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub(super) struct Factored {
    /// The step they were made for; None when there are none to reuse.
    pub h: Option<f64>,
    /// Solves they served (saturating: a decoded state may hold any count).
    solves: usize,
}

impl Factored {
    /// No matrices to reuse.
    pub const NONE: Self = Self { h: None, solves: 0 };

    /// The matrices can serve a step h.
    pub fn usable(&self, h: f64) -> bool {
        self.h
            .is_some_and(|made| (h / made - 1.0).abs() <= LU_REUSE_TOLERANCE)
    }
}

/// Outcome of the Newton iteration.
pub(super) enum Newton {
    Converged {
        iterations: usize,
        theta: f64,
    },
    /// Retry with h multiplied by this factor.
    Failed(f64),
}

impl IterationMatrices {
    pub fn new(lay: Layout) -> Self {
        let size = lay.size();
        Self {
            e1: DenseLu::new(size),
            e2: ComplexLu::new(size),
            inv1: DMatrix::zeros(size, size),
            inv2_re: DMatrix::zeros(size, size),
            inv2_im: DMatrix::zeros(size, size),
            scratch: [DVector::zeros(size), DVector::zeros(size)],
        }
    }

    /// The inverses from the factors, column by column.
    fn invert(&mut self) {
        let [a, b] = &mut self.scratch;
        for j in 0..self.inv1.nrows() {
            a.fill(0.0);
            a[j] = 1.0;
            self.e1.solve(a);
            self.inv1.set_column(j, a);
            a.fill(0.0);
            b.fill(0.0);
            a[j] = 1.0;
            self.e2.solve(a, b);
            self.inv2_re.set_column(j, a);
            self.inv2_im.set_column(j, b);
        }
    }

    /// Counts a solve, inverting the factors at the one that reaches their size; true when the
    /// inverses serve it.
    fn by_inverses(&mut self, f: &mut Factored) -> bool {
        f.solves = f.solves.saturating_add(1);
        let size = self.inv1.nrows();
        if f.solves == size {
            self.invert();
        }
        f.solves >= size
    }

    /// b ← E1⁻¹ b.
    pub fn solve_real(&mut self, f: &mut Factored, b: &mut DVector<f64>) {
        if !self.by_inverses(f) {
            return self.e1.solve(b);
        }
        let t = &mut self.scratch[0];
        t.gemv(1.0, &self.inv1, b, 0.0);
        b.copy_from(t);
    }

    /// (br + i bi) ← E2⁻¹ (br + i bi).
    pub fn solve_pair(&mut self, f: &mut Factored, br: &mut DVector<f64>, bi: &mut DVector<f64>) {
        if !self.by_inverses(f) {
            return self.e2.solve(br, bi);
        }
        let (re, im) = (&self.inv2_re, &self.inv2_im);
        let [tr, ti] = &mut self.scratch;
        tr.gemv(1.0, re, br, 0.0);
        tr.gemv(-1.0, im, bi, 1.0);
        ti.gemv(1.0, re, bi, 0.0);
        ti.gemv(1.0, im, br, 1.0);
        br.copy_from(tr);
        bi.copy_from(ti);
    }

    /// Factors the matrices of a step h from `jac`; `f` records them (none while it fails).
    pub fn factor(
        &mut self,
        jac: &Jacobian,
        r: &Radau5,
        h: f64,
        f: &mut Factored,
    ) -> Result<(), SolverError> {
        *f = Factored::NONE;
        let n = jac.mass.nrows();
        let (alpha, beta) = (r.block[(0, 0)], r.block[(1, 0)]);
        self.e1.a.copy_from(&jac.jac);
        self.e1.a.neg_mut();
        self.e2.re.copy_from(&self.e1.a);
        self.e2.im.fill(0.0);
        for d in [0, n] {
            for j in 0..n {
                for i in 0..n {
                    let mij = jac.mass[(i, j)] / h;
                    self.e1.a[(d + i, d + j)] += r.gamma * mij;
                    self.e2.re[(d + i, d + j)] += alpha * mij;
                    self.e2.im[(d + i, d + j)] = beta * mij;
                }
            }
        }
        self.e1.factor("real iteration matrix")?;
        self.e2.factor("complex iteration matrix")?;
        f.h = Some(h);
        Ok(())
    }

    /// Makes again the matrices `f` records (for a solver continuing from a stored state): the
    /// same factors, and the inverses if they had served enough solves.
    pub fn restore(&mut self, jac: &Jacobian, r: &Radau5, f: Factored) -> Result<(), SolverError> {
        let Some(h) = f.h else {
            return Ok(());
        };
        let mut made = Factored::NONE;
        self.factor(jac, r, h, &mut made)?;
        if f.solves >= self.inv1.nrows() {
            self.invert();
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Complex;

    /// A regular 6×6 pair of J and B = diag(M, M) for n = 3, m = 0 (no multipliers).
    fn matrices() -> (Jacobian, Radau5, f64) {
        let j = DMatrix::from_fn(6, 6, |i, k| {
            ((i * 7 + k * 3) % 5) as f64 - 2.0 + if i == k { 3.0 } else { 0.0 }
        });
        let mass = DMatrix::from_fn(3, 3, |i, k| if i == k { 2.0 } else { 0.3 });
        let age = super::super::jacobian::Age::Current;
        (Jacobian { jac: j, mass, age }, Radau5::new(), 1e-3)
    }

    /// E1 and E2 formed independently, in complex arithmetic for E2.
    fn dense(jac: &Jacobian, r: &Radau5, h: f64) -> (DMatrix<f64>, DMatrix<Complex<f64>>) {
        let mut b = DMatrix::zeros(6, 6);
        b.view_mut((0, 0), (3, 3)).copy_from(&jac.mass);
        b.view_mut((3, 3), (3, 3)).copy_from(&jac.mass);
        let e1 = &b * (r.gamma / h) - &jac.jac;
        let s = Complex::new(r.block[(0, 0)], r.block[(1, 0)]) / h;
        let e2 = b.map(|v| s * v) - jac.jac.map(|v| Complex::new(v, 0.0));
        (e1, e2)
    }

    #[test]
    fn solves_are_the_same_before_and_after_the_lazy_inversion() {
        let (jac, r, h) = matrices();
        let (e1, e2) = dense(&jac, &r, h);
        let mut m = IterationMatrices::new(Layout { n: 3, m: 0 });
        let mut f = Factored::NONE;
        m.factor(&jac, &r, h, &mut f).expect("regular");
        let rhs = DVector::from_fn(6, |i, _| 1.0 + i as f64);
        for k in 0..8 {
            // Solves 2k + 1 and 2k + 2: triangular first, by the inverses from the sixth on.
            let mut x = rhs.clone();
            m.solve_real(&mut f, &mut x);
            assert!(
                (&e1 * &x - &rhs).amax() < 1e-9 * rhs.amax(),
                "real solve {k}"
            );
            let (mut xr, mut xi) = (rhs.clone(), rhs.map(|v| -v));
            m.solve_pair(&mut f, &mut xr, &mut xi);
            let x = xr.zip_map(&xi, Complex::new);
            let b = rhs.map(|v| Complex::new(v, -v));
            let residual = (&e2 * x - b).iter().map(|c| c.norm()).fold(0.0, f64::max);
            assert!(residual < 1e-9 * rhs.amax(), "pair solve {k}");
            assert_eq!(
                m.inv1.amax() > 0.0,
                2 * k + 2 >= 6,
                "inverted after solve {}",
                2 * k + 2
            );
        }
    }
}
