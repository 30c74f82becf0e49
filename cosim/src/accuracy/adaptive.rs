//! The adaptive scheme's rows of the coupling-error page: one per force tolerance, with the
//! steps it took, its rollbacks, and its own error estimate beside the true error.

use super::{errors, outcome, range, Row};
use crate::reference::ReferenceResults;
use crate::{Error, Fmus, Scenario, Scheme};

/// `adaptive.force_tolerance` of the tabulated runs (N); the rest of `[adaptive]` is the
/// scenario's.
pub const FORCE_TOLERANCES: [f64; 3] = [1.0, 0.3, 0.1];

/// One adaptive run against the reference.
#[derive(Debug, Clone)]
pub struct AdaptiveRow {
    /// `adaptive.force_tolerance` of the run, N.
    pub force_tolerance: f64,
    pub row: Row,
}

/// Runs the adaptive scheme on `scenario` with this force tolerance, compared with the
/// reference sampled at its communication points.
pub fn compare(
    scenario: &Scenario,
    fmus: &Fmus,
    force_tolerance: f64,
    reference: &ReferenceResults,
) -> Result<AdaptiveRow, Error> {
    let mut s = scenario.clone();
    s.adaptive.force_tolerance = force_tolerance;
    Ok(AdaptiveRow {
        force_tolerance,
        row: super::compare(&s, fmus, Scheme::Adaptive, s.macro_step, reference)?,
    })
}

/// The markdown table of the adaptive rows (the wall time in the same column as in
/// [`super::table`]); empty without rows.
pub fn table(scenario: &Scenario, rows: &[AdaptiveRow], reference: &ReferenceResults) -> String {
    if rows.is_empty() {
        return String::new();
    }
    let swing = range(reference, |s| s.base_angle);
    let force_range = range(reference, |s| s.rod_force);
    let a = scenario.adaptive;
    let mut out = format!(
        "## The adaptive scheme

`adaptive` (docs/adaptive.md) with min_step = {} s, max_step = {} s, tolerance = {} J,
relative_tolerance = {}, and each force tolerance below; compared with the reference sampled at
its own communication points. Columns: the force tolerance; the macro steps taken (count, and
their mean, smallest and largest); steps rolled back; the max |error| as above; the wall time;
the run's own estimate (the power bond's energy residual summed over the run, and the largest
rod.force residual of one step); the outcome.

| force tolerance | steps: mean (min–max) | rollbacks | base.angle (% of {:.1}° swing) | rod.force (% of {:.0} N range) | tip.deflection | wall time | estimate: energy residual, largest rod.force residual | outcome |
|---|---|---|---|---|---|---|---|---|
",
        a.min_step,
        a.max_step,
        a.tolerance,
        a.relative_tolerance,
        swing.to_degrees(),
        force_range
    );
    for AdaptiveRow {
        force_tolerance,
        row: r,
    } in rows
    {
        let s = r.stats;
        let mean = scenario.stop_time / s.steps.max(1) as f64;
        out.push_str(&format!(
            "| {force_tolerance} N | {}: {:.3} ms ({:.3}–{:.2} ms) | {} | {} | {:.2} s | {:.3e} J, {:.3} N | {} |\n",
            s.steps,
            mean * 1e3,
            s.min_step * 1e3,
            s.max_step * 1e3,
            s.rollbacks,
            errors(r, swing, force_range),
            s.wall_time,
            r.estimate.sum,
            r.estimate.force,
            outcome(r)
        ));
    }
    out
}
