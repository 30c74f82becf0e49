//! Every FMU of the project, loaded with libloading and driven only through the FMI 2.0 C API:
//! the normal sequence, misuse (calls out of order, NULL pointers, unknown references, NaN input,
//! a wrong GUID), FMU states, and instances stepped from several threads.

mod common;

use common::{Fmu, DISCARD, ERROR, OK};
use fmi_export::{Causality, ModelInfo, VarType};
use fmi_sys::fmi2 as sys;
use std::ffi::CString;

fn each_fmu(test: impl Fn(&Fmu, &'static ModelInfo)) {
    for fmu in fmus::all() {
        let loaded = Fmu::load(fmu.package, fmu.info.guid);
        test(&loaded, fmu.info);
    }
}

fn vrs_of(info: &ModelInfo, causality: Causality) -> Vec<u32> {
    info.variables
        .iter()
        .filter(|v| v.causality == causality && v.ty == VarType::Real)
        .map(|v| v.vr)
        .collect()
}

#[test]
fn a_wrong_guid_or_type_or_null_argument_refuses_to_instantiate() {
    each_fmu(|fmu, _| {
        assert!(fmu
            .instantiate_with_guid("a", "{00000000-0000-0000-0000-000000000000}")
            .is_none());
        let log = common::Log::default();
        let functions = common::callbacks(&log);
        let name = CString::new("b").unwrap();
        let guid = CString::new(fmu.guid.clone()).unwrap();
        let bad_guid = CString::new("100% wrong").unwrap();
        let me = unsafe {
            fmu.lib.fmi2Instantiate(
                name.as_ptr(),
                sys::fmi2Type_fmi2ModelExchange,
                guid.as_ptr(),
                std::ptr::null(),
                &functions,
                0,
                0,
            )
        };
        assert!(me.is_null());
        let no_name = unsafe {
            fmu.lib.fmi2Instantiate(
                std::ptr::null(),
                sys::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                &functions,
                0,
                0,
            )
        };
        assert!(no_name.is_null());
        let no_functions = unsafe {
            fmu.lib.fmi2Instantiate(
                name.as_ptr(),
                sys::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                std::ptr::null(),
                std::ptr::null(),
                0,
                0,
            )
        };
        assert!(no_functions.is_null());
        let wrong = unsafe {
            fmu.lib.fmi2Instantiate(
                name.as_ptr(),
                sys::fmi2Type_fmi2CoSimulation,
                bad_guid.as_ptr(),
                std::ptr::null(),
                &functions,
                0,
                0,
            )
        };
        assert!(wrong.is_null());
        assert_eq!(
            log.errors(),
            3,
            "each refusal but the one without callbacks is logged: {:?}",
            log.messages()
        );
        assert!(
            log.messages().iter().any(|m| m.contains("100%% wrong")),
            "% is escaped: {:?}",
            log.messages()
        );
    });
}

#[test]
fn calls_out_of_order_get_an_error_and_change_nothing() {
    each_fmu(|fmu, info| {
        let i = fmu.instantiate("order");
        let out = vrs_of(info, Causality::Output)[0];
        let mut v = 0.0;
        assert_eq!(i.do_step(0.0, 1e-3), ERROR);
        assert_eq!(
            unsafe { fmu.lib.fmi2GetReal(i.c, &out, 1, &mut v) },
            ERROR,
            "no outputs before Initialization Mode"
        );
        assert_eq!(i.exit_init(), ERROR);
        assert_eq!(unsafe { fmu.lib.fmi2Terminate(i.c) }, ERROR);
        assert!(
            i.log.last().contains("not allowed in state Instantiated"),
            "{}",
            i.log.last()
        );
        assert_eq!(i.setup(0.0), OK);
        assert_eq!(i.enter_init(), OK);
        assert_eq!(i.enter_init(), ERROR);
        assert_eq!(i.setup(0.0), ERROR);
        assert_eq!(i.do_step(0.0, 1e-3), ERROR);
        assert_eq!(i.exit_init(), OK);
        assert_eq!(i.do_step(0.0, 1e-3), OK, "{}", i.log.last());
        assert_eq!(unsafe { fmu.lib.fmi2Terminate(i.c) }, OK);
        assert_eq!(i.do_step(1e-3, 1e-3), ERROR);
        assert_eq!(unsafe { fmu.lib.fmi2Reset(i.c) }, OK);
        i.initialize();
        assert_eq!(
            i.do_step(0.0, 1e-3),
            OK,
            "after reset the instance runs again"
        );
    });
}

#[test]
fn null_pointers_get_an_error() {
    each_fmu(|fmu, info| {
        let null = std::ptr::null_mut();
        let vr = vrs_of(info, Causality::Output)[0];
        let mut v = 0.0;
        unsafe {
            assert_eq!(fmu.lib.fmi2DoStep(null, 0.0, 1e-3, 0), ERROR);
            assert_eq!(fmu.lib.fmi2GetReal(null, &vr, 1, &mut v), ERROR);
            assert_eq!(
                fmu.lib.fmi2SetupExperiment(null, 0, 0.0, 0.0, 0, 0.0),
                ERROR
            );
            assert_eq!(
                fmu.lib.fmi2GetFMUstate(null, &mut std::ptr::null_mut()),
                ERROR
            );
            fmu.lib.fmi2FreeInstance(null);
        }
        let i = fmu.instantiate("nulls");
        i.initialize();
        unsafe {
            assert_eq!(fmu.lib.fmi2GetReal(i.c, std::ptr::null(), 1, &mut v), ERROR);
            assert_eq!(
                fmu.lib.fmi2GetReal(i.c, &vr, 1, std::ptr::null_mut()),
                ERROR
            );
            assert_eq!(
                fmu.lib
                    .fmi2GetReal(i.c, std::ptr::null(), 0, std::ptr::null_mut()),
                OK,
                "empty arrays may be NULL"
            );
            assert_eq!(fmu.lib.fmi2SetReal(i.c, &vr, 1, std::ptr::null()), ERROR);
            assert_eq!(fmu.lib.fmi2GetFMUstate(i.c, std::ptr::null_mut()), ERROR);
            assert_eq!(
                fmu.lib
                    .fmi2SerializedFMUstateSize(i.c, std::ptr::null_mut(), std::ptr::null_mut()),
                ERROR
            );
            assert_eq!(
                fmu.lib.fmi2GetRealStatus(
                    i.c,
                    sys::fmi2StatusKind_fmi2LastSuccessfulTime,
                    std::ptr::null_mut()
                ),
                ERROR
            );
            assert_eq!(
                fmu.lib.fmi2SetDebugLogging(i.c, 1, 1, std::ptr::null()),
                ERROR
            );
        }
        assert!(i.log.messages().iter().any(|m| m.contains("is NULL")));
    });
}

#[test]
fn unknown_references_wrong_types_and_bad_values_get_an_error() {
    each_fmu(|fmu, info| {
        let i = fmu.instantiate("values");
        i.initialize();
        let n = info.variables.len() as u32;
        let output = vrs_of(info, Causality::Output)[0];
        // A signal source has no input.
        let input = vrs_of(info, Causality::Input).first().copied();
        let parameter = vrs_of(info, Causality::Parameter)[0];
        let mut v = 0.0;
        let mut k: sys::fmi2Integer = 0;
        unsafe {
            assert_eq!(fmu.lib.fmi2GetReal(i.c, &n, 1, &mut v), ERROR);
            assert_eq!(
                fmu.lib.fmi2GetInteger(i.c, &output, 1, &mut k),
                ERROR,
                "a Real is not an Integer"
            );
            let s = CString::new("x").unwrap();
            assert_eq!(fmu.lib.fmi2SetString(i.c, &0, 1, &s.as_ptr()), ERROR);
        }
        let before = i.get_real(output);
        assert_eq!(i.set_real(output, 1.0), ERROR, "outputs cannot be set");
        assert_eq!(
            i.set_real(parameter, 1.0),
            ERROR,
            "fixed parameters cannot be set after initialization"
        );
        if let Some(input) = input {
            for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
                assert_eq!(i.set_real(input, bad), ERROR);
            }
        }
        assert_eq!(i.get_real(output), before, "rejected calls change nothing");
        assert_eq!(i.do_step(0.0, 1e-3), OK, "{}", i.log.last());
        for vr in vrs_of(info, Causality::Output) {
            assert!(i.get_real(vr).is_finite());
        }
    });
}

#[test]
fn bad_step_arguments_get_an_error() {
    each_fmu(|fmu, _| {
        let i = fmu.instantiate("steps");
        i.initialize();
        assert_eq!(i.do_step(0.5, 1e-3), ERROR, "not the current time");
        assert_eq!(i.do_step(0.0, 0.0), ERROR);
        assert_eq!(i.do_step(0.0, -1e-3), ERROR);
        assert_eq!(i.do_step(0.0, f64::NAN), ERROR);
        assert_eq!(i.do_step(0.0, 1e-3), OK, "{}", i.log.last());
        let mut t = 0.0;
        assert_eq!(
            unsafe {
                fmu.lib
                    .fmi2GetRealStatus(i.c, sys::fmi2StatusKind_fmi2LastSuccessfulTime, &mut t)
            },
            OK
        );
        assert_eq!(t, 1e-3);
        let mut terminated = 1;
        assert_eq!(
            unsafe {
                fmu.lib.fmi2GetBooleanStatus(
                    i.c,
                    sys::fmi2StatusKind_fmi2Terminated,
                    &mut terminated,
                )
            },
            OK
        );
        assert_eq!(terminated, 0);
        let mut status = OK;
        assert_eq!(
            unsafe {
                fmu.lib
                    .fmi2GetStatus(i.c, sys::fmi2StatusKind_fmi2DoStepStatus, &mut status)
            },
            DISCARD
        );
        assert_eq!(unsafe { fmu.lib.fmi2CancelStep(i.c) }, ERROR);
        assert_eq!(
            unsafe { fmu.lib.fmi2GetRealOutputDerivatives(i.c, &0, 1, &1, &mut t) },
            ERROR
        );
    });
}

#[test]
fn fmu_states_restore_bit_identically_and_survive_serialization() {
    each_fmu(|fmu, info| {
        let i = fmu.instantiate("states");
        i.initialize();
        let outputs = vrs_of(info, Causality::Output);
        let run = |from: f64, steps: usize| -> Vec<u64> {
            let mut t = from;
            for _ in 0..steps {
                assert_eq!(i.do_step(t, 1e-3), OK, "{}", i.log.last());
                t += 1e-3;
            }
            i.get_reals(&outputs).iter().map(|x| x.to_bits()).collect()
        };
        run(0.0, 10);
        let saved = i.get_state();
        let first = run(0.01, 20);
        assert_eq!(i.set_state(saved), OK);
        assert_eq!(
            run(0.01, 20),
            first,
            "restored state continues bit-identically"
        );
        let bytes = i.serialize(saved);
        let other = fmu.instantiate("other");
        other.initialize();
        let copy = other.deserialize(&bytes).expect("deserializes");
        assert_eq!(other.set_state(copy), OK);
        let mut t = 0.01;
        for _ in 0..20 {
            assert_eq!(other.do_step(t, 1e-3), OK);
            t += 1e-3;
        }
        let moved: Vec<u64> = other
            .get_reals(&outputs)
            .iter()
            .map(|x| x.to_bits())
            .collect();
        assert_eq!(
            moved, first,
            "a deserialized state in another instance continues identically"
        );
        assert_eq!(other.deserialize(b"garbage").unwrap_err(), ERROR);
        assert_eq!(
            other.set_state(saved),
            ERROR,
            "a state of another instance is refused"
        );
        assert_eq!(i.free_state(saved), OK);
        assert_eq!(i.set_state(saved), ERROR, "a freed state is refused");
        assert_eq!(other.free_state(copy), OK);
    });
}

#[test]
fn instances_stepped_from_several_threads_share_nothing() {
    each_fmu(|fmu, info| {
        let outputs = vrs_of(info, Causality::Output);
        let run = || {
            let i = fmu.instantiate("thread");
            i.initialize();
            for k in 0..200 {
                assert_eq!(i.do_step(k as f64 * 1e-3, 1e-3), OK);
            }
            i.get_reals(&outputs)
                .iter()
                .map(|x| x.to_bits())
                .collect::<Vec<_>>()
        };
        let alone = run();
        std::thread::scope(|s| {
            let handles: Vec<_> = (0..4).map(|_| s.spawn(run)).collect();
            for h in handles {
                assert_eq!(h.join().unwrap(), alone);
            }
        });
    });
}

/// Each model's instances carry a marker derived from its GUID: one FMU's functions refuse
/// another FMU's instance without touching it.
#[test]
fn another_fmus_instance_is_refused() {
    let fmus: Vec<_> = fmus::all()
        .into_iter()
        .map(|f| (Fmu::load(f.package, f.info.guid), f.info))
        .collect();
    let markers: std::collections::HashSet<_> = fmus.iter().map(|(_, info)| info.marker).collect();
    assert_eq!(markers.len(), fmus.len(), "the markers differ");
    for (a, _) in &fmus {
        let instance = a.instantiate("mine");
        instance.initialize();
        for (b, _) in fmus.iter().filter(|(b, _)| b.guid != a.guid) {
            assert_eq!(unsafe { b.lib.fmi2DoStep(instance.c, 0.0, 1e-3, 1) }, ERROR);
            assert_eq!(unsafe { b.lib.fmi2Terminate(instance.c) }, ERROR);
        }
        assert_eq!(instance.do_step(0.0, 1e-3), OK, "the instance is untouched");
    }
}
