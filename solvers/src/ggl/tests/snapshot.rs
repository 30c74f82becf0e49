use super::Pendulum;
use crate::ggl::{GglSolver, Tolerances};
use nalgebra::DVector;

fn pendulum() -> Pendulum {
    Pendulum {
        mass: 1.0,
        length: 1.0,
        gravity: 9.81,
        analytic: false,
    }
}

fn same_bits(a: &DVector<f64>, b: &DVector<f64>) -> bool {
    a.iter()
        .zip(b.iter())
        .all(|(x, y)| x.to_bits() == y.to_bits())
}

#[test]
fn restored_snapshot_continues_bit_identically() {
    let mut sys = pendulum();
    let q0 = DVector::from_vec(vec![0.8f64.sin(), -0.8f64.cos()]);
    let tol = Tolerances {
        rtol: 1e-7,
        atol: 1e-7,
    };
    let mut a = GglSolver::new(&mut sys, 0.0, q0, DVector::zeros(2), tol).expect("start");
    let dt = 1e-3;
    for k in 1..=500 {
        a.advance_to(&mut sys, k as f64 * dt).expect("step");
    }
    let bytes = postcard::to_stdvec(&a).expect("serialize");
    let mut b: GglSolver = postcard::from_bytes(&bytes).expect("deserialize");
    for k in 501..=1500 {
        let t = k as f64 * dt;
        a.advance_to(&mut sys, t).expect("step a");
        b.advance_to(&mut sys, t).expect("step b");
        if k == 1000 {
            // An input discontinuity handled the same way in both.
            a.reset_step_history();
            b.reset_step_history();
        }
    }
    assert!(a.stats().steps > 100, "the continuation did take steps");
    assert_eq!(a.stats(), b.stats());
    assert_eq!(a.t().to_bits(), b.t().to_bits());
    assert!(same_bits(a.q(), b.q()) && same_bits(a.z(), b.z()));
    assert!(same_bits(a.lambda1(), b.lambda1()) && same_bits(a.lambda2(), b.lambda2()));
    assert!(same_bits(a.zdot(), b.zdot()));
}
