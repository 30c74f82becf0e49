//! The FlexibleArm through its C API: calculated parameters and outputs in Initialization Mode,
//! bad parameters refused with a message that names them, the locked base, a discarded step.

mod common;

use common::{vr, Fmu, DISCARD, ERROR, OK};

fn fmu() -> Fmu {
    Fmu::load("FlexibleArm", fmus::arm::info().guid)
}

#[test]
fn calculated_parameters_and_outputs_are_valid_in_initialization_mode() {
    let info = fmus::arm::info();
    let fmu = fmu();
    let i = fmu.instantiate("init");
    assert_eq!(i.setup(0.0), OK);
    assert_eq!(i.enter_init(), OK, "{}", i.log.last());
    let static_force = i.get_real(vr(info, "rod.staticForce"));
    assert!(
        static_force > 0.0,
        "the rod holds the arm up: {static_force}"
    );
    assert!((i.get_real(vr(info, "arm.naturalFrequency[1]")) - 3.170).abs() < 0.01);
    assert_eq!(i.get_real(vr(info, "arm.naturalFrequency[5]")), 0.0);
    assert!((i.get_real(vr(info, "piston.position")) - 0.051).abs() < 1e-12);
    assert!(i.get_real(vr(info, "piston.effectiveMass")) > 0.0);
    assert_eq!(i.set_real(vr(info, "initial.pistonPosition"), 0.07), OK);
    assert!(
        (i.get_real(vr(info, "piston.position")) - 0.07).abs() < 1e-12,
        "follows values set in Initialization Mode"
    );
    assert!(
        i.get_real(vr(info, "arm.angle")) > 0.0,
        "extending raises the arm"
    );
    assert_eq!(i.exit_init(), OK);
}

fn refused(name: &str, value: f64) {
    let info = fmus::arm::info();
    let fmu = fmu();
    let i = fmu.instantiate("bad");
    assert_eq!(i.set_real(vr(info, name), value), OK);
    assert_eq!(i.setup(0.0), OK);
    assert_eq!(
        i.enter_init(),
        ERROR,
        "{name} = {value} must fail initialization"
    );
    assert!(
        i.log.last().contains(name),
        "the message names {name}: {}",
        i.log.last()
    );
}

#[test]
fn bad_parameters_fail_initialization_naming_the_parameter() {
    refused("arm.innerDiameter", 0.03);
    refused("mechanism.couplerLength", 0.05);
    refused("initial.pistonPosition", 0.2);
    let info = fmus::arm::info();
    let fmu = fmu();
    let i = fmu.instantiate("modes");
    let modes = vr(info, "arm.modes");
    for bad in [0, 9] {
        assert_eq!(
            unsafe { fmu.lib.fmi2SetInteger(i.c, &modes, 1, &bad) },
            ERROR,
            "arm.modes = {bad}"
        );
    }
}

#[test]
fn a_locked_base_does_not_move() {
    let info = fmus::arm::info();
    let fmu = fmu();
    let i = fmu.instantiate("locked");
    let locked = vr(info, "base.locked");
    assert_eq!(unsafe { fmu.lib.fmi2SetBoolean(i.c, &locked, 1, &1) }, OK);
    i.initialize();
    let base = vr(info, "base.angle");
    let start = i.get_real(base);
    assert_eq!(i.set_real(vr(info, "rod.force"), 500.0), OK);
    for k in 0..100 {
        assert_eq!(i.do_step(k as f64 * 1e-3, 1e-3), OK);
    }
    // Held to round-off by the lock constraint (the projection stops at a few ulps).
    let moved = (i.get_real(base) - start).abs();
    assert!(moved < 1e-14, "base.angle moved by {moved:e} rad");
    assert!(i.get_real(vr(info, "piston.effectiveMass")) > 1e9);
}

/// A rod force the model cannot follow (±5 kN reversed after 50 ms bends the arm beyond its
/// second-order model) gives fmi2Discard, not fmi2Error: the time reached is reported, the
/// outputs can be read, nothing but what FMI 2.0 allows after a discard is accepted, and the
/// master goes on from a saved state with a smaller force.
#[test]
fn a_step_the_model_cannot_finish_is_discarded() {
    let info = fmus::arm::info();
    let fmu = fmu();
    let i = fmu.instantiate("discard");
    i.initialize();
    let force = vr(info, "rod.force");
    let h = 0.01;
    assert_eq!(i.set_real(force, 5e3), OK);
    for k in 0..5 {
        assert_eq!(i.do_step(k as f64 * h, h), OK, "{}", i.log.last());
    }
    let before = i.get_state();
    assert_eq!(i.set_real(force, -5e3), OK);
    assert_eq!(i.do_step(0.05, h), DISCARD, "{}", i.log.last());
    assert!(
        i.log.last().contains("positive definite") && !i.log.last().contains("diverged"),
        "{}",
        i.log.last()
    );
    let mut reached = f64::NAN;
    let status = unsafe {
        fmu.lib.fmi2GetRealStatus(
            i.c,
            fmi_sys::fmi2::fmi2StatusKind_fmi2LastSuccessfulTime,
            &mut reached,
        )
    };
    assert_eq!(status, OK);
    assert!((0.05..=0.06).contains(&reached), "reached {reached}");
    assert!(i.get_real(vr(info, "piston.position")).is_finite());
    assert_eq!(i.do_step(reached, h), ERROR, "no step after a discard");
    assert_eq!(i.set_real(force, 0.0), ERROR, "no input after a discard");
    assert_eq!(i.set_state(before), OK);
    assert_eq!(i.set_real(force, 500.0), OK);
    assert_eq!(i.do_step(0.05, h), OK, "{}", i.log.last());
    assert_eq!(i.free_state(before), OK);
}

/// A master's exchange that diverges is named as the cause when it drives the arm out of its
/// model: a spring of 400 kN/m on the piston (ω h about 3 against the arm's effective mass at
/// 5 ms steps) exchanged explicitly, its force from the piston at the step's start.
#[test]
fn a_discard_after_a_diverging_exchange_names_the_exchange() {
    let info = fmus::arm::info();
    let fmu = fmu();
    let i = fmu.instantiate("diverging");
    i.initialize();
    let (force, piston) = (vr(info, "rod.force"), vr(info, "piston.position"));
    let (x0, f0) = (i.get_real(piston), i.get_real(vr(info, "rod.staticForce")));
    let h = 5e-3;
    let status = (0..400)
        .map(|k| {
            let spring = f0 - 4e5 * (i.get_real(piston) - x0);
            assert_eq!(
                i.set_real(force, spring.clamp(-5e4, 5e4)),
                OK,
                "{}",
                i.log.last()
            );
            i.do_step(k as f64 * h, h)
        })
        .find(|&s| s != OK);
    assert_eq!(status, Some(DISCARD), "{}", i.log.last());
    let said = i.log.last();
    assert!(said.contains("positive definite"), "{said}");
    assert!(
        said.contains("diverged at this macro step (0.005 s)"),
        "{said}"
    );
    assert!(said.contains("piston.effectiveMass"), "{said}");
}

/// First-order output derivatives are the rates among the outputs; other orders and
/// non-outputs are refused.
#[test]
fn output_derivatives_are_the_outputs_rates() {
    let info = fmus::arm::info();
    let fmu = fmu();
    let i = fmu.instantiate("derivatives");
    i.initialize();
    assert_eq!(i.set_real(vr(info, "rod.force"), 300.0), OK);
    assert_eq!(i.do_step(0.0, 0.01), OK);
    let names = ["piston.position", "piston.velocity", "base.angle"];
    let vrs: Vec<u32> = names.iter().map(|n| vr(info, n)).collect();
    let mut d = [f64::NAN; 3];
    let status = unsafe {
        fmu.lib.fmi2GetRealOutputDerivatives(
            i.c,
            vrs.as_ptr(),
            3,
            [1, 1, 1].as_ptr(),
            d.as_mut_ptr(),
        )
    };
    assert_eq!(status, OK, "{}", i.log.last());
    let rates = [
        "piston.velocity",
        "piston.acceleration",
        "base.angularVelocity",
    ];
    for (k, rate) in rates.iter().enumerate() {
        assert_eq!(d[k], i.get_real(vr(info, rate)), "{}", names[k]);
    }
    let order2 = unsafe {
        fmu.lib
            .fmi2GetRealOutputDerivatives(i.c, vrs.as_ptr(), 1, &2, d.as_mut_ptr())
    };
    assert_eq!(order2, ERROR);
    let input = vr(info, "rod.force");
    let of_input = unsafe {
        fmu.lib
            .fmi2GetRealOutputDerivatives(i.c, &input, 1, &1, d.as_mut_ptr())
    };
    assert_eq!(of_input, ERROR);
}

/// fmi2SetRealInputDerivatives: rod.force's first derivative ramps the force over the next step
/// (the outputs then read with the force reached), other derivatives are refused.
#[test]
fn the_rod_force_is_interpolated_over_the_step() {
    let info = fmus::arm::info();
    let fmu = fmu();
    let (ramped, held) = (fmu.instantiate("ramped"), fmu.instantiate("held"));
    let force = vr(info, "rod.force");
    for i in [&ramped, &held] {
        i.initialize();
        assert_eq!(i.set_real(force, 200.0), OK);
    }
    let set = |i: &common::Instance, vr: u32, order: i32, value: f64| unsafe {
        fmu.lib
            .fmi2SetRealInputDerivatives(i.c, &vr, 1, &order, &value)
    };
    assert_eq!(set(&ramped, force, 1, 2e4), OK, "{}", ramped.log.last());
    assert_eq!(set(&ramped, force, 2, 1.0), ERROR);
    assert_eq!(set(&ramped, vr(info, "piston.position"), 1, 1.0), ERROR);
    assert_eq!(ramped.do_step(0.0, 0.01), OK);
    assert_eq!(held.do_step(0.0, 0.01), OK);
    let x = vr(info, "piston.position");
    assert!(
        ramped.get_real(x) > held.get_real(x) + 1e-5,
        "the ramp pushes further"
    );
    // The derivative applied to that step only: the next step is the one with rate 0.
    let saved = ramped.get_state();
    assert_eq!(ramped.do_step(0.01, 0.01), OK);
    let unset = ramped.get_real(x);
    assert_eq!(ramped.set_state(saved), OK);
    assert_eq!(set(&ramped, force, 1, 0.0), OK);
    assert_eq!(ramped.do_step(0.01, 0.01), OK);
    assert_eq!(ramped.get_real(x), unset);
    assert_eq!(ramped.free_state(saved), OK);
}

/// The messages in category `logModel`.
fn model_messages(i: &common::Instance) -> Vec<String> {
    let log = i.log.0.lock().unwrap();
    log.iter()
        .filter(|(_, category, _)| category == "logModel")
        .map(|(_, _, m)| m.clone())
        .collect()
}

#[test]
fn the_masters_tolerance_and_logger_reach_the_model() {
    let fmu = fmu();
    let category = std::ffi::CString::new("logModel").unwrap();
    let categories = [category.as_ptr()];
    let tighter = fmu.instantiate("tighter");
    unsafe {
        assert_eq!(
            fmu.lib
                .fmi2SetDebugLogging(tighter.c, 1, 1, categories.as_ptr()),
            OK
        );
        assert_eq!(
            fmu.lib
                .fmi2SetupExperiment(tighter.c, 1, 1e-9, 0.0, 1, 10.0),
            OK
        );
    }
    assert_eq!(tighter.enter_init(), OK, "{}", tighter.log.last());
    let said = model_messages(&tighter);
    assert!(
        said.iter().any(|m| m.contains("relative tolerance 1e-9")),
        "the arm reports the master's tighter tolerance: {said:?}"
    );
    let looser = fmu.instantiate("looser");
    unsafe {
        assert_eq!(
            fmu.lib
                .fmi2SetDebugLogging(looser.c, 1, 1, categories.as_ptr()),
            OK
        );
        assert_eq!(
            fmu.lib.fmi2SetupExperiment(looser.c, 1, 1e-3, 0.0, 0, 0.0),
            OK
        );
    }
    assert_eq!(looser.enter_init(), OK);
    let said = model_messages(&looser);
    assert!(
        said.iter().any(|m| m.contains("relative tolerance 1e-6")),
        "a looser master tolerance leaves solver.relativeTolerance: {said:?}"
    );
    let quiet = fmu.instantiate("quiet");
    quiet.initialize();
    assert!(
        model_messages(&quiet).is_empty(),
        "logModel is off by default"
    );
}

#[test]
fn a_bad_experiment_is_refused() {
    let fmu = fmu();
    for (tolerance, stop) in [
        (f64::NAN, 1.0),
        (-1e-6, 1.0),
        (1e-6, -1.0),
        (1e-6, f64::INFINITY),
    ] {
        let i = fmu.instantiate("bad");
        let status = unsafe { fmu.lib.fmi2SetupExperiment(i.c, 1, tolerance, 0.0, 1, stop) };
        assert_eq!(status, ERROR, "tolerance {tolerance}, stop {stop}");
        assert!(
            i.log.last().contains("fmi2SetupExperiment"),
            "{}",
            i.log.last()
        );
    }
}
