use super::LinkedSprings;
use crate::ggl::{GglSolver, Tolerances};
use nalgebra::DVector;

fn springs() -> LinkedSprings {
    LinkedSprings {
        m1: 1.0,
        m2: 3.0,
        k1: 40.0,
        k2: 24.0,
        d: 0.2,
    }
}

/// Closed-form amplitudes of the initial state.
const AMPLITUDE: f64 = 0.1;
const VELOCITY: f64 = 0.3;

/// Largest error in x1, v1 and λ1 over 10 s sampled every 0.5 s (sparse enough for the
/// step-size control, not the sampling, to set the steps).
fn max_errors(tol: f64) -> (f64, f64, u64) {
    let mut sys = springs();
    let (x0, v0, _) = sys.exact(AMPLITUDE, VELOCITY, 0.0);
    let q0 = DVector::from_vec(vec![x0, x0 - sys.d]);
    let z0 = DVector::from_vec(vec![v0, v0]);
    let mut s = GglSolver::new(
        &mut sys,
        0.0,
        q0,
        z0,
        Tolerances {
            rtol: tol,
            atol: tol,
        },
    )
    .expect("start");
    let (mut ey, mut el) = (0.0f64, 0.0f64);
    for k in 1..=20 {
        let t = 0.5 * k as f64;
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
    println!(
        "tol, state error, λ1 error, steps: {:?}",
        tols.iter().zip(&runs).collect::<Vec<_>>()
    );
    for (tol, (ey, el, _)) in tols.iter().zip(&runs) {
        // Global error within a modest multiple of the tolerance (state ~ 0.1..1, λ1 ~ 10).
        assert!(*ey < 100.0 * tol, "tol {tol}: state error {ey}");
        assert!(*el < 1000.0 * tol, "tol {tol}: λ1 error {el}");
    }
    // Tolerance proportionality: RADAU5's tolerance map rtol -> 0.1 rtol^(2/3) makes the
    // error ∝ tol^(5/6) in theory (order 5 over an order-4 estimate).
    let (first, last) = (runs[0].0, runs[3].0);
    let slope = (first / last).log10() / (tols[0] / tols[3]).log10();
    println!("slope of log error over log tolerance: {slope}");
    assert!((0.7..1.0).contains(&slope), "slope {slope}");
}

#[test]
fn fixed_steps_converge_with_order_five() {
    // Global error at t = 2 s with constant steps h = 0.1, 0.05, 0.025 s (ωh = 0.8 .. 0.2):
    // Radau IIA has order 2s - 1 = 5 in the differential variables of an index-2 system
    // (Hairer, Lubich & Roche 1989). The linear problem lets Newton converge to round-off.
    let mut errs = Vec::new();
    for pieces in [20usize, 40, 80] {
        let mut sys = springs();
        let (x0, v0, _) = sys.exact(AMPLITUDE, VELOCITY, 0.0);
        let q0 = DVector::from_vec(vec![x0, x0 - sys.d]);
        let z0 = DVector::from_vec(vec![v0, v0]);
        let tol = Tolerances {
            rtol: 1e-12,
            atol: 1e-12,
        };
        let mut s = GglSolver::new(&mut sys, 0.0, q0, z0, tol).expect("start");
        s.fixed_steps(&mut sys, 2.0 / pieces as f64, pieces)
            .expect("fixed steps");
        let (x, v, l) = sys.exact(AMPLITUDE, VELOCITY, 2.0);
        errs.push([
            (s.q()[0] - x).abs().max((s.z()[0] - v).abs()),
            (s.lambda1()[0] - l).abs(),
        ]);
    }
    let orders: Vec<[f64; 2]> = errs
        .windows(2)
        .map(|e| [(e[0][0] / e[1][0]).log2(), (e[0][1] / e[1][1]).log2()])
        .collect();
    println!("fixed-step errors [state, λ1] {errs:?}, observed orders {orders:?}");
    for [p_state, p_lambda] in orders {
        assert!((4.6..5.6).contains(&p_state), "observed order {p_state}");
        assert!(
            (4.6..5.6).contains(&p_lambda),
            "observed λ1 order {p_lambda}"
        );
    }
}
