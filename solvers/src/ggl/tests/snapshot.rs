use super::Pendulum;
use crate::ggl::{GglSolver, Tolerances};
use crate::{SolverError, Stats};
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

/// The work counted from `then` to `now`.
fn since(now: Stats, then: Stats) -> Stats {
    Stats {
        steps: now.steps - then.steps,
        rejected_steps: now.rejected_steps - then.rejected_steps,
        newton_failures: now.newton_failures - then.newton_failures,
        newton_iterations: now.newton_iterations - then.newton_iterations,
        rhs_evaluations: now.rhs_evaluations - then.rhs_evaluations,
        jacobian_evaluations: now.jacobian_evaluations - then.jacobian_evaluations,
        factorizations: now.factorizations - then.factorizations,
    }
}

/// A solver serialized, and one made from a copy of the state, continue bit for bit as the
/// one they were taken from, doing the same work (a Jacobian kept across the snapshot, and
/// matrices past their inversion, are in the state or made again from it).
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
    let b: GglSolver = postcard::from_bytes(&bytes).expect("deserialize");
    let c = GglSolver::from_state(a.state().clone(), tol).expect("from state");
    let at_snapshot = a.stats();
    let mut restored = [b, c];
    for k in 501..=1500 {
        let t = k as f64 * dt;
        a.advance_to(&mut sys, t).expect("step a");
        for r in &mut restored {
            r.advance_to(&mut sys, t).expect("step restored");
        }
        if k == 1000 {
            // An input discontinuity handled the same way in all.
            a.reset_step_history();
            restored.iter_mut().for_each(GglSolver::reset_step_history);
        }
    }
    let work = since(a.stats(), at_snapshot);
    assert!(work.steps > 100, "the continuation did take steps");
    for r in &restored {
        assert_eq!(work, r.stats());
        assert_eq!(a.t().to_bits(), r.t().to_bits());
        assert!(same_bits(a.q(), r.q()) && same_bits(a.z(), r.z()));
        assert!(same_bits(a.lambda1(), r.lambda1()) && same_bits(a.lambda2(), r.lambda2()));
        assert!(same_bits(a.zdot(), r.zdot()));
    }
}

/// A state whose sizes do not fit together is refused, not stepped from.
#[test]
fn a_state_of_mismatched_sizes_is_refused() {
    let mut sys = pendulum();
    let q0 = DVector::from_vec(vec![0.0, -1.0]);
    let tol = Tolerances {
        rtol: 1e-7,
        atol: 1e-7,
    };
    let a = GglSolver::new(&mut sys, 0.0, q0, DVector::zeros(2), tol).expect("start");
    let mut state = a.state().clone();
    state.zdot = DVector::zeros(3);
    assert!(matches!(
        GglSolver::from_state(state, tol),
        Err(SolverError::Invalid(_))
    ));
}
