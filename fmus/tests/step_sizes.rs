//! Every finite communication step h > 0 is taken, by every FMU the exporter builds (the
//! example too), through FMI 2.0 and FMI 3.0: a step too short to integrate advances the time
//! with the model held (the next step integrates the time held), a step too long for one call's
//! bounded work is discarded with the time reached, and only h ≤ 0 and non-finite h are refused.

mod common;

use common::fmi3::Fmu3;
use common::{vr, within, Driver, Fmu, DISCARD, ERROR, OK};
use fmi_export::ModelInfo;

/// Every FMU the exporter builds here: the project's and the example's, with their interfaces
/// and whether they export FMI 3.0.
fn exported() -> Vec<(&'static str, &'static ModelInfo, bool)> {
    let mut all: Vec<_> = fmus::all()
        .into_iter()
        .map(|f| (f.package, f.info, f.fmi3))
        .collect();
    all.push(("PneumaticSpring", &PneumaticSpring::interface::INFO, true));
    all
}

/// Runs `check` on a fresh instance of every exported FMU through each API it exports, each
/// within `seconds`; `release` picks the release builds (for steps that do much work).
fn on_every_instance(seconds: u64, release: bool, check: fn(&dyn Driver, &str)) {
    for (package, info, fmi3) in exported() {
        // Built before the clock starts: the bound is on the calls, not on cargo.
        common::library_in(package, !release);
        within(seconds, move || {
            let fmu = if release {
                Fmu::load_release(package, info.guid)
            } else {
                Fmu::load(package, info.guid)
            };
            check(&fmu.instantiate("steps"), &format!("{package} (FMI 2.0)"));
            if fmi3 {
                let fmu = if release {
                    Fmu3::load_release(package, info)
                } else {
                    Fmu3::load(package, info)
                };
                check(&fmu.instantiate("steps"), &format!("{package} (FMI 3.0)"));
            }
        });
    }
}

fn initialized_at(i: &dyn Driver, start: f64, who: &str) {
    assert_eq!(i.setup(start), OK, "{who}: {}", i.last_log());
    assert_eq!(i.enter_init(), OK, "{who}: {}", i.last_log());
    assert_eq!(i.exit_init(), OK, "{who}: {}", i.last_log());
}

#[test]
fn steps_below_the_time_resolution_are_taken() {
    on_every_instance(60, false, |i, who| {
        initialized_at(i, 0.0, who);
        let mut now = 0.0;
        for h in [5e-324, 2.2e-308, 1e-300, 1e-13, 9e-13] {
            assert_eq!(i.do_step(now, h), OK, "{who}: h = {h:e}: {}", i.last_log());
            now += h;
            assert_eq!(i.now(), now, "{who}: the time advanced by h = {h:e}");
        }
        assert_eq!(i.do_step(now, 1e-3), OK, "{who}: {}", i.last_log());
        // The last step of a run whose time is a sum of 10,000 steps of 1e-3 (OMSimulator's):
        // 1.03e-13 s to the stop time, below the 2.2e-12 s that t = 10 s resolves.
        let i_late = i;
        i_late.reset();
        let start = 9.999999999999897;
        initialized_at(i_late, start, who);
        assert_eq!(
            i_late.do_step(start, 10.0 - start),
            OK,
            "{who}: {}",
            i_late.last_log()
        );
        assert_eq!(i_late.now(), 10.0, "{who}");
    });
}

#[test]
fn only_steps_not_finite_and_positive_are_refused() {
    on_every_instance(60, false, |i, who| {
        initialized_at(i, 0.0, who);
        for h in [
            0.0,
            -0.0,
            -5e-324,
            -1e-3,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ] {
            assert_eq!(i.do_step(0.0, h), ERROR, "{who}: h = {h:e}");
            let message = i.last_log();
            assert!(
                message.contains("communicationStepSize")
                    && message.contains("finite and positive"),
                "{who}: {message}"
            );
        }
        assert_eq!(
            i.do_step(0.0, 1e-3),
            OK,
            "{who}: still usable: {}",
            i.last_log()
        );
    });
}

/// The time held is integrated: 1,000 steps of 5e-16 s (all held at t < 1e-12) and one of
/// 1e-3 − 5e-13 s give the spring-damper the rod work of one step of 1e-3 s (rod.work =
/// force · velocity · h is linear in the time integrated), not the 5e-10 less of the last step.
#[test]
fn the_time_held_is_integrated_by_the_next_step() {
    let info = fmus::spring_damper::info();
    let fmu = Fmu::load("SpringDamperActuator", info.guid);
    let work = |short_steps: usize| {
        let i = fmu.instantiate("held");
        assert_eq!(i.set_real(vr(info, "piston.velocity"), 0.5), OK);
        initialized_at(&i, 0.0, "SpringDamperActuator");
        let mut now = 0.0;
        for _ in 0..short_steps {
            assert_eq!(i.do_step(now, 5e-16), OK, "{}", i.log.last());
            now += 5e-16;
        }
        assert_eq!(i.do_step(now, 1e-3 - now), OK, "{}", i.log.last());
        i.get_real(vr(info, "rod.work"))
    };
    let (whole, split) = (work(0), work(1000));
    assert!(whole.abs() > 0.0, "the test case does work");
    let lost = whole * 5e-13 / 1e-3;
    assert!(
        (split - whole).abs() < 1e-3 * lost.abs(),
        "rod.work {split} after the held steps, {whole} in one step (holding alone loses {lost:e})"
    );
}

/// The longest steps come back within the bound on one call's work, done or discarded at the
/// time reached (never refused), with every output finite; the instance then goes on.
#[test]
fn the_longest_steps_end_done_or_discarded() {
    on_every_instance(300, true, |i, who| {
        for h in [1e3, 1e20, 1e300, f64::MAX] {
            i.reset();
            initialized_at(i, 0.0, who);
            let status = i.do_step(0.0, h);
            assert!(
                status == OK || status == DISCARD,
                "{who}: h = {h:e}: {status}: {}",
                i.last_log()
            );
            let reached = i.now();
            if status == OK {
                assert_eq!(reached, h, "{who}");
            } else {
                assert!((0.0..=h).contains(&reached), "{who}: reached {reached}");
            }
            let (s, v) = i.try_get_reals(&i.outputs());
            assert!(
                s == OK && v.iter().all(|x| x.is_finite()),
                "{who}: after h = {h:e}: {v:?}"
            );
            assert_state_round_trips(i, &format!("{who}: after h = {h:e}"));
        }
    });
}

/// The instance's state serializes and deserializes to the same bytes (every number in it
/// finite: an infinite step-size proposal after a step near the largest double was refused).
fn assert_state_round_trips(i: &dyn Driver, who: &str) {
    let mut state = std::ptr::null_mut();
    assert_eq!(i.get_state(&mut state), OK, "{who}: {}", i.last_log());
    let bytes = i.serialized(state).expect("serializes");
    let mut copy = i
        .deserialize(&bytes)
        .unwrap_or_else(|e| panic!("{who}: its own state is refused ({e}): {}", i.last_log()));
    assert_eq!(i.serialized(copy), Some(bytes), "{who}");
    assert_eq!(i.free_state(&mut copy), OK);
    assert_eq!(i.free_state(&mut state), OK);
}

/// The arm at rest (held at its static equilibrium by rod.force = rod.staticForce, or with its
/// base locked) accepts the longest steps; its state stays serializable after them (the
/// step-size proposal after an internal step above an eighth of the largest double had
/// overflowed to infinity, and the FMU refused its own state). The steps end within the
/// doubles: after a step of 1e300 one of the largest double would end beyond them and never
/// come near the overflow (the test missed it so).
#[test]
fn an_arm_at_rest_takes_the_longest_steps_and_keeps_a_serializable_state() {
    let info = fmus::arm::info();
    let fmu = Fmu::load_release("FlexibleArm", info.guid);
    within(300, move || {
        for (locked, gravity) in [(false, 9.81), (true, 9.81), (false, 0.0)] {
            let who = format!("FlexibleArm at rest (base.locked = {locked}, gravity = {gravity})");
            let i = fmu.instantiate("rest");
            let lock = vr(info, "base.locked");
            assert_eq!(
                unsafe { i.fmu.lib.fmi2SetBoolean(i.c, &lock, 1, &i32::from(locked)) },
                OK
            );
            assert_eq!(i.set_real(vr(info, "gravity"), gravity), OK);
            initialized_at(&i, 0.0, &who);
            let held = i.get_real(vr(info, "rod.staticForce"));
            assert_eq!(i.set_real(vr(info, "rod.force"), held), OK);
            for h in [1e3, 1e20, f64::MAX] {
                let now = i.now();
                let status = i.do_step(now, h);
                assert!(
                    status == OK || status == DISCARD,
                    "{who}: h = {h:e}: {}",
                    i.log.last()
                );
                assert_state_round_trips(&i, &format!("{who} after h = {h:e}"));
                if status == DISCARD {
                    break;
                }
            }
            // Held by gravity the arm takes them all. Without it the internal steps beyond about
            // 1e160 s are discarded: a pivot of the complex iteration matrix is then so small
            // that its squared modulus underflows, and the matrix counts as singular.
            if gravity > 0.0 {
                assert_eq!(i.now(), f64::MAX, "{who}: {}", i.log.last());
            }
        }
    });
}

/// The fuzz test's failure as a fixed call sequence: the arm at its defaults comes to rest over
/// a step of 1000 s, and its next step, of the largest double, ends in internal steps above an
/// eighth of it, after which the Radau solver's step-size proposal (up to 8 times the step) had
/// overflowed to infinity: the FMU then refused its own serialized state ("model.solver.h: inf
/// is not a finite number"). Through FMI 2.0 and 3.0.
#[test]
fn the_arm_takes_the_largest_double_after_a_long_step_and_keeps_a_serializable_state() {
    let info = fmus::arm::info();
    common::library_in("FlexibleArm", false);
    let check = |i: &dyn Driver, who: &str| {
        initialized_at(i, 0.0, who);
        for (t, h) in [(0.0, 1e3), (1e3, f64::MAX)] {
            assert_eq!(i.do_step(t, h), OK, "{who}: h = {h:e}: {}", i.last_log());
            assert_state_round_trips(i, &format!("{who}: after h = {h:e}"));
        }
        assert_eq!(i.now(), f64::MAX, "{who}");
    };
    within(120, move || {
        let fmu = Fmu::load_release("FlexibleArm", info.guid);
        check(&fmu.instantiate("long"), "FlexibleArm (FMI 2.0)");
        let fmu = Fmu3::load_release("FlexibleArm", info);
        check(&fmu.instantiate("long"), "FlexibleArm (FMI 3.0)");
    });
}

/// A step whose end lies beyond the largest double is discarded at its start, by every FMU
/// through each API, whether it would have been held or integrated: no double holds its end
/// (the instance's time had become infinite, and the FMU refused its own state). A step from
/// there that rounds back to the largest double is held as any short step.
#[test]
fn a_step_ending_beyond_the_largest_double_is_discarded_at_its_start() {
    on_every_instance(120, false, |i, who| {
        // 1e294 is shorter than the time resolution there (4e295 s), 1e300 longer.
        for h in [1e294, 1e300, f64::MAX] {
            i.reset();
            initialized_at(i, f64::MAX, who);
            assert_eq!(i.do_step(f64::MAX, 1e291), OK, "{who}: {}", i.last_log());
            assert_eq!(
                i.now(),
                f64::MAX,
                "{who}: f64::MAX + 1e291 rounds to f64::MAX"
            );
            assert_eq!(i.do_step(f64::MAX, h), DISCARD, "{who}: h = {h:e}");
            let message = i.last_log();
            assert!(
                message.contains("beyond the largest double"),
                "{who}: {message}"
            );
            assert_eq!(i.now(), f64::MAX, "{who}: h = {h:e}");
            assert_state_round_trips(i, &format!("{who}: after h = {h:e}"));
        }
    });
}
