//! Scratch space of the method, allocated with it: nothing here is part of the state (the
//! factors of the manifold are made again where the state needs them, see `start`).

use super::eval::{Layout, Point};
use super::jacobian::{Age, FdWork};
use super::lu::DenseLu;
use nalgebra::{DMatrix, DVector};

#[derive(Clone, Debug)]
pub(super) struct Work {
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
    /// The quadrature integrands at a stage.
    pub quad_g: DVector<f64>,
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
    /// Where `lu_m`, `y` and `lu_s` were factored: `Earlier` is the last projection's point.
    pub age: Age,
}

impl Work {
    /// Work space for `lay` and `quadratures` integrands.
    pub fn new(lay: Layout, quadratures: usize) -> Self {
        let (n, m, size) = (lay.n, lay.m, lay.size());
        let man = ManifoldWork {
            lu_m: DenseLu::new(n),
            y: DMatrix::zeros(n, m),
            lu_s: DenseLu::new(m),
            vn: DVector::zeros(n),
            qs: DVector::zeros(n),
            vm: DVector::zeros(m),
            fq2: DMatrix::zeros(m, n),
            age: Age::Stale,
        };
        Self {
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
            quad_g: DVector::zeros(quadratures),
        }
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
}

impl StepStart {
    pub fn new(lay: Layout) -> Self {
        Self {
            phi: DVector::zeros(lay.size()),
            mass: DMatrix::zeros(lay.n, lay.n),
            dzdot: DVector::zeros(lay.n),
            dlambda1: DVector::zeros(lay.m),
        }
    }
}
