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

fn finite(o: &Outputs) -> bool {
    [
        o.piston.position,
        o.piston.velocity,
        o.piston.effective_mass,
        o.base.angle,
    ]
    .iter()
    .chain(&o.arm.q)
    .all(|v| v.is_finite())
}

/// One step of `force` over `h`: it completes (to within `slack` of t + h) or stops early at a
/// consistent state, the model's own limit; outputs finite either way. Whether it stopped.
fn checked_step(
    arm: &mut FlexibleArm,
    force: f64,
    h: f64,
    slack: f64,
) -> Result<bool, TestCaseError> {
    let t = arm.time();
    let stopped = match arm.step(force, h) {
        Ok(()) => {
            prop_assert!((arm.time() - (t + h)).abs() <= slack);
            false
        }
        Err(Error::Stopped { reached, reason }) => {
            let reason = reason.to_string();
            prop_assert!(reason.contains("no longer positive definite"), "{reason}");
            prop_assert!(t <= reached && reached <= t + h);
            prop_assert_eq!(arm.time(), reached);
            true
        }
        Err(e) => return Err(TestCaseError::fail(format!("error for a valid input: {e}"))),
    };
    prop_assert!(finite(&arm.outputs(force)));
    Ok(stopped)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 8, ..ProptestConfig::default() })]

    #[test]
    fn any_force_and_step_completes_or_stops_consistently(drive in drive()) {
        let mut arm = FlexibleArm::new(Parameters::default()).expect("default arm");
        for (force, h) in drive {
            let slack = 1e-12 * (1.0 + arm.time());
            if checked_step(&mut arm, force, h, slack)? {
                // The state it stopped at is one to call again from: the next step
                // completes or, where the motion carries the arm on into the deflection
                // the model cannot hold, stops again consistently.
                checked_step(&mut arm, 0.0, 1e-5, 1e-12)?;
                break;
            }
        }
    }
}
