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
        let p = ActuatorParams::default();
        let mut act = Actuator::new(p, 0.5 * p.stroke).expect("default actuator");
        let m0 = act.outputs(&Inputs::default()).gas_mass;
        for (command, at, velocity, mass, exponent) in steps {
            let inputs = Inputs {
                command,
                position: at * p.stroke,
                velocity,
                effective_mass: mass,
                free_acceleration: 0.0,
            };
            let h = 10f64.powf(exponent);
            prop_assert!(act.step(&inputs, h).is_ok(), "{inputs:?}, h = {h}");
            let o = act.outputs(&inputs);
            let pressures = [o.chamber1_pressure, o.chamber2_pressure, o.cushion1_pressure, o.cushion2_pressure];
            prop_assert!(pressures.iter().all(|p| p.is_finite() && *p > 0.0), "{o:?}");
            let balance = o.gas_mass - m0 - (o.supply_mass - o.exhaust_mass);
            let scale = m0 + o.supply_mass.abs() + o.exhaust_mass.abs();
            prop_assert!(balance.abs() <= 1e-12 * scale, "{balance:e} of {scale:e}");
        }
    }
}
