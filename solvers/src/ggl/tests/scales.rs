//! Velocity scales: with scale 1 the local error of an oscillator at ω is dominated by its
//! velocity (ω times its position error); with scale ω both count alike and the steps grow.

use super::LinkedSprings;
use crate::ggl::{GglSolver, GglSystem, Tolerances};
use nalgebra::{DMatrix, DVector};

/// The linked springs with a chosen velocity scale for both coordinates.
struct Scaled {
    springs: LinkedSprings,
    scale: f64,
}

impl GglSystem for Scaled {
    fn dim(&self) -> usize {
        self.springs.dim()
    }
    fn constraints(&self) -> usize {
        self.springs.constraints()
    }
    fn mass_matrix(&mut self, q: &DVector<f64>, m: &mut DMatrix<f64>) {
        self.springs.mass_matrix(q, m)
    }
    fn forces(&mut self, t: f64, q: &DVector<f64>, z: &DVector<f64>, h: &mut DVector<f64>) {
        self.springs.forces(t, q, z, h)
    }
    fn constraint(&mut self, q: &DVector<f64>, f: &mut DVector<f64>) {
        self.springs.constraint(q, f)
    }
    fn constraint_jacobian(&mut self, q: &DVector<f64>, fq: &mut DMatrix<f64>) {
        self.springs.constraint_jacobian(q, fq)
    }
    fn velocity_scales(&mut self, _q: &DVector<f64>, scales: &mut [f64]) {
        scales.fill(self.scale);
    }
}

/// Stiff springs: ω ≈ 126 rad/s.
fn springs() -> LinkedSprings {
    LinkedSprings {
        m1: 1.0,
        m2: 3.0,
        k1: 4e4,
        k2: 2.4e4,
        d: 0.2,
    }
}

/// An absolute tolerance that dominates the relative one.
const TOL: Tolerances = Tolerances {
    rtol: 1e-12,
    atol: 1e-7,
};

/// Largest error of x1 and of v1 / ω against the closed form over 0.5 s, and the steps taken.
fn errors(scale: f64) -> (f64, f64, u64) {
    let mut sys = Scaled {
        springs: springs(),
        scale,
    };
    let (a, b) = (1e-3, 0.0);
    let (x0, v0, _) = sys.springs.exact(a, b, 0.0);
    let q0 = DVector::from_vec(vec![x0, x0 - sys.springs.d]);
    let z0 = DVector::from_vec(vec![v0, v0]);
    let mut s = GglSolver::new(&mut sys, 0.0, q0, z0, TOL).expect("start");
    let w = sys.springs.omega();
    let (mut ex, mut ev) = (0.0_f64, 0.0_f64);
    for k in 1..=50 {
        let t = 0.01 * k as f64;
        s.advance_to(&mut sys, t).expect("step");
        let (x, v, _) = sys.springs.exact(a, b, t);
        ex = ex.max((s.q()[0] - x).abs());
        ev = ev.max((s.z()[0] - v).abs() / w);
    }
    (ex, ev, s.stats().steps)
}

#[test]
fn velocity_scaled_by_the_frequency_takes_fewer_steps_of_the_method_order() {
    let w = springs().omega();
    let (ex1, ev1, steps1) = errors(1.0);
    let (exw, evw, stepsw) = errors(w);
    println!("scale 1: |dx| {ex1:.1e}, |dv|/ω {ev1:.1e}, {steps1} steps; scale ω: {exw:.1e}, {evw:.1e}, {stepsw} steps");
    assert!(
        (stepsw as f64) < 0.6 * steps1 as f64,
        "{stepsw} steps against {steps1}"
    );
    // The global error grows as the steps do for an order-5 method with an order-3 estimate
    // (between h³ and h⁶), and the tolerance still bounds it.
    let longer = steps1 as f64 / stepsw as f64;
    let growth = exw / ex1;
    assert!(
        longer.powi(3) < growth && growth < longer.powi(6),
        "{growth} for {longer}"
    );
    assert!(exw.max(evw) < 1e3 * TOL.atol);
}

#[test]
fn scales_that_are_not_positive_are_refused() {
    for scale in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let mut sys = Scaled {
            springs: springs(),
            scale,
        };
        let q0 = DVector::from_vec(vec![0.2, 0.0]);
        let z0 = DVector::zeros(2);
        let mut s = GglSolver::new(&mut sys, 0.0, q0, z0, TOL).expect("consistent start");
        let err = s.advance_to(&mut sys, 0.1).unwrap_err();
        assert!(err.to_string().contains("velocity scales"), "{err}");
        assert_eq!(s.t(), 0.0, "no step was taken");
    }
}
