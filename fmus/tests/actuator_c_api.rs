//! The PneumaticActuator through its C API: outputs in Initialization Mode, the directional
//! derivative of rod.force against finite differences of the FMU's own outputs, and a bad
//! position input refused by fmi2DoStep without NaN in the outputs.

mod common;

use common::{vr, Fmu, ERROR, OK};

fn fmu() -> Fmu {
    Fmu::load("PneumaticActuator", fmus::actuator::info().guid)
}

#[test]
fn outputs_are_valid_in_initialization_mode() {
    let info = fmus::actuator::info();
    let fmu = fmu();
    let i = fmu.instantiate("init");
    assert_eq!(i.set_real(vr(info, "initial.force"), 250.0), OK);
    assert_eq!(i.setup(0.0), OK);
    assert_eq!(i.enter_init(), OK);
    assert!((i.get_real(vr(info, "rod.force")) - 250.0).abs() < 1e-9);
    assert_eq!(i.set_real(vr(info, "initial.force"), -40.0), OK);
    assert_eq!(i.set_real(vr(info, "piston.position"), 0.09), OK);
    assert!(
        (i.get_real(vr(info, "rod.force")) + 40.0).abs() < 1e-9,
        "recomputed from the values set in Initialization Mode"
    );
    assert!(i.get_real(vr(info, "gas.mass")) > 0.0);
    assert_eq!(i.get_real(vr(info, "supply.mass")), 0.0);
    assert_eq!(
        i.set_real(vr(info, "cylinder.rodDiameter"), 0.07),
        OK,
        "a parameter in its range but not with the others (the rod wider than the bore) is \
         accepted by fmi2SetReal ..."
    );
    let mut v = 0.0;
    let force = vr(info, "rod.force");
    assert_eq!(
        unsafe { fmu.lib.fmi2GetReal(i.c, &force, 1, &mut v) },
        ERROR,
        "... and refused when the model is built"
    );
    assert!(
        i.log.last().contains("cylinder.rodDiameter"),
        "the message names the parameter: {}",
        i.log.last()
    );
}

#[test]
fn the_directional_derivative_of_rod_force_matches_finite_differences() {
    let info = fmus::actuator::info();
    let fmu = fmu();
    let i = fmu.instantiate("jacobian");
    i.initialize();
    let inputs = [
        "piston.velocity",
        "piston.effectiveMass",
        "piston.freeAcceleration",
    ]
    .map(|n| vr(info, n));
    let force = vr(info, "rod.force");
    for state in [
        [0.02, 3.0, 0.5],
        [-0.05, 2.0, -1.0],
        [1e-6, 3.0, 0.0],
        [0.01, 0.0, 0.0],
    ] {
        assert_eq!(i.set_reals(&inputs, &state), OK);
        assert_eq!(i.do_step(step_time(&i), 1e-3), OK, "{}", i.log.last());
        for (k, &known) in inputs.iter().enumerate() {
            if state[1] == 0.0 && k > 0 {
                continue; // unconnected admittance: the force does not depend on it
            }
            let (dk, mut du) = (1.0, f64::NAN);
            assert_eq!(
                unsafe {
                    fmu.lib
                        .fmi2GetDirectionalDerivative(i.c, &force, 1, &known, 1, &dk, &mut du)
                },
                OK
            );
            let d = 1e-7 * state[k].abs().max(1e-3);
            let at = |x: f64| {
                let mut s = state;
                s[k] = x;
                assert_eq!(i.set_reals(&inputs, &s), OK);
                i.get_real(force)
            };
            let fd = (at(state[k] + d) - at(state[k] - d)) / (2.0 * d);
            at(state[k]);
            assert!(
                (du - fd).abs() <= 1e-5 * fd.abs().max(1.0),
                "d rod.force / d {}: {du} vs {fd} at {state:?}",
                info.variables[known as usize].name
            );
        }
    }
}

fn step_time(i: &common::Instance) -> f64 {
    let mut t = 0.0;
    unsafe {
        i.fmu.lib.fmi2GetRealStatus(
            i.c,
            fmi_sys::fmi2::fmi2StatusKind_fmi2LastSuccessfulTime,
            &mut t,
        )
    };
    t
}

#[test]
fn a_position_outside_the_stroke_is_refused_when_set() {
    let info = fmus::actuator::info();
    let fmu = fmu();
    let i = fmu.instantiate("range");
    i.initialize();
    let before = i.get_real(vr(info, "rod.force"));
    assert_eq!(
        i.set_real(vr(info, "piston.position"), 0.5),
        ERROR,
        "in the declared range, outside stroke + deadLength: the model refuses it at once"
    );
    assert!(i.log.last().contains("piston.position"), "{}", i.log.last());
    assert_eq!(i.get_real(vr(info, "rod.force")), before);
    assert_eq!(
        i.do_step(0.0, 1e-3),
        OK,
        "the refused position was not kept"
    );
    assert_eq!(
        i.set_real(vr(info, "valve.command"), 1.5),
        ERROR,
        "declared range: refused at once"
    );
}

/// Where the force law and the directional derivative describe the same thing, they agree:
/// with the admittance unconnected, -forceLaw.damping is d rod.force / d piston.velocity (at
/// rest, eq. 45's steep slope), and the law belongs to the velocity given.
#[test]
fn the_force_laws_damping_is_the_directional_derivative_unconnected() {
    let info = fmus::actuator::info();
    let fmu = fmu();
    let i = fmu.instantiate("law");
    i.initialize();
    let (velocity, force) = (vr(info, "piston.velocity"), vr(info, "rod.force"));
    for v in [0.0, 0.02, -0.3] {
        assert_eq!(i.set_real(velocity, v), OK);
        assert_eq!(i.do_step(step_time(&i), 1e-3), OK, "{}", i.log.last());
        let (dk, mut du) = (1.0, f64::NAN);
        let status = unsafe {
            fmu.lib
                .fmi2GetDirectionalDerivative(i.c, &force, 1, &velocity, 1, &dk, &mut du)
        };
        assert_eq!(status, OK);
        let damping = i.get_real(vr(info, "forceLaw.damping"));
        assert!(
            (du + damping).abs() <= 1e-9 * damping,
            "{du} vs {damping} at {v} m/s"
        );
        assert_eq!(i.get_real(vr(info, "forceLaw.velocity")), v);
        if v == 0.0 {
            assert!((damping - 19_339.0).abs() < 1.0, "{damping}");
        }
    }
}
