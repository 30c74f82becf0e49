//! The co-simulation's goal against the monolithic reference (an independent solution of the
//! same equations, one solver, no splitting): at 1 ms, Gauss-Seidel with admittance, actuator or
//! arm first, keeps base.angle within 1 % of its swing, and nothing chatters when the piston
//! stops; Gauss-Seidel with admittance runs up to 20 ms in either order; the adaptive scheme at
//! a 0.1 N force tolerance keeps it within 0.1 %. And the committed coupling-error page is what
//! `flexarm-cosim coupling-error` writes today.

mod common;

use cosim::accuracy::{all_rows, compare, page, range, reference_for, MACRO_STEPS, RESULTS_PAGE};
use cosim::reference::ReferenceResults;
use cosim::{Connected, Fmus, Scenario, Scheme};
use std::path::Path;
use std::sync::OnceLock;

/// The goal's tolerance on base.angle, as a fraction of its swing in the reference.
const ANGLE_FRACTION: f64 = 0.01;
/// Column of the wall time in the coupling-error table: machine-dependent, never compared.
const WALL_TIME_COLUMN: usize = 6;

/// The reference run of the paper's experiment, computed once for both tests (in a debug
/// build it is most of their time).
fn paper_reference() -> &'static ReferenceResults {
    static REFERENCE: OnceLock<ReferenceResults> = OnceLock::new();
    REFERENCE.get_or_init(|| reference_for(&Scenario::paper()).expect("reference"))
}

fn fmus() -> Fmus {
    Fmus::open(&common::actuator(), &common::arm()).expect("FMUs")
}

/// Each of `schemes` at 1 ms keeps base.angle within the goal of the reference and nothing
/// chatters at rest.
fn assert_goal_at_1_ms(schemes: &[Scheme]) {
    let reference = paper_reference();
    let swing = range(reference, |s| s.base_angle);
    assert!(swing > 0.5, "the arm swings: {swing} rad");
    for &scheme in schemes {
        let row =
            compare(&Scenario::paper(), &fmus(), scheme, 1e-3, reference).expect("comparison");
        assert!(
            row.failure.is_none(),
            "{}: {:?}",
            scheme.name(),
            row.failure
        );
        let d = row.deviation;
        println!(
            "{}: max |base.angle - reference| = {:.3e} rad = {:.3} % of the {swing:.3} rad swing; chatter {}",
            scheme.name(),
            d.base_angle,
            100.0 * d.base_angle / swing,
            d.chatter
        );
        assert!(d.base_angle < ANGLE_FRACTION * swing, "{}", scheme.name());
        assert_eq!(d.chatter, 0, "{}", scheme.name());
    }
}

#[test]
fn gauss_seidel_admittance_at_1_ms_is_within_1_percent_of_the_swing_in_either_order() {
    assert_goal_at_1_ms(&[
        Scheme::GaussSeidel(Connected::ADMITTANCE),
        Scheme::ArmFirst(Connected::ADMITTANCE),
    ]);
}

/// Gauss-Seidel with admittance runs to the end at 5, 10 and 20 ms in either order, with no
/// chatter at rest (the actuator's pressures follow the piston, and long steps follow the
/// admittance's path); actuator first at 5 ms it keeps the goal.
#[test]
fn gauss_seidel_admittance_runs_at_every_step_up_to_20_ms_in_either_order() {
    let reference = paper_reference();
    let swing = range(reference, |s| s.base_angle);
    for h in [5e-3, 1e-2, 2e-2] {
        for scheme in [
            Scheme::GaussSeidel(Connected::ADMITTANCE),
            Scheme::ArmFirst(Connected::ADMITTANCE),
        ] {
            let row = compare(&Scenario::paper(), &fmus(), scheme, h, reference).expect("run");
            let name = format!("{} at {h} s", scheme.name());
            assert!(row.failure.is_none(), "{name}: {:?}", row.failure);
            assert_eq!(row.deviation.chatter, 0, "{name}");
            let share = row.deviation.base_angle / swing;
            println!("{name}: base.angle {:.2} % of the swing", 100.0 * share);
            if h == 5e-3 && matches!(scheme, Scheme::GaussSeidel(_)) {
                assert!(share < ANGLE_FRACTION, "{name}: {share}");
            }
        }
    }
}

/// The schemes that extrapolate (rod.force with its output derivative) and interpolate (rod.force
/// and the piston's motion with input derivatives) hold the same goal at 1 ms; they read and set
/// the derivatives at every step, so this also checks them through the C API.
#[test]
fn jacobi_with_derivatives_at_1_ms_is_within_1_percent_of_the_swing() {
    assert_goal_at_1_ms(&[Scheme::JacobiExtrapolated, Scheme::JacobiInterpolated]);
}

/// The adaptive scheme at its tightest tabulated force tolerance keeps base.angle within 0.1 %
/// of the swing, compared at its own communication points, and reports its residuals.
#[test]
fn the_adaptive_scheme_at_0_1_n_is_within_0_1_percent_of_the_swing() {
    let reference = paper_reference();
    let swing = range(reference, |s| s.base_angle);
    let row = cosim::accuracy::adaptive::compare(&Scenario::paper(), &fmus(), 0.1, reference)
        .expect("comparison")
        .row;
    assert!(row.failure.is_none(), "{:?}", row.failure);
    let share = row.deviation.base_angle / swing;
    println!(
        "adaptive, 0.1 N: {} steps, {} rollbacks, base.angle {:.3} % of the swing, estimate {:.3e} J",
        row.stats.steps,
        row.stats.rollbacks,
        100.0 * share,
        row.estimate.sum
    );
    assert!(share < 1e-3, "{share}");
    assert!(row.estimate.sum > 0.0 && row.estimate.force <= 1.0);
}

/// The page's lines with the wall-time cell of every table row left out.
fn without_wall_time(page: &str) -> Vec<String> {
    page.lines()
        .map(|line| {
            if !line.starts_with('|') {
                return line.to_string();
            }
            let mut cells: Vec<&str> = line.split(" | ").collect();
            if cells.len() > WALL_TIME_COLUMN {
                cells.remove(WALL_TIME_COLUMN);
            }
            cells.join(" | ")
        })
        .collect()
}

#[test]
fn the_committed_coupling_error_page_is_current() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let committed = std::fs::read_to_string(root.join(RESULTS_PAGE)).expect("committed page");
    let (scenario, fmus, reference) = (Scenario::paper(), fmus(), paper_reference());
    let (rows, adaptive_rows) = all_rows(
        &scenario,
        &fmus,
        &MACRO_STEPS,
        &Scheme::all(),
        reference,
        &mut |_| {},
    )
    .expect("comparison");
    let want = without_wall_time(&committed);
    let floor = cosim::accuracy::timing::floor(&scenario, reference).expect("timing floor");
    let got = without_wall_time(&page(&scenario, &rows, &adaptive_rows, &floor, reference));
    for (k, (w, g)) in want.iter().zip(&got).enumerate() {
        assert_eq!(
            w,
            g,
            "{RESULTS_PAGE} line {} is stale: write it again with `cargo run --release -p packaging` and `cargo run --release -p cosim --bin flexarm-cosim -- coupling-error`",
            k + 1
        );
    }
    assert_eq!(
        want.len(),
        got.len(),
        "{RESULTS_PAGE} has a stale number of lines"
    );
}

/// The rod force law (the contract's extension 1): Gauss-Seidel with admittance and law within
/// 0.3 % of the swing at 10 ms, where admittance alone is 1.26 % off; Jacobi with both runs to
/// the end at 5, 10 and 20 ms without chatter up to 10 ms, where admittance alone diverges at 5
/// and 20 ms.
#[test]
fn the_force_law_takes_gauss_seidel_to_0_3_percent_at_10_ms_and_jacobi_through_every_step() {
    let reference = paper_reference();
    let swing = range(reference, |s| s.base_angle);
    let share = |scheme: Scheme, h: f64| {
        let row = compare(&Scenario::paper(), &fmus(), scheme, h, reference).expect("run");
        let name = format!("{} at {h} s", scheme.name());
        assert!(row.failure.is_none(), "{name}: {:?}", row.failure);
        let share = row.deviation.base_angle / swing;
        println!("{name}: base.angle {:.2} % of the swing", 100.0 * share);
        (share, row.deviation.chatter)
    };
    let (gs, chatter) = share(Scheme::GaussSeidel(Connected::BOTH), 1e-2);
    assert!(gs < 3e-3 && chatter == 0, "{gs}");
    let (held, _) = share(Scheme::GaussSeidel(Connected::ADMITTANCE), 1e-2);
    assert!(held > 3.0 * gs, "{held} against {gs}");
    for h in [5e-3, 1e-2, 2e-2] {
        let (jacobi, chatter) = share(Scheme::Jacobi(Connected::BOTH), h);
        assert!(jacobi < 0.2, "{jacobi}");
        assert!(h > 1e-2 || chatter == 0);
    }
}
