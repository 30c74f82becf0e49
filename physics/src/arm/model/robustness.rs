//! Property tests: any rod force within ±5 kN at any step from 1 µs to 100 ms either completes
//! or stops early at a consistent state (never an error), and the only early stop is the
//! model's own limit, the inertia matrix losing positive definiteness at large deflections; the
//! state it stops at takes further calls.

use super::*;
use proptest::prelude::*;

/// Rod forces and step sizes of one random drive.
fn drive() -> impl Strategy<Value = Vec<(f64, f64)>> {
    proptest::collection::vec((-5e3..5e3f64, -6.0..-1.0f64), 1..40)
        .prop_map(|v| v.into_iter().map(|(f, e)| (f, 10f64.powf(e))).collect())
}

fn finite(o: &ArmOutputs) -> bool {
    [
        o.piston_position,
        o.piston_velocity,
        o.piston_effective_mass,
        o.base_angle,
    ]
    .iter()
    .chain(&o.q)
    .all(|v| v.is_finite())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

    #[test]
    fn any_force_and_step_completes_or_stops_consistently(drive in drive()) {
        let mut arm = FlexibleArm::new(ArmConfig::default()).expect("default arm");
        for (force, h) in drive {
            let t = arm.time();
            match arm.step(force, h) {
                Ok(()) => prop_assert!((arm.time() - (t + h)).abs() <= 1e-12 * (1.0 + t)),
                Err(StepFailure::Stopped { reached, reason }) => {
                    prop_assert!(reason.contains("no longer positive definite"), "{reason}");
                    prop_assert!(t <= reached && reached <= t + h);
                    prop_assert_eq!(arm.time(), reached);
                    prop_assert!(finite(&arm.outputs(force)));
                    // The state it stopped at is one to call again from: the next step
                    // completes or, where the motion carries the arm on into the deflection
                    // the model cannot hold, stops again consistently.
                    let t = arm.time();
                    match arm.step(0.0, 1e-5) {
                        Ok(()) => prop_assert!((arm.time() - (t + 1e-5)).abs() <= 1e-12),
                        Err(StepFailure::Stopped { reached, reason }) => {
                            prop_assert!(reason.contains("no longer positive definite"), "{reason}");
                            prop_assert!(t <= reached && reached <= t + 1e-5);
                        }
                        Err(StepFailure::Invalid(e)) => prop_assert!(false, "error: {e}"),
                    }
                    prop_assert!(finite(&arm.outputs(0.0)));
                    break;
                }
                Err(StepFailure::Invalid(e)) => prop_assert!(false, "error for a valid input: {e}"),
            }
            prop_assert!(finite(&arm.outputs(force)));
        }
    }
}
