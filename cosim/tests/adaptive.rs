//! The adaptive scheme through the FMI 2.0 C API of the two packaged FMUs: its own columns
//! account for every step, its steps end on valve changes and on end-stop contact, and they
//! grow while the system rests.

mod common;

use cosim::{run, Fmus, Results, Scenario, Scheme};

fn fmus() -> Fmus {
    Fmus::open(&common::actuator(), &common::arm()).unwrap()
}

/// The paper's experiment up to `stop` under the adaptive scheme.
fn paper(stop: f64) -> (Scenario, Results) {
    let s = Scenario::paper().with_stop_time(stop).unwrap();
    let r = run(&s, &fmus(), Scheme::Adaptive);
    assert!(r.error.is_none(), "{:?}", r.error);
    (s, r)
}

fn col<'a>(r: &'a Results, name: &str) -> &'a [f64] {
    r.column(name).unwrap()
}

#[test]
fn the_master_columns_account_for_every_step() {
    let (s, r) = paper(2.0);
    let (time, step) = (col(&r, "time"), col(&r, "master.macroStep"));
    let (e, sum) = (
        col(&r, "master.errorEstimate"),
        col(&r, "master.errorEstimateSum"),
    );
    assert_eq!(r.stats.steps, r.len() - 1);
    assert_eq!(*time.last().unwrap(), s.stop_time);
    let mut running = 0.0;
    for k in 1..r.len() {
        assert!((time[k] - time[k - 1] - step[k]).abs() < 1e-12, "step {k}");
        assert!(
            step[k] <= s.adaptive.max_step + s.adaptive.min_step,
            "step {k}"
        );
        running += e[k];
        assert!(
            (sum[k] - running).abs() <= 1e-12 * running.max(1.0),
            "sum {k}"
        );
    }
    assert_eq!(r.estimate.sum, *sum.last().unwrap());
    assert!(r.estimate.sum > 0.0 && r.estimate.force > 0.0);
    let (min, max) = (r.stats.min_step, r.stats.max_step);
    println!(
        "{} steps of {min:.2e} to {max:.2e} s, {} rollbacks, estimate {:.3e} J",
        r.stats.steps, r.stats.rollbacks, r.estimate.sum
    );
    assert!(r.stats.rollbacks > 0, "the impact is located by rollback");
    // The valve closes at 1.5 s: a communication point falls on it.
    assert!(time.contains(&1.5), "no step ends at the valve change");
}

/// Every step in which the piston reaches an end stop ends within one smallest step of the
/// contact's beginning: the penetration it ends with is at most what the piston travels in
/// `min_step` (with a margin for its deceleration by the stop).
#[test]
fn steps_end_on_end_stop_contact_not_across_it() {
    let (s, r) = paper(4.0);
    let arm = fmus().arm.instantiate("arm").unwrap();
    arm.setup(0.0).unwrap();
    arm.enter_initialization().unwrap();
    let stroke = arm.get_real("cylinder.stroke").unwrap();
    let (x, v) = (
        col(&r, "arm.piston.position"),
        col(&r, "arm.piston.velocity"),
    );
    let past = |x: f64| (-x).max(x - stroke).max(0.0);
    let mut impacts = 0;
    for k in 1..r.len() {
        if past(x[k - 1]) == 0.0 && past(x[k]) > 0.0 {
            impacts += 1;
            let travel = 2.0 * v[k - 1].abs() * s.adaptive.min_step;
            assert!(past(x[k]) <= travel, "step {k}: {} m in", past(x[k]));
        }
    }
    assert!(impacts >= 2, "{impacts} impacts (extend and retract)");
}

#[test]
fn at_rest_the_steps_grow_to_their_largest_and_the_system_stays_put() {
    let s = common::scenario(
        "stop_time = 2.0\nmacro_step = 0.001\nscheme = \"adaptive\"\n[valve]\nschedule = [[0.0, 0.0]]\n",
    );
    let r = run(&s, &fmus(), Scheme::Adaptive);
    assert!(r.error.is_none(), "{:?}", r.error);
    let angle = col(&r, "arm.base.angle");
    let drift = angle
        .iter()
        .map(|a| (a - angle[0]).abs())
        .fold(0.0, f64::max);
    println!("{} steps, base.angle drift {drift:e} rad", r.stats.steps);
    assert!(drift < 1e-9, "drift {drift} rad");
    assert!((r.stats.max_step / s.adaptive.max_step - 1.0).abs() < 1e-9);
    assert!(r.stats.steps < 40, "{} steps", r.stats.steps);
}
