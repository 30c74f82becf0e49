use super::LinkedSprings;
use crate::solvers::ggl::{GglSolver, Tolerances};
use nalgebra::DVector;

fn springs() -> LinkedSprings {
    LinkedSprings { m1: 1.0, m2: 3.0, k1: 40.0, k2: 24.0, d: 0.2 }
}

/// Closed-form amplitudes of the initial state.
const AMPLITUDE: f64 = 0.1;
const VELOCITY: f64 = 0.3;

/// Largest error in x1, v1 and λ1 over 10 s sampled every 0.05 s.
fn max_errors(tol: f64) -> (f64, f64, u64) {
    let mut sys = springs();
    let (x0, v0, _) = sys.exact(AMPLITUDE, VELOCITY, 0.0);
    let q0 = DVector::from_vec(vec![x0, x0 - sys.d]);
    let z0 = DVector::from_vec(vec![v0, v0]);
    let mut s = GglSolver::new(&mut sys, 0.0, q0, z0, Tolerances { rtol: tol, atol: tol }).expect("start");
    let (mut ey, mut el) = (0.0f64, 0.0f64);
    for k in 1..=200 {
        let t = 0.05 * k as f64;
        s.advance_to(&mut sys, t).expect("step");
        let (x, v, l) = sys.exact(AMPLITUDE, VELOCITY, t);
        ey = ey.max((s.q()[0] - x).abs()).max((s.z()[0] - v).abs());
        el = el.max((s.lambda1()[0] - l).abs());
        // Linear constraint: the projection makes it exact to round-off.
        assert!((s.q()[0] - s.q()[1] - sys.d).abs() < 1e-14);
        assert!((s.z()[0] - s.z()[1]).abs() < 1e-14);
    }
    (ey, el, s.stats().steps)
}

#[test]
fn error_is_proportional_to_tolerance() {
    let tols = [1e-4, 1e-6, 1e-8, 1e-10];
    let runs: Vec<_> = tols.iter().map(|&t| max_errors(t)).collect();
    println!("tol, state error, λ1 error, steps: {:?}", tols.iter().zip(&runs).collect::<Vec<_>>());
    for (tol, (ey, el, _)) in tols.iter().zip(&runs) {
        // Global error within a modest multiple of the tolerance (state ~ 0.1..1, λ ~ 1..10).
        assert!(*ey < 30.0 * tol, "tol {tol}: state error {ey}");
        assert!(*el < 300.0 * tol, "tol {tol}: λ1 error {el}");
    }
    // Tolerance proportionality: log err / log tol slope near 1 (RADAU5's scaling aims at it).
    let (first, last) = (runs[0].0, runs[3].0);
    let slope = (first / last).log10() / (tols[0] / tols[3]).log10();
    println!("slope of log error over log tolerance: {slope}");
    assert!((0.7..1.3).contains(&slope), "slope {slope}");
}
