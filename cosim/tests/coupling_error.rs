//! The co-simulation's goal against the monolithic reference (an independent solution of the
//! same equations, one solver, no splitting): at 1 ms, Gauss-Seidel with admittance, actuator or
//! arm first, keeps base.angle within 1 % of its swing, and nothing chatters when the piston
//! stops.

mod common;

use cosim::accuracy::{compare, range, reference_for};
use cosim::{Fmus, Scenario, Scheme};

/// The goal's tolerance on base.angle, as a fraction of its swing in the reference.
const ANGLE_FRACTION: f64 = 0.01;

/// The paper's schedule (extend, rest, retract, rest) cut at 5 s: both end-stop arrivals
/// and the start of the last rest, for test time.
fn short_paper() -> Scenario {
    Scenario {
        stop_time: 5.0,
        ..Scenario::paper()
    }
}

#[test]
fn gauss_seidel_admittance_at_1_ms_is_within_1_percent_of_the_swing_in_either_order() {
    let scenario = short_paper();
    let fmus = Fmus::open(&common::actuator(), &common::arm()).expect("FMUs");
    let reference = reference_for(&scenario).expect("reference");
    let swing = range(&reference, |s| s.base_angle);
    assert!(swing > 0.5, "the arm swings: {swing} rad");
    for scheme in [
        Scheme::GaussSeidel { admittance: true },
        Scheme::ArmFirst { admittance: true },
    ] {
        let row = compare(&scenario, &fmus, scheme, 1e-3, &reference).expect("comparison");
        assert!(
            row.failure.is_none(),
            "{}: {:?}",
            scheme.name(),
            row.failure
        );
        let d = row.deviation;
        println!(
            "{}: max |base.angle - reference| = {:.3e} rad = {:.3} % of the {swing:.3} rad swing; chatter {}",
            scheme.name(),
            d.base_angle,
            100.0 * d.base_angle / swing,
            d.chatter
        );
        assert!(d.base_angle < ANGLE_FRACTION * swing, "{}", scheme.name());
        assert_eq!(d.chatter, 0, "{}", scheme.name());
    }
}

/// The schemes that extrapolate (rod.force with its output derivative) and interpolate (rod.force
/// and the piston's motion with input derivatives) hold the same goal at 1 ms; they read and set
/// the derivatives at every step, so this also checks them through the C API.
#[test]
fn jacobi_with_derivatives_at_1_ms_is_within_1_percent_of_the_swing() {
    let scenario = short_paper();
    let fmus = Fmus::open(&common::actuator(), &common::arm()).expect("FMUs");
    let reference = reference_for(&scenario).expect("reference");
    let swing = range(&reference, |s| s.base_angle);
    for scheme in [Scheme::JacobiExtrapolated, Scheme::JacobiInterpolated] {
        let row = compare(&scenario, &fmus, scheme, 1e-3, &reference).expect("comparison");
        assert!(
            row.failure.is_none(),
            "{}: {:?}",
            scheme.name(),
            row.failure
        );
        let d = row.deviation;
        println!(
            "{}: {:.3} % of the swing, chatter {}",
            scheme.name(),
            100.0 * d.base_angle / swing,
            d.chatter
        );
        assert!(d.base_angle < ANGLE_FRACTION * swing, "{}", scheme.name());
        assert_eq!(d.chatter, 0, "{}", scheme.name());
    }
}
