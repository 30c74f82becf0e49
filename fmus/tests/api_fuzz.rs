//! Property test of the C API surface over the release builds of the FMUs, through the FMI 2.0
//! symbols of all four and the FMI 3.0 symbols of the three that export them: random call
//! sequences with random arguments (unknown references, NaN, infinities, subnormal and huge
//! values, step sizes from 1e-300 to 1e20, calls in any state, FMU states saved, restored,
//! serialized and corrupted) never crash or hang an FMU, every call returns a defined status,
//! every value an FMU reports as OK is finite, and every output read after an accepted call is
//! finite. At least 100,000 calls per run and API.

mod common;

use common::fmi3::Fmu3;
use common::{Driver, Fmu, DISCARD, ERROR, OK};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};
use std::cell::Cell;
use std::ffi::c_void;
use std::time::{Duration, Instant};

/// Sequences per run and their lengths: about 130,000 calls over the FMUs of each API.
const CASES: u32 = 100;
const LENGTH: std::ops::Range<usize> = 100..300;
const MIN_CALLS: usize = 100_000;
/// The longest any one call may take (release build): a hang fails the test.
const MAX_CALL: Duration = Duration::from_secs(20);

#[derive(Clone, Debug)]
enum Op {
    Setup(f64),
    Enter,
    Exit,
    Step {
        at_now: bool,
        h: f64,
    },
    Set {
        vr: u32,
        value: f64,
    },
    SetInteger {
        vr: u32,
        value: i32,
    },
    Get {
        vr: u32,
    },
    SaveState,
    RestoreState,
    FreeState,
    /// Serialize the saved state, deserialize it, and check the copy serializes to the same bytes.
    RoundTrip,
    /// Serialize the saved state and offer it back with one byte changed: refused.
    Corrupt {
        at: usize,
        xor: u8,
    },
    Derivative {
        unknown: u32,
        known: u32,
    },
    Terminate,
    /// fmi2Reset, then (`again`) setup and both initialization calls.
    Reset {
        again: bool,
    },
}

/// A magnitude 10^e with a sign, e uniform: subnormal to huge.
fn log_uniform(lo: f64, hi: f64) -> impl Strategy<Value = f64> {
    (any::<bool>(), lo..hi).prop_map(|(neg, e)| if neg { -(10f64.powf(e)) } else { 10f64.powf(e) })
}

fn value() -> impl Strategy<Value = f64> {
    prop_oneof![
        prop::sample::select(vec![
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            5e-324,
            -5e-324,
            2.2e-308,
            1e308,
            -1e308,
            0.0,
            1.0,
        ]),
        -2.0..2.0f64,
        0.0..0.2f64,
        -1e4..1e4f64,
        log_uniform(-324.0, 308.0),
    ]
}

fn step_size() -> impl Strategy<Value = f64> {
    prop_oneof![
        4 => Just(1e-3),
        2 => 1e-6..0.05f64,
        2 => log_uniform(-300.0, 20.0).prop_map(f64::abs),
        1 => prop::sample::select(vec![5e-324, 0.0, -1.0, f64::NAN, 1e-13, 1e-12, 1e3, 1e20, f64::MAX]),
    ]
}

fn op(n_vars: u32) -> impl Strategy<Value = Op> {
    let vr = 0..n_vars + 3;
    prop_oneof![
        1 => prop::sample::select(vec![0.0, 10.0, -1e300, f64::NAN]).prop_map(Op::Setup),
        1 => Just(Op::Enter),
        1 => Just(Op::Exit),
        12 => (prop::bool::weighted(0.9), step_size()).prop_map(|(at_now, h)| Op::Step { at_now, h }),
        12 => (vr.clone(), value()).prop_map(|(vr, value)| Op::Set { vr, value }),
        2 => (vr.clone(), -3..12i32).prop_map(|(vr, value)| Op::SetInteger { vr, value }),
        6 => vr.clone().prop_map(|vr| Op::Get { vr }),
        3 => Just(Op::SaveState),
        3 => Just(Op::RestoreState),
        1 => Just(Op::FreeState),
        3 => Just(Op::RoundTrip),
        2 => (any::<usize>(), 1..=255u8).prop_map(|(at, xor)| Op::Corrupt { at, xor }),
        2 => (vr.clone(), vr).prop_map(|(unknown, known)| Op::Derivative { unknown, known }),
        1 => Just(Op::Terminate),
        2 => any::<bool>().prop_map(|again| Op::Reset { again }),
    ]
}

fn defined(status: u32) -> bool {
    matches!(status, OK | ERROR | DISCARD)
}

/// An FMU's library, through one API's symbols.
enum Library {
    Fmi2(Box<Fmu>),
    Fmi3(Box<Fmu3>),
}

/// One FMU under test and the number of calls made into it.
struct Subject {
    lib: Library,
    calls: Cell<usize>,
    longest: Cell<Duration>,
}

impl Subject {
    fn count(&self, n: usize) {
        self.calls.set(self.calls.get() + n);
    }

    /// Every output, read at once: finite if the read is OK.
    fn check_outputs(&self, i: &dyn Driver, after: &Op) {
        let (s, v) = i.try_get_reals(&i.outputs());
        self.count(1);
        assert!(
            s != OK || v.iter().all(|x| x.is_finite()),
            "non-finite output after {after:?}: {v:?}"
        );
    }

    fn play(&self, ops: &[Op]) {
        match &self.lib {
            Library::Fmi2(fmu) => self.play_on(&fmu.instantiate("fuzz"), ops),
            Library::Fmi3(fmu) => self.play_on(&fmu.instantiate("fuzz"), ops),
        }
    }

    fn play_on(&self, i: &dyn Driver, ops: &[Op]) {
        let mut state: *mut c_void = std::ptr::null_mut();
        self.count(1);
        for op in ops {
            let started = Instant::now();
            let status = self.call(i, op, &mut state);
            let took = started.elapsed();
            assert!(took < MAX_CALL, "{op:?} took {took:?}");
            self.longest.set(self.longest.get().max(took));
            assert!(defined(status), "{op:?} returned {status}");
            if status == OK {
                self.check_outputs(i, op);
            }
        }
    }

    fn call(&self, i: &dyn Driver, op: &Op, state: &mut *mut c_void) -> u32 {
        self.count(1);
        match *op {
            Op::Setup(start) => i.setup(start),
            Op::Enter => i.enter_init(),
            Op::Exit => i.exit_init(),
            Op::Step { at_now, h } => {
                let now = i.now();
                self.count(1);
                i.do_step(if at_now { now } else { now + 0.5 }, h)
            }
            Op::Set { vr, value } => i.set_real(vr, value),
            Op::SetInteger { vr, value } => i.set_integer(vr, value),
            Op::Get { vr } => {
                let (s, v) = i.try_get_reals(&[vr]);
                assert!(
                    s != OK || v.iter().all(|x| x.is_finite()),
                    "reported {v:?} for {vr}"
                );
                s
            }
            Op::SaveState => i.get_state(state),
            Op::RestoreState => i.set_state(*state),
            Op::FreeState => i.free_state(state),
            Op::RoundTrip => self.round_trip(i, *state),
            Op::Corrupt { at, xor } => self.corrupt(i, *state, at, xor),
            Op::Derivative { unknown, known } => {
                let (s, du) = i.derivative(unknown, known);
                assert!(s != OK || du.is_finite());
                s
            }
            Op::Terminate => i.terminate(),
            Op::Reset { again } => {
                let s = i.reset();
                if again {
                    self.count(3);
                    i.setup(0.0);
                    i.enter_init();
                    i.exit_init();
                }
                s
            }
        }
    }

    fn round_trip(&self, i: &dyn Driver, state: *mut c_void) -> u32 {
        self.count(2);
        let Some(bytes) = i.serialized(state) else {
            return ERROR;
        };
        let mut copy = i.deserialize(&bytes).expect("own bytes deserialize");
        assert_eq!(
            i.serialized(copy),
            Some(bytes),
            "the copy is exactly the state"
        );
        assert_eq!(i.set_state(copy), OK);
        assert_eq!(i.free_state(&mut copy), OK);
        self.count(6);
        OK
    }

    fn corrupt(&self, i: &dyn Driver, state: *mut c_void, at: usize, xor: u8) -> u32 {
        self.count(2);
        let Some(mut bytes) = i.serialized(state) else {
            return ERROR;
        };
        let at = at % bytes.len();
        bytes[at] ^= xor;
        self.count(1);
        assert_eq!(
            i.deserialize(&bytes).err(),
            Some(ERROR),
            "byte {at} ^ {xor} accepted"
        );
        ERROR
    }
}

/// Runs the property over `subjects` and returns the number of calls made.
fn fuzz(subjects: &[Subject]) -> usize {
    let mut runner = TestRunner::new(Config {
        cases: CASES,
        failure_persistence: None,
        ..Config::default()
    });
    let started = Instant::now();
    // Most sequences start initialized, so that most of their calls meet a running instance.
    let sequences = (
        prop::bool::weighted(0.8),
        prop::collection::vec(op(120), LENGTH),
    )
        .prop_map(|(start, ops)| {
            let prefix = [Op::Setup(0.0), Op::Enter, Op::Exit];
            let prefix = if start { &prefix[..] } else { &[] };
            prefix.iter().cloned().chain(ops).collect::<Vec<_>>()
        });
    runner
        .run(&sequences, |seq| {
            for s in subjects {
                s.play(&seq);
            }
            Ok(())
        })
        .unwrap();
    let calls: Vec<usize> = subjects.iter().map(|s| s.calls.get()).collect();
    let longest: Vec<Duration> = subjects.iter().map(|s| s.longest.get()).collect();
    let total: usize = calls.iter().sum();
    eprintln!(
        "{total} calls ({calls:?}) in {:.1} s; the longest call of each FMU {longest:?}",
        started.elapsed().as_secs_f64()
    );
    total
}

fn subject(lib: Library) -> Subject {
    Subject {
        lib,
        calls: Cell::new(0),
        longest: Cell::new(Duration::ZERO),
    }
}

#[test]
fn random_call_sequences_never_crash_hang_or_report_non_finite_values() {
    let subjects: Vec<Subject> = fmus::all()
        .into_iter()
        .map(|f| {
            subject(Library::Fmi2(Box::new(Fmu::load_release(
                f.package,
                f.info.guid,
            ))))
        })
        .collect();
    let total = fuzz(&subjects);
    assert!(total >= MIN_CALLS, "only {total} calls");
}

/// The same through the FMI 3.0 symbols (value references of arrays set and read whole).
#[test]
fn random_fmi3_call_sequences_never_crash_hang_or_report_non_finite_values() {
    let subjects: Vec<Subject> = fmus::all()
        .into_iter()
        .filter(|f| f.fmi3)
        .map(|f| {
            subject(Library::Fmi3(Box::new(Fmu3::load_release(
                f.package, f.info,
            ))))
        })
        .collect();
    let total = fuzz(&subjects);
    assert!(total >= MIN_CALLS, "only {total} calls");
}
