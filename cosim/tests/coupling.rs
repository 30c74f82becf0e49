//! The coupled system through the FMI 2.0 C API of the two packaged FMUs.

mod common;

use cosim::{run, Connected, Fmus, Results, Scheme};

const GS: Scheme = Scheme::GaussSeidel(Connected::NONE);
const GS_ADMITTANCE: Scheme = Scheme::GaussSeidel(Connected::ADMITTANCE);

fn fmus() -> Fmus {
    Fmus::open(&common::actuator(), &common::arm()).unwrap()
}

/// Runs a scenario with this valve schedule, stop time and 1 ms steps.
fn simulate(schedule: &str, stop: f64, scheme: Scheme) -> Results {
    let s = common::scenario(&format!(
        "stop_time = {stop}\nmacro_step = 0.001\nscheme = \"{}\"\n[valve]\nschedule = {schedule}\n",
        scheme.name()
    ));
    let r = run(&s, &fmus(), scheme);
    assert!(r.error.is_none(), "{:?}", r.error);
    assert_eq!(r.stats.steps, s.steps());
    r
}

fn col<'a>(r: &'a Results, name: &str) -> &'a [f64] {
    r.column(name).unwrap()
}

/// First sample index at or after time `t`.
fn at(r: &Results, t: f64) -> usize {
    col(r, "time")
        .iter()
        .position(|&ti| ti >= t - 1e-9)
        .unwrap()
}

/// Chatter: samples (from time `from` on) where the sign of `name` flips and flips back at
/// the next step.
fn chatter(r: &Results, name: &str, from: f64) -> usize {
    col(r, name)[at(r, from)..]
        .windows(3)
        .filter(|w| w[0] * w[1] < 0.0 && w[1] * w[2] < 0.0)
        .count()
}

#[test]
fn the_system_starts_and_stays_at_rest_with_the_valve_closed() {
    for scheme in [GS_ADMITTANCE, Scheme::Jacobi(Connected::ADMITTANCE)] {
        let r = simulate("[[0.0, 0.0]]", 2.0, scheme);
        let angle = col(&r, "arm.base.angle");
        let drift = angle
            .iter()
            .map(|a| (a - angle[0]).abs())
            .fold(0.0, f64::max);
        println!("{}: base.angle drift {drift:e} rad over 2 s", scheme.name());
        assert!(drift < 1e-9, "{}: drift {drift} rad", scheme.name());
    }
}

/// A short push, then the valve closes and the piston stops mid-stroke. With the admittance
/// the friction force never alternates in sign step to step; without it, it does at almost
/// every step (the instability described in the contract's coupling semantics).
#[test]
fn the_admittance_ports_stop_the_chatter_at_rest() {
    let push = "[[0.0, 1.0], [0.05, 0.0]]";
    let (with, without) = (simulate(push, 6.0, GS_ADMITTANCE), simulate(push, 6.0, GS));
    let window = 3001 - 2;
    let (a, b) = (
        chatter(&with, "actuator.friction.force", 3.0),
        chatter(&without, "actuator.friction.force", 3.0),
    );
    println!("alternating friction sign in {a} (admittance) vs {b} (none) of {window} steps");
    assert_eq!(a, 0);
    assert!(b > window / 2, "{b}");
    let v = |r: &Results| {
        col(r, "arm.piston.velocity")[at(r, 3.0)..]
            .iter()
            .map(|v| v.abs())
            .fold(0.0, f64::max)
    };
    println!(
        "max |piston.velocity| after 3 s: {:e} vs {:e} m/s",
        v(&with),
        v(&without)
    );
    assert!(v(&with) < 0.1 * v(&without));
}

#[test]
fn the_paper_scenario_raises_the_arm_while_extending_and_lowers_it_while_retracting() {
    let s = cosim::Scenario::paper();
    let r = run(&s, &fmus(), s.scheme);
    assert!(r.error.is_none(), "{:?}", r.error);
    let angle = col(&r, "arm.base.angle");
    let x = col(&r, "arm.piston.position");
    let [[_, _], [rest, _], [retract, _], [rest2, _]] = s.valve.schedule[..] else {
        panic!("the paper's schedule has four phases")
    };
    let (i0, i1, i2, i3) = (0, at(&r, rest), at(&r, retract), at(&r, rest2));
    println!(
        "base.angle {:.3} -> {:.3} -> {:.3} -> {:.3} rad, piston {:.4} -> {:.4} -> {:.4} m",
        angle[i0], angle[i1], angle[i2], angle[i3], x[i0], x[i1], x[i3]
    );
    assert!(angle[i1] > angle[i0] + 0.2);
    assert!(angle[i3] < angle[i2] - 0.2);
    let stroke = 0.102;
    assert!(
        x[i1] > 0.9 * stroke && x[i3] < 0.1 * stroke,
        "most of the stroke"
    );
    // At rest in the last phase: the base moves less than 1 mrad over its last second (the
    // arm's vibration still shakes it a little).
    let last = &angle[at(&r, s.stop_time - 1.0)..];
    let spread = last.iter().fold(f64::NEG_INFINITY, |m, &a| m.max(a))
        - last.iter().fold(f64::INFINITY, |m, &a| m.min(a));
    assert!(spread < 1e-3, "{spread}");
}
