use crate::ggl::{GglSolver, GglSystem, Tolerances};
use nalgebra::{DMatrix, DVector};
use std::f64::consts::PI;

/// A 6-coordinate stand-in for the flexible arm: a pendulum bob (x, y) on a 1 m rod (one
/// constraint) carrying four damped oscillators at the arm's clamped-free frequencies, driven
/// by a force on the bob that the caller holds constant over each 1 ms macro step.
struct ArmLike {
    input: f64,
}

const BOB_MASS: f64 = 1.0;
const ROD: f64 = 1.0;
const GRAVITY: f64 = 9.81;
const MODE_MASS: f64 = 0.05;
const MODE_HZ: [f64; 4] = [3.170, 19.87, 55.63, 109.0];
const MODE_DAMPING: f64 = 0.02;

impl GglSystem for ArmLike {
    fn dim(&self) -> usize {
        6
    }
    fn constraints(&self) -> usize {
        1
    }
    fn mass_matrix(&mut self, _q: &DVector<f64>, m: &mut DMatrix<f64>) {
        m.fill(0.0);
        m[(0, 0)] = BOB_MASS;
        m[(1, 1)] = BOB_MASS;
        for i in 2..6 {
            m[(i, i)] = MODE_MASS;
        }
    }
    fn forces(&mut self, _t: f64, q: &DVector<f64>, z: &DVector<f64>, h: &mut DVector<f64>) {
        h[0] = self.input;
        h[1] = -BOB_MASS * GRAVITY;
        for (i, hz) in MODE_HZ.iter().enumerate() {
            let w = 2.0 * PI * hz;
            let f = MODE_MASS
                * (w * w * (q[2 + i] - q[0]) + 2.0 * MODE_DAMPING * w * (z[2 + i] - z[0]));
            h[2 + i] = -f;
            h[0] += f;
        }
    }
    fn constraint(&mut self, q: &DVector<f64>, f: &mut DVector<f64>) {
        f[0] = q[0] * q[0] + q[1] * q[1] - ROD * ROD;
    }
    fn constraint_jacobian(&mut self, q: &DVector<f64>, fq: &mut DMatrix<f64>) {
        fq.fill(0.0);
        fq[(0, 0)] = 2.0 * q[0];
        fq[(0, 1)] = 2.0 * q[1];
    }
}

/// Run in release for the cost figure:
/// `cargo test --release --lib ggl::tests::perf -- --nocapture`.
#[test]
fn six_dof_macro_steps_are_cheap() {
    let mut sys = ArmLike { input: 0.0 };
    let q0 = DVector::from_vec(vec![0.0, -ROD, 0.0, 0.0, 0.0, 0.0]);
    let tol = Tolerances {
        rtol: 1e-6,
        atol: 1e-8,
    };
    let mut s = GglSolver::new(&mut sys, 0.0, q0, DVector::zeros(6), tol).expect("start");
    let (dt, calls) = (1e-3, 4000);
    let start = std::time::Instant::now();
    for k in 1..=calls {
        let t = k as f64 * dt;
        sys.input = 3.0 * (2.0 * PI * 0.5 * (t - dt)).sin();
        s.advance_to(&mut sys, t).expect("step");
    }
    let per_call = start.elapsed().as_secs_f64() / calls as f64;
    let st = s.stats();
    println!(
        "6-dof: {:.2} µs per 1 ms call, {:.2} steps/call, {:.2} Newton it./step, {:.3} Jacobians/step, {:?}",
        per_call * 1e6,
        st.steps as f64 / calls as f64,
        st.newton_iterations as f64 / st.steps as f64,
        st.jacobian_evaluations as f64 / st.steps as f64,
        st
    );
    let q = s.q();
    assert!((q[0] * q[0] + q[1] * q[1] - ROD * ROD).abs() < 1e-12);
    assert!(q[0].abs() > 0.01, "the input did swing the pendulum");
    assert!(
        st.steps as f64 / (calls as f64) < 4.0,
        "too many steps per macro step"
    );
}
