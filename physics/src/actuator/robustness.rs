//! Property test: any piston motion within the stroke at up to 2 m/s, any command and any step
//! from 1 µs to 100 ms completes, with positive pressures and the gas mass balanced.

use super::*;
use proptest::prelude::*;

/// One step's inputs (position as a fraction of the stroke) and its size's exponent.
fn steps() -> impl Strategy<Value = Vec<(f64, f64, f64, f64, f64)>> {
    proptest::collection::vec(
        (
            -1.0..1.0f64,
            0.0..1.0f64,
            -2.0..2.0f64,
            0.0..5.0f64,
            -6.0..-1.0f64,
        ),
        1..60,
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, ..ProptestConfig::default() })]

    #[test]
    fn any_motion_within_the_stroke_and_any_step_completes(steps in steps()) {
        let p = Parameters::default();
        let mut act = Actuator::new(p, 0.5 * p.cylinder.stroke).expect("default actuator");
        let m0 = act.outputs(&Inputs::default()).gas.mass;
        for (command, at, velocity, mass, exponent) in steps {
            let mut inputs = Inputs::at_rest(at * p.cylinder.stroke);
            inputs.valve.command = command;
            (inputs.piston.velocity, inputs.piston.effective_mass) = (velocity, mass);
            let h = 10f64.powf(exponent);
            prop_assert!(act.step(&inputs, h).is_ok(), "{inputs:?}, h = {h}");
            let o = act.outputs(&inputs);
            let pressures = [o.chamber1.pressure, o.chamber2.pressure, o.cushion1.pressure, o.cushion2.pressure];
            prop_assert!(pressures.iter().all(|p| p.is_finite() && *p > 0.0), "{o:?}");
            let balance = o.gas.mass - m0 - (o.supply.mass - o.exhaust.mass);
            let scale = m0 + o.supply.mass.abs() + o.exhaust.mass.abs();
            prop_assert!(balance.abs() <= 1e-12 * scale, "{balance:e} of {scale:e}");
        }
    }
}
