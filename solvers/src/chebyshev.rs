//! Piecewise Chebyshev interpolation of smooth functions of one variable, evaluated with the
//! interpolant's own first and second derivatives.
//!
//! On each of `pieces` equal sub-intervals every function is interpolated at the N Chebyshev
//! points of the first kind by a polynomial of degree N − 1 (Trefethen, *Approximation Theory
//! and Approximation Practice*, SIAM 2013, ch. 3–8: for a function analytic near the interval
//! the error falls geometrically with the degree). The derivatives come from differentiating
//! the series term by term, so a value and its derivative are exactly consistent: a potential
//! and the force taken from it conserve energy to round-off.

use serde::{Deserialize, Serialize};

use crate::SolverError;

/// Value, first and second derivative of one function at one point.
pub type Jet2 = [f64; 3];

/// Several smooth functions of x on [lo, hi], interpolated piece by piece at N nodes each (N a
/// constant, so that the evaluation's loops are unrolled).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Chebyshev<const N: usize> {
    lo: f64,
    hi: f64,
    pieces: usize,
    functions: usize,
    /// Series coefficients, `[piece][function][k]`, k < N.
    coef: Vec<f64>,
}

impl<const N: usize> Chebyshev<N> {
    /// Interpolates the `functions` values that `f(x, out)` writes at x. Fails with `f`'s error
    /// when `f` does, or with [`SolverError::Invalid`] (converted to `f`'s error type) on an
    /// empty interval or zero sizes.
    pub fn fit<E: From<SolverError>>(
        (lo, hi): (f64, f64),
        pieces: usize,
        functions: usize,
        mut f: impl FnMut(f64, &mut [f64]) -> Result<(), E>,
    ) -> Result<Self, E> {
        let sizes_ok = pieces > 0 && functions > 0 && N > 0;
        if !(lo.is_finite() && hi.is_finite() && lo < hi && sizes_ok) {
            return Err(SolverError::Invalid(format!(
                "Chebyshev: need lo < hi and at least one piece, function and node, got \
                 [{lo}, {hi}], {pieces} pieces, {functions} functions, {N} nodes"
            ))
            .into());
        }
        let nodes = N;
        let mut table = Self {
            lo,
            hi,
            pieces,
            functions,
            coef: vec![0.0; pieces * functions * nodes],
        };
        let mut values = vec![0.0; functions * nodes];
        let mut out = vec![0.0; functions];
        for piece in 0..pieces {
            for j in 0..nodes {
                f(table.point(piece, node(j, nodes)), &mut out)?;
                for (i, v) in out.iter().enumerate() {
                    values[i * nodes + j] = *v;
                }
            }
            let start = piece * functions * nodes;
            for (i, series) in table.coef[start..start + functions * nodes]
                .chunks_exact_mut(nodes)
                .enumerate()
            {
                transform(&values[i * nodes..(i + 1) * nodes], series);
            }
        }
        Ok(table)
    }

    /// The interval the table covers.
    pub fn interval(&self) -> (f64, f64) {
        (self.lo, self.hi)
    }

    /// x in piece `piece` at local coordinate s ∈ [−1, 1].
    fn point(&self, piece: usize, s: f64) -> f64 {
        let width = (self.hi - self.lo) / self.pieces as f64;
        self.lo + width * (piece as f64 + 0.5 * (s + 1.0))
    }

    /// Value, first and second derivative of every function at x, into `out` (one [`Jet2`] per
    /// function); false, with `out` untouched, when x is outside the table.
    pub fn eval(&self, x: f64, out: &mut [Jet2]) -> bool {
        if !(self.lo..=self.hi).contains(&x) || out.len() != self.functions {
            return false;
        }
        let width = (self.hi - self.lo) / self.pieces as f64;
        let piece = (((x - self.lo) / width) as usize).min(self.pieces - 1);
        let s = 2.0 * (x - self.lo) / width - 2.0 * piece as f64 - 1.0;
        let basis = basis::<N>(s);
        let start = piece * self.functions * N;
        let series = self.coef[start..start + self.functions * N].chunks_exact(N);
        let ds = 2.0 / width;
        for (o, c) in out.iter_mut().zip(series) {
            let mut acc = [0.0; 3];
            for (ck, tk) in c.iter().zip(&basis) {
                for (a, t) in acc.iter_mut().zip(tk) {
                    *a += ck * t;
                }
            }
            *o = [acc[0], acc[1] * ds, acc[2] * ds * ds];
        }
        true
    }
}

/// T_k(s), T_k'(s), T_k''(s) for k < N, by the three-term recurrence T_{k+1} = 2s T_k − T_{k−1}
/// differentiated once and twice: shared by every function of a table.
fn basis<const N: usize>(s: f64) -> [Jet2; N] {
    let mut t = [[0.0; 3]; N];
    for k in 0..N {
        t[k] = match k {
            0 => [1.0, 0.0, 0.0],
            1 => [s, 1.0, 0.0],
            _ => {
                let (a, b) = (t[k - 1], t[k - 2]);
                [
                    2.0 * s * a[0] - b[0],
                    2.0 * a[0] + 2.0 * s * a[1] - b[1],
                    4.0 * a[1] + 2.0 * s * a[2] - b[2],
                ]
            }
        };
    }
    t
}

/// Chebyshev point j of n (first kind) on [−1, 1].
fn node(j: usize, n: usize) -> f64 {
    (std::f64::consts::PI * (j as f64 + 0.5) / n as f64).cos()
}

/// Series coefficients c_k of the interpolant through `values` at the n first-kind points:
/// c_k = (2/n) Σ_j f_j cos(π k (j + ½) / n), with c_0 halved (a discrete cosine transform).
fn transform(values: &[f64], coef: &mut [f64]) {
    let n = values.len();
    for (k, c) in coef.iter_mut().enumerate() {
        let sum: f64 = values
            .iter()
            .enumerate()
            .map(|(j, f)| f * (std::f64::consts::PI * k as f64 * (j as f64 + 0.5) / n as f64).cos())
            .sum();
        *c = sum * if k == 0 { 1.0 } else { 2.0 } / n as f64;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// e^x sin(3x) and its derivatives: analytic, so the interpolant converges geometrically.
    fn truth(x: f64) -> Jet2 {
        let (s, c, e) = ((3.0 * x).sin(), (3.0 * x).cos(), x.exp());
        [e * s, e * (s + 3.0 * c), e * (-8.0 * s + 6.0 * c)]
    }

    fn fitted<const N: usize>(pieces: usize) -> Chebyshev<N> {
        Chebyshev::fit((-0.7, 1.3), pieces, 2, |x, out| {
            out[0] = truth(x)[0];
            out[1] = x * x;
            Ok::<(), SolverError>(())
        })
        .expect("fits")
    }

    /// Largest error of value, first and second derivative over a fine grid.
    fn worst<const N: usize>(t: &Chebyshev<N>) -> Jet2 {
        let mut err = [0.0_f64; 3];
        let mut out = [[0.0; 3]; 2];
        for i in 0..=1000 {
            let x = -0.7 + 2.0 * i as f64 / 1000.0;
            assert!(t.eval(x, &mut out));
            for (e, (a, b)) in err.iter_mut().zip(out[0].iter().zip(truth(x))) {
                *e = e.max((a - b).abs());
            }
            let square = [x * x, 2.0 * x, 2.0];
            for ((a, b), tol) in out[1].iter().zip(square).zip([1e-13, 1e-11, 1e-9]) {
                assert!(
                    (a - b).abs() < tol,
                    "x² is reproduced to round-off: {a} vs {b}"
                );
            }
        }
        err
    }

    #[test]
    fn values_and_derivatives_converge_to_an_analytic_function() {
        let coarse = worst(&fitted::<9>(2));
        let fine = worst(&fitted::<15>(4));
        assert!(
            fine[0] < 1e-13 && fine[1] < 1e-11 && fine[2] < 1e-9,
            "{fine:?}"
        );
        for (c, f) in coarse.iter().zip(fine) {
            assert!(f < 1e-3 * c, "refinement gains: {coarse:?} → {fine:?}");
        }
    }

    #[test]
    fn outside_the_interval_nothing_is_returned() {
        let t = fitted::<7>(3);
        let mut out = [[7.0; 3]; 2];
        assert!(!t.eval(1.3 + 1e-9, &mut out) && !t.eval(f64::NAN, &mut out));
        assert!(out.iter().flatten().all(|v| *v == 7.0));
        assert!(t.eval(1.3, &mut out) && t.eval(-0.7, &mut out));
    }

    #[test]
    fn bad_intervals_and_failing_functions_are_errors() {
        let fine = |_: f64, _: &mut [f64]| Ok::<(), SolverError>(());
        let invalid = |e: Result<(), SolverError>| matches!(e, Err(SolverError::Invalid(_)));
        assert!(invalid(
            Chebyshev::<5>::fit((1.0, 1.0), 1, 1, fine).map(drop)
        ));
        assert!(invalid(
            Chebyshev::<5>::fit((0.0, 1.0), 0, 1, fine).map(drop)
        ));
        assert!(invalid(
            Chebyshev::<0>::fit((0.0, 1.0), 1, 1, fine).map(drop)
        ));
        let no_pose = SolverError::Failed("no pose".into());
        let e = Chebyshev::<5>::fit((0.0, 1.0), 2, 1, |_, _| Err(no_pose.clone()));
        assert_eq!(e.unwrap_err(), no_pose);
    }
}
