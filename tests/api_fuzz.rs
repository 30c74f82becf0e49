//! Property test of the C API surface: random call sequences with random arguments (unknown
//! references, NaN, huge and negative values, calls in any state) never crash an FMU, every call
//! returns a defined status, and every value an FMU reports as OK is finite.

mod common;

use common::{Fmu, ERROR, OK};
use fmi_sys::fmi2 as sys;
use proptest::prelude::*;

#[derive(Clone, Debug)]
enum Op {
    Setup,
    Enter,
    Exit,
    Step { at_now: bool, h: f64 },
    Set { vr: u32, value: f64 },
    Get { vr: u32 },
    SaveState,
    RestoreState,
    FreeState,
    Serialize,
    Derivative { unknown: u32, known: u32 },
    Terminate,
    Reset,
}

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(f64::NAN),
        Just(f64::INFINITY),
        Just(-1e300),
        Just(0.0),
        -2.0..2.0f64,
        0.0..0.2f64,
        -1e4..1e4f64,
    ]
}

fn op(n_vars: u32) -> impl Strategy<Value = Op> {
    let vr = 0..n_vars + 3;
    prop_oneof![
        Just(Op::Setup),
        Just(Op::Enter),
        Just(Op::Exit),
        (
            any::<bool>(),
            prop_oneof![
                Just(1e-3),
                Just(0.0),
                Just(-1.0),
                Just(f64::NAN),
                1e-6..0.05f64
            ]
        )
            .prop_map(|(at_now, h)| Op::Step { at_now, h }),
        (vr.clone(), value()).prop_map(|(vr, value)| Op::Set { vr, value }),
        vr.clone().prop_map(|vr| Op::Get { vr }),
        Just(Op::SaveState),
        Just(Op::RestoreState),
        Just(Op::FreeState),
        Just(Op::Serialize),
        (vr.clone(), vr).prop_map(|(unknown, known)| Op::Derivative { unknown, known }),
        Just(Op::Terminate),
        Just(Op::Reset),
    ]
}

fn defined(status: sys::fmi2Status) -> bool {
    matches!(status, OK | ERROR | common::DISCARD)
}

fn play(fmu: &Fmu, ops: &[Op]) {
    let i = fmu.instantiate("fuzz");
    let mut state: sys::fmi2FMUstate = std::ptr::null_mut();
    for op in ops {
        let status = match *op {
            Op::Setup => i.setup(0.0),
            Op::Enter => i.enter_init(),
            Op::Exit => i.exit_init(),
            Op::Step { at_now, h } => {
                let mut now = 0.0;
                unsafe {
                    fmu.lib.fmi2GetRealStatus(
                        i.c,
                        sys::fmi2StatusKind_fmi2LastSuccessfulTime,
                        &mut now,
                    )
                };
                i.do_step(if at_now { now } else { now + 0.5 }, h)
            }
            Op::Set { vr, value } => i.set_real(vr, value),
            Op::Get { vr } => {
                let mut v = f64::NAN;
                let s = unsafe { fmu.lib.fmi2GetReal(i.c, &vr, 1, &mut v) };
                assert!(s != OK || v.is_finite(), "reported {v} for {vr}");
                s
            }
            Op::SaveState => unsafe { fmu.lib.fmi2GetFMUstate(i.c, &mut state) },
            Op::RestoreState => i.set_state(state),
            Op::FreeState => unsafe { fmu.lib.fmi2FreeFMUstate(i.c, &mut state) },
            Op::Serialize => {
                let mut size = 0;
                let s = unsafe { fmu.lib.fmi2SerializedFMUstateSize(i.c, state, &mut size) };
                if s == OK {
                    let bytes = i.serialize(state);
                    let copy = i.deserialize(&bytes).expect("own bytes deserialize");
                    assert_eq!(i.free_state(copy), OK);
                }
                s
            }
            Op::Derivative { unknown, known } => {
                let (dk, mut du) = (1.0, f64::NAN);
                let s = unsafe {
                    fmu.lib
                        .fmi2GetDirectionalDerivative(i.c, &unknown, 1, &known, 1, &dk, &mut du)
                };
                assert!(s != OK || du.is_finite());
                s
            }
            Op::Terminate => unsafe { fmu.lib.fmi2Terminate(i.c) },
            Op::Reset => unsafe { fmu.lib.fmi2Reset(i.c) },
        };
        assert!(defined(status), "{op:?} returned {status}");
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn random_call_sequences_never_crash(seq in proptest::collection::vec(op(120), 1..60)) {
        for fmu in flexarm::fmus::all() {
            let loaded = Fmu::load(fmu.package, fmu.info.guid);
            play(&loaded, &seq);
        }
    }
}
