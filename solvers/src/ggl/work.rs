//! Scratch space, allocated once per solver (and again after deserialization): nothing here
//! outlives a call, so none of it is serialized.

use super::eval::{Layout, Point};
use super::jacobian::FdWork;
use super::lu::DenseLu;
use nalgebra::{DMatrix, DVector};

#[derive(Clone, Debug)]
pub(super) struct Work {
    pub lay: Layout,
    pub p: Point,
    pub fd: FdWork,
    /// Stage increments Z_i = Y_i - y0.
    pub zs: [DVector<f64>; 3],
    /// ψ at the stages; then the Newton corrections ΔZ_i.
    pub psi: [DVector<f64>; 3],
    /// A stage derivative guess (differential part).
    pub k: DVector<f64>,
    /// Right-hand sides of the real system and, real and imaginary parts, of the complex one.
    pub r1: DVector<f64>,
    pub r2: DVector<f64>,
    pub r2i: DVector<f64>,
    /// Error estimate.
    pub err: DVector<f64>,
    /// atol + rtol |y0| over the differential entries.
    pub scal: DVector<f64>,
    /// The system's velocity scales ω at y0 (n entries).
    pub velocity_scales: DVector<f64>,
    pub man: ManifoldWork,
    pub start: StepStart,
}

/// Scratch for projection and consistent accelerations.
#[derive(Clone, Debug)]
pub(super) struct ManifoldWork {
    /// LU of M(q).
    pub lu_m: DenseLu,
    /// M⁻¹ Fᵀ.
    pub y: DMatrix<f64>,
    /// LU of F M⁻¹ Fᵀ.
    pub lu_s: DenseLu,
    pub vn: DVector<f64>,
    pub qs: DVector<f64>,
    pub vm: DVector<f64>,
    pub fq2: DMatrix<f64>,
    /// `lu_m`, `y` and `lu_s` hold the factors at the solver's current state.
    pub factored: bool,
    /// They hold factors at some earlier state (the last projection's).
    pub has_factors: bool,
}

impl Work {
    pub fn new(lay: Layout) -> Self {
        let (n, m, size) = (lay.n, lay.m, lay.size());
        let man = ManifoldWork {
            lu_m: DenseLu::new(n),
            y: DMatrix::zeros(n, m),
            lu_s: DenseLu::new(m),
            vn: DVector::zeros(n),
            qs: DVector::zeros(n),
            vm: DVector::zeros(m),
            fq2: DMatrix::zeros(m, n),
            factored: false,
            has_factors: false,
        };
        Self {
            lay,
            p: Point::new(lay),
            fd: FdWork::new(lay),
            zs: std::array::from_fn(|_| DVector::zeros(size)),
            psi: std::array::from_fn(|_| DVector::zeros(size)),
            k: DVector::zeros(lay.nd()),
            r1: DVector::zeros(size),
            r2: DVector::zeros(size),
            r2i: DVector::zeros(size),
            err: DVector::zeros(size),
            scal: DVector::zeros(lay.nd()),
            velocity_scales: DVector::zeros(lay.n),
            man,
            start: StepStart::new(lay),
        }
    }
}

impl Default for Work {
    /// Empty: sized on first use (see `GglSolver::ensure_work`).
    fn default() -> Self {
        Self::new(Layout { n: 0, m: 0 })
    }
}

/// Scratch for the step's start point.
#[derive(Clone, Debug)]
pub(super) struct StepStart {
    /// φ(t, y0).
    pub phi: DVector<f64>,
    /// M(q0).
    pub mass: DMatrix<f64>,
    /// Δh, then the response Δż to it, and Δλ1.
    pub dzdot: DVector<f64>,
    pub dlambda1: DVector<f64>,
    /// The inputs' jump was measured for the present step: `dzdot`, `dlambda1` hold.
    pub jump: bool,
}

impl StepStart {
    pub fn new(lay: Layout) -> Self {
        Self {
            phi: DVector::zeros(lay.size()),
            mass: DMatrix::zeros(lay.n, lay.n),
            dzdot: DVector::zeros(lay.n),
            dlambda1: DVector::zeros(lay.m),
            jump: false,
        }
    }
}
