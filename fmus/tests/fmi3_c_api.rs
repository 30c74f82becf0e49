//! The FMUs through their FMI 3.0 symbols: misuse refused with an error and a message (NULL
//! pointers, foreign tokens, Event Mode, wrong types, wrong counts, calls out of sequence, the
//! functions of capabilities not declared), arrays read and set whole, `fmi3DoStep`'s
//! `lastSuccessfulTime` after a full and a discarded step, FMU states, derivatives, and the same
//! numbers as through FMI 2.0.

mod common;

use common::fmi3::{Fmu3, Instance3};
use common::{vr, Driver, Fmu, Instance, DISCARD, ERROR, OK};
use fmi_export::ModelInfo;
use std::ptr::{null, null_mut};

fn arm() -> Fmu3 {
    Fmu3::load("FlexibleArm", fmus::arm::info())
}

fn actuator() -> Fmu3 {
    Fmu3::load("PneumaticActuator", fmus::actuator::info())
}

/// Every FMU refuses a NULL instance without touching it, and a foreign token or Event Mode
/// at instantiation, with a message naming the argument.
#[test]
fn null_instances_foreign_tokens_and_event_mode_are_refused() {
    for f in fmus::all().into_iter().filter(|f| f.fmi3) {
        let fmu = Fmu3::load(f.package, f.info);
        let lib = &fmu.lib;
        let (mut event, mut term, mut early, mut last) = (false, false, false, 0.0);
        unsafe {
            assert_eq!(lib.fmi3ExitInitializationMode(null_mut()), ERROR);
            assert_eq!(
                lib.fmi3GetFloat64(null_mut(), null(), 0, null_mut(), 0),
                ERROR
            );
            let step = lib.fmi3DoStep(
                null_mut(),
                0.0,
                1e-3,
                false,
                &mut event,
                &mut term,
                &mut early,
                &mut last,
            );
            assert_eq!(step, ERROR);
            lib.fmi3FreeInstance(null_mut());
        }
        let log = fmu.refused_log("{00000000-0000-0000-0000-000000000000}", false);
        assert!(
            log.iter().any(|m| m.contains("instantiationToken")),
            "{log:?}"
        );
        let log = fmu.refused_log(f.info.guid, true);
        assert!(log.iter().any(|m| m.contains("Event Mode")), "{log:?}");
    }
}

/// Calls out of FMI 3.0's sequence are errors with a message naming the function and state.
#[test]
fn calls_out_of_sequence_are_refused() {
    let fmu = actuator();
    let i = fmu.instantiate("sequence");
    assert_eq!(i.do_step(0.0, 1e-3), ERROR);
    assert!(i
        .log
        .last()
        .contains("fmi3DoStep is not allowed in state Instantiated"));
    assert_eq!(i.try_get_reals(&[i.var("rod.force").vr]).0, ERROR);
    assert_eq!(i.exit_init(), ERROR);
    assert_eq!(unsafe { fmu.lib.fmi3EnterStepMode(i.c) }, ERROR);
    i.initialize();
    assert_eq!(i.enter_init(), ERROR, "initialization happens once");
    assert_eq!(unsafe { fmu.lib.fmi3EnterEventMode(i.c) }, ERROR);
    assert!(
        i.log.last().contains("fmi3EnterEventMode"),
        "{}",
        i.log.last()
    );
    assert!(i.log.last().contains("not supported"), "{}", i.log.last());
    assert_eq!(i.terminate(), OK);
    assert_eq!(i.do_step(0.0, 1e-3), ERROR);
    assert_eq!(i.reset(), OK);
    i.initialize();
    assert_eq!(i.do_step(0.0, 1e-3), OK, "{}", i.log.last());
}

/// Values of the wrong type, the wrong count, NULL arrays and unknown references are refused
/// and change nothing; an enumeration is an Int64, not an Int32.
#[test]
fn bad_arguments_are_errors_with_a_message() {
    let fmu = arm();
    let i = fmu.instantiate("arguments");
    let gauges = i.var("gauge.position").vr;
    assert_eq!(i.set_f64(&[gauges], &[0.1; 7]), ERROR);
    assert!(i.log.last().contains("nValues = 7"), "{}", i.log.last());
    assert_eq!(
        i.set_f64(&[gauges], &[0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 1e9]),
        ERROR
    );
    assert!(
        i.log.last().contains("outside its range"),
        "{}",
        i.log.last()
    );
    assert_eq!(i.set_f64(&[9999], &[1.0]), ERROR);
    assert!(i.log.last().contains("unknown value reference 9999"));
    let values = unsafe { fmu.lib.fmi3SetFloat64(i.c, &gauges, 1, null(), 8) };
    assert_eq!(values, ERROR);
    let family = i.var("arm.modeFamily").vr;
    assert_eq!(
        unsafe { fmu.lib.fmi3SetInt32(i.c, &family, 1, &2, 1) },
        ERROR,
        "an enumeration is set as Int64"
    );
    assert!(
        i.log.last().contains("is Int64, not Int32"),
        "{}",
        i.log.last()
    );
    assert_eq!(unsafe { fmu.lib.fmi3SetInt64(i.c, &family, 1, &2, 1) }, OK);
    assert_eq!(
        unsafe { fmu.lib.fmi3SetInt64(i.c, &family, 1, &3, 1) },
        ERROR
    );
    let time = fmus::arm::info().fmi3_time_vr;
    assert_eq!(i.set_f64(&[time], &[1.0]), ERROR, "time cannot be set");
    let calls: [(&str, &dyn Fn() -> u32); 3] = [
        ("Float32", &|| unsafe {
            fmu.lib.fmi3SetFloat32(i.c, &gauges, 1, &0.0, 1)
        }),
        ("UInt8", &|| unsafe {
            fmu.lib.fmi3SetUInt8(i.c, &gauges, 1, &0, 1)
        }),
        ("Clock", &|| unsafe {
            fmu.lib.fmi3SetClock(i.c, &gauges, 1, &false)
        }),
    ];
    for (what, call) in calls {
        assert_eq!(call(), ERROR, "{what}");
        let last = i.log.last();
        assert!(
            last.contains(&format!("unknown {what} value reference")),
            "{last}"
        );
    }
    i.initialize();
    assert_eq!(
        i.get(&["gauge.position"])[7],
        1.24,
        "the refused values left it as it was"
    );
}

/// Arrays come whole, in order, the same values as FMI 2.0's `name[i]` scalars; the
/// independent variable reads the instance's time; lastSuccessfulTime is the step's end.
/// Runs `body` on an initialized instance of `package` through each API.
fn both(package: &str, info: &'static ModelInfo, body: impl FnOnce(&Instance, &Instance3)) {
    let (fmu2, fmu3) = (Fmu::load(package, info.guid), Fmu3::load(package, info));
    let (a, b) = (fmu2.instantiate("fmi2"), fmu3.instantiate("fmi3"));
    a.initialize();
    b.initialize();
    body(&a, &b);
}

#[test]
fn arrays_and_time_match_the_fmi2_scalars() {
    both("FlexibleArm", fmus::arm::info(), arrays_and_time);
}

fn arrays_and_time(a: &Instance, b: &Instance3) {
    let info = fmus::arm::info();
    let force = vr(info, "rod.force");
    assert_eq!(a.set_real(force, 400.0), OK);
    assert_eq!(b.set_real(b.var("rod.force").vr, 400.0), OK);
    for k in 0..20 {
        let t = k as f64 * 1e-3;
        assert_eq!(a.do_step(t, 1e-3), OK);
        let (status, last, early) = b.step(t, 1e-3);
        assert_eq!(
            (status, last, early),
            (OK, t + 1e-3, false),
            "{}",
            b.log.last()
        );
    }
    let names = ["arm.q", "strain", "arm.naturalFrequency", "tip.deflection"];
    let three = b.get(&names);
    let scalars: Vec<u32> = ["arm.q", "strain", "arm.naturalFrequency"]
        .iter()
        .flat_map(|n| (1..=8).map(move |k| vr(info, &format!("{n}[{k}]"))))
        .chain([vr(info, "tip.deflection")])
        .collect();
    assert_eq!(
        three,
        a.get_reals(&scalars),
        "bit-identical through both APIs"
    );
    assert!(
        three[0] != 0.0 && three[16] > 1.0,
        "q_1 moved, f_1 in Hz: {three:?}"
    );
    assert!((b.now() - 0.02).abs() < 1e-15, "time = {}", b.now());
}

/// As through FMI 2.0: a rod force the arm cannot follow is discarded with the time reached;
/// then only reading, restoring and ending are allowed, and a restored state steps on.
#[test]
fn a_discarded_step_reports_the_time_reached() {
    let fmu = arm();
    let i = fmu.instantiate("discard");
    i.initialize();
    let force = i.var("rod.force").vr;
    let h = 0.01;
    assert_eq!(i.set_real(force, 5e3), OK);
    for k in 0..5 {
        assert_eq!(i.step(k as f64 * h, h).0, OK, "{}", i.log.last());
    }
    let mut before = null_mut();
    assert_eq!(i.get_state(&mut before), OK);
    assert_eq!(i.set_real(force, -5e3), OK);
    let (status, reached, early) = i.step(0.05, h);
    assert_eq!(status, DISCARD, "{}", i.log.last());
    assert!(!early, "a discard is no early return");
    assert!((0.05..0.06).contains(&reached), "reached {reached}");
    assert_eq!(i.now(), reached, "the instance is at lastSuccessfulTime");
    assert!(i.get(&["piston.position"])[0].is_finite());
    assert_eq!(i.step(reached, h).0, ERROR, "no step after a discard");
    assert_eq!(i.set_real(force, 0.0), ERROR, "no input after a discard");
    assert_eq!(i.set_state(before), OK);
    assert_eq!(i.set_real(force, 500.0), OK);
    assert_eq!(i.step(0.05, h).0, OK, "{}", i.log.last());
    assert_eq!(i.free_state(&mut before), OK);
    assert!(before.is_null());
}

/// A state saved, serialized and restored gives bit-identical steps; changed bytes are refused.
#[test]
fn fmu_states_restore_exactly_and_corrupt_bytes_are_refused() {
    let fmu = arm();
    let i = fmu.instantiate("states");
    i.initialize();
    assert_eq!(i.set_real(i.var("rod.force").vr, 300.0), OK);
    assert_eq!(i.do_step(0.0, 1e-3), OK);
    let mut s = null_mut();
    assert_eq!(i.get_state(&mut s), OK);
    let bytes = i.serialized(s).expect("serializes");
    let step = |i: &Instance3| {
        assert_eq!(i.do_step(1e-3, 1e-3), OK, "{}", i.log.last());
        i.get(&["arm.q", "piston.position"])
    };
    let first = step(&i);
    assert_eq!(i.set_state(s), OK);
    assert_eq!(step(&i), first, "restored");
    let mut copy = i.deserialize(&bytes).expect("deserializes");
    assert_eq!(i.set_state(copy), OK);
    assert_eq!(step(&i), first, "deserialized");
    let mut bad = bytes.clone();
    bad[bytes.len() / 2] ^= 1;
    assert_eq!(i.deserialize(&bad).err(), Some(ERROR));
    assert!(i.log.last().contains("corrupt"), "{}", i.log.last());
    assert_eq!(i.free_state(&mut copy), OK);
    assert_eq!(i.free_state(&mut s), OK);
    assert_eq!(i.set_state(s), ERROR, "a freed state is refused");
}

/// The actuator's directional derivatives are FMI 2.0's, bit for bit; a seed of the wrong
/// count is refused.
#[test]
fn directional_derivatives_match_fmi2() {
    both("PneumaticActuator", fmus::actuator::info(), directional);
}

fn directional(a: &Instance, b: &Instance3) {
    let info = fmus::actuator::info();
    let force = vr(info, "rod.force");
    let mut nonzero = 0;
    for known in ["valve.command", "piston.position", "piston.velocity"] {
        let (s2, d2) = a.derivative(force, vr(info, known));
        let (s3, d3) = b.derivative(b.var("rod.force").vr, b.var(known).vr);
        assert_eq!((s2, s3), (OK, OK), "{}", b.log.last());
        assert_eq!(d2.to_bits(), d3.to_bits());
        nonzero += usize::from(d2 != 0.0);
    }
    assert!(nonzero > 0, "some partial is not zero");
    let (force, x) = (b.var("rod.force").vr, b.var("piston.position").vr);
    let (seed, mut out) = ([1.0, 1.0], [0.0]);
    let two = unsafe {
        b.lib().fmi3GetDirectionalDerivative(
            b.c,
            &force,
            1,
            &x,
            1,
            seed.as_ptr(),
            2,
            out.as_mut_ptr(),
            1,
        )
    };
    assert_eq!(two, ERROR, "nSeed must be the knowns' count");
}

/// The arm's output derivatives are FMI 2.0's, arrays expanded; counts that do not match and
/// orders beyond the declared one are refused.
#[test]
fn output_derivatives_are_the_rates() {
    let arm = arm();
    let i = arm.instantiate("output derivatives");
    i.initialize();
    assert_eq!(i.set_real(i.var("rod.force").vr, 300.0), OK);
    assert_eq!(i.do_step(0.0, 0.01), OK);
    let derivatives = |vrs: &[u32], n_values: usize| {
        let mut values = vec![f64::NAN; n_values];
        let orders = vec![1; vrs.len()];
        let status = unsafe {
            let (vr, order, out) = (vrs.as_ptr(), orders.as_ptr(), values.as_mut_ptr());
            arm.lib
                .fmi3GetOutputDerivatives(i.c, vr, vrs.len(), order, out, n_values)
        };
        (status, values)
    };
    let (position, angle) = (i.var("piston.position").vr, i.var("base.angle").vr);
    let (status, values) = derivatives(&[position, angle], 2);
    assert_eq!(status, OK, "{}", i.log.last());
    let rates = i.get(&["piston.velocity", "base.angularVelocity"]);
    assert_eq!(values, rates, "the rates are the velocities");
    let (status, _) = derivatives(&[i.var("arm.q").vr], 8);
    assert_eq!(status, ERROR);
    assert!(
        i.log.last().contains("arm.q[1] provides no derivative"),
        "{}",
        i.log.last()
    );
    assert_eq!(
        derivatives(&[position, angle], 3).0,
        ERROR,
        "nValues counts them"
    );
    let mut values = [0.0];
    let order2 = unsafe {
        arm.lib
            .fmi3GetOutputDerivatives(i.c, &position, 1, &2, values.as_mut_ptr(), 1)
    };
    assert_eq!(order2, ERROR);
    assert!(
        i.log.last().contains("maxOutputDerivativeOrder"),
        "{}",
        i.log.last()
    );
}

/// The other interface types are not instantiated, and say why.
#[test]
fn model_exchange_and_scheduled_execution_are_refused() {
    let fmu = arm();
    let log = common::Log::default();
    let name = std::ffi::CString::new("me").unwrap();
    let token = std::ffi::CString::new(fmus::arm::info().guid).unwrap();
    let env = &log as *const common::Log as *mut std::ffi::c_void;
    let c = unsafe {
        fmu.lib.fmi3InstantiateModelExchange(
            name.as_ptr(),
            token.as_ptr(),
            null(),
            false,
            true,
            env,
            Some(common::fmi3::record),
        )
    };
    assert!(c.is_null());
    let c = unsafe {
        fmu.lib.fmi3InstantiateScheduledExecution(
            name.as_ptr(),
            token.as_ptr(),
            null(),
            false,
            true,
            env,
            Some(common::fmi3::record),
            None,
            None,
            None,
        )
    };
    assert!(c.is_null());
    let messages = log.messages();
    assert_eq!(messages.len(), 2, "{messages:?}");
    assert!(messages
        .iter()
        .all(|m| m.contains("supports co-simulation only")));
}
