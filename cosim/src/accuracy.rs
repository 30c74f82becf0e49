//! The coupling error: each scheme at several macro steps against the monolithic reference
//! (one Radau solver over arm and pneumatics), matched sample by sample in time. The reference
//! differs from a co-simulation only by the coupling, so this is the error the splitting costs.

pub mod adaptive;
pub mod timing;

use crate::reference::{run_reference, run_reference_at, ReferenceResults, ReferenceSample};
use crate::{run, Error, ErrorEstimate, Fmus, Results, Scenario, Scheme, Stats};
use physics::actuator::types::{Parameters as ActuatorParams, Value};
use physics::arm::types::Parameters;

/// Where `flexarm-cosim coupling-error` writes its page by default (relative to the
/// repository's root, where the build and test commands run).
pub const RESULTS_PAGE: &str = "docs/results/coupling-error.md";
/// Macro steps tabulated (s): 0.1 ms to 20 ms.
pub const MACRO_STEPS: [f64; 8] = [1e-4, 2e-4, 5e-4, 1e-3, 2e-3, 5e-3, 1e-2, 2e-2];
/// Relative tolerance of the reference. Tight enough that its samples do not depend on where
/// it is sampled: at 1e-6, sampled every 1 ms or at a variable step's communication points
/// instead of every 0.1 ms, it was 0.27-0.33° and 69 N off at the end-stop impacts (the
/// forced stops of the fine grid had hidden that its error control let the impacts through);
/// at 1e-8 every sampling agrees to 1e-5°, for 20 % more time on the fine grid (test
/// `the_reference_does_not_depend_on_where_it_is_sampled`). Looser than 1e-5 stalls the
/// Radau solver on the gas side.
pub const REFERENCE_TOLERANCE: f64 = 1e-8;
/// Output interval of the reference (s): divides every macro step, so every communication
/// point has a reference sample at the same time.
pub const REFERENCE_INTERVAL: f64 = 1e-4;
/// Two times closer than this fraction of the reference interval are one time.
const TIME_MATCH: f64 = 1e-6;
/// m to mm.
const MM: f64 = 1e3;

/// Max absolute deviation of one run from the reference over the samples it produced.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Deviation {
    /// `base.angle` (rad).
    pub base_angle: f64,
    /// `rod.force` (N).
    pub rod_force: f64,
    /// `tip.deflection` (m).
    pub tip_deflection: f64,
    /// Steps at which the actuator's friction force changes sign and changes back at the next
    /// one while the valve is closed (chatter at rest).
    pub chatter: usize,
}

/// One scheme at one macro step.
#[derive(Debug, Clone)]
pub struct Row {
    pub scheme: Scheme,
    /// s
    pub macro_step: f64,
    pub deviation: Deviation,
    /// The error that stopped the run and the time it got to, if it failed.
    pub failure: Option<(String, f64)>,
    /// Cost: steps, rollbacks, step sizes, wall time of the time loop.
    pub stats: Stats,
    /// The run's own error estimate.
    pub estimate: ErrorEstimate,
}

/// The reference run of a scenario: its schedule, stop time and actuator parameters
/// (`supply.pressure` and the needles' `effectiveArea`s only: the reference takes no other
/// overrides, so others are refused).
pub fn reference_for(scenario: &Scenario) -> Result<ReferenceResults, Error> {
    let (schedule, actuator) = reference_inputs(scenario)?;
    run_reference(
        &schedule,
        scenario.stop_time,
        REFERENCE_INTERVAL,
        actuator,
        Parameters::default(),
        REFERENCE_TOLERANCE,
    )
    .map_err(|e| Error::ReferenceRun(Box::new(e)))
}

/// [`reference_for`] sampled at `times` (after 0, increasing) instead of its grid.
pub fn reference_at(scenario: &Scenario, times: &[f64]) -> Result<ReferenceResults, Error> {
    let (schedule, actuator) = reference_inputs(scenario)?;
    run_reference_at(
        &schedule,
        times,
        actuator,
        Parameters::default(),
        REFERENCE_TOLERANCE,
    )
    .map_err(|e| Error::ReferenceRun(Box::new(e)))
}

/// A scenario's value for the actuator parameter `name` (an integer also where a real is
/// declared), `None` for a kind no parameter has.
fn value_of(p: &ActuatorParams, name: &str, value: &toml::Value) -> Option<Value> {
    Some(match value {
        toml::Value::Integer(i) if matches!(p.get(name), Some(Value::Real(_))) => {
            Value::Real(*i as f64)
        }
        toml::Value::Integer(i) => Value::Integer(i32::try_from(*i).ok()?),
        toml::Value::Float(x) => Value::Real(*x),
        toml::Value::Boolean(b) => Value::Boolean(*b),
        _ => return None,
    })
}

/// The valve schedule and actuator parameters of the reference for `scenario`.
fn reference_inputs(scenario: &Scenario) -> Result<(Vec<(f64, f64)>, ActuatorParams), Error> {
    let mut actuator = ActuatorParams::default();
    for (name, value) in &scenario.actuator.parameters {
        let parameter = |source: Error| Error::Parameter {
            fmu: "actuator".into(),
            name: name.clone(),
            source: Box::new(source),
        };
        let v = value_of(&actuator, name, value).ok_or_else(|| {
            parameter(Error::WrongType {
                kind: "parameter",
                value: value.clone(),
            })
        })?;
        actuator
            .set(name, v)
            .map_err(|e| parameter(Error::ReferenceActuator(e)))?;
    }
    // The arm's solver tolerance is numerics, not physics: the reference keeps its own.
    let physics = |name: &&String| name.as_str() != "solver.relativeTolerance";
    if let Some(name) = scenario.arm.parameters.keys().find(physics) {
        return Err(Error::Parameter {
            fmu: "arm".into(),
            name: name.clone(),
            source: Box::new(Error::ReferenceArm),
        });
    }
    let schedule = scenario
        .valve
        .schedule
        .iter()
        .map(|[t, c]| (*t, *c))
        .collect();
    Ok((schedule, actuator))
}

/// The reference sample at time `t`: its `index`-th when that one is at `t` (a reference
/// sampled at the run's own times), else the one on the reference's output grid.
fn sample_at(
    reference: &ReferenceResults,
    index: usize,
    t: f64,
) -> Result<&ReferenceSample, Error> {
    if let Some(s) = reference
        .samples
        .get(index)
        .filter(|s| (s.time - t).abs() <= 1e-12)
    {
        return Ok(s);
    }
    let k = (t / REFERENCE_INTERVAL).round() as usize;
    reference
        .samples
        .get(k)
        .filter(|s| (s.time - t).abs() <= TIME_MATCH * REFERENCE_INTERVAL)
        .ok_or(Error::NoReferenceSample {
            t,
            interval: REFERENCE_INTERVAL,
        })
}

/// Chatter count of `friction` over the samples where `valve` is 0.
fn chatter_at_rest(friction: &[f64], valve: &[f64]) -> usize {
    (0..friction.len().saturating_sub(2))
        .filter(|&k| valve[k..k + 3].iter().all(|&c| c == 0.0))
        .filter(|&k| friction[k] * friction[k + 1] < 0.0 && friction[k + 1] * friction[k + 2] < 0.0)
        .count()
}

/// Max deviations of a (possibly partial) run from the reference.
pub fn deviation(results: &Results, reference: &ReferenceResults) -> Result<Deviation, Error> {
    let time = results.require("time")?;
    let angle = results.require("arm.base.angle")?;
    let force = results.require("actuator.rod.force")?;
    let tip = results.require("arm.tip.deflection")?;
    let mut d = Deviation {
        base_angle: 0.0,
        rod_force: 0.0,
        tip_deflection: 0.0,
        chatter: chatter_at_rest(
            results.require("actuator.friction.force")?,
            results.require("valve.command")?,
        ),
    };
    for (k, &t) in time.iter().enumerate() {
        let s = sample_at(reference, k, t)?;
        d.base_angle = d.base_angle.max((angle[k] - s.base_angle).abs());
        d.rod_force = d.rod_force.max((force[k] - s.rod_force).abs());
        d.tip_deflection = d.tip_deflection.max((tip[k] - s.tip_deflection).abs());
    }
    Ok(d)
}

/// Max minus min of one quantity over the reference.
pub fn range(reference: &ReferenceResults, f: impl Fn(&ReferenceSample) -> f64) -> f64 {
    let (lo, hi) = reference
        .samples
        .iter()
        .map(f)
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
            (lo.min(v), hi.max(v))
        });
    hi - lo
}

/// Runs `scheme` at macro step `h` and compares it with the reference.
pub fn compare(
    scenario: &Scenario,
    fmus: &Fmus,
    scheme: Scheme,
    h: f64,
    reference: &ReferenceResults,
) -> Result<Row, Error> {
    let scenario = scenario.clone().with_macro_step(h)?;
    let results = run(&scenario, fmus, scheme);
    let time = results.require("time")?;
    let reached = time.last().copied().unwrap_or(0.0);
    let own;
    let matched = match time.iter().all(|&t| sample_at(reference, 0, t).is_ok()) {
        true => reference,
        false => {
            own = reference_at(&scenario, &time[1..])?;
            &own
        }
    };
    Ok(Row {
        scheme,
        macro_step: h,
        deviation: deviation(&results, matched)?,
        failure: results.error.map(|e| (crate::report(&e), reached)),
        stats: results.stats,
        estimate: results.estimate,
    })
}

/// The markdown table: one line per row, errors also relative to the reference's swing of
/// `base.angle` and range of `rod.force`.
pub fn table(rows: &[Row], reference: &ReferenceResults) -> String {
    let swing = range(reference, |s| s.base_angle);
    let force_range = range(reference, |s| s.rod_force);
    let mut out = format!(
        "| scheme | macro step | base.angle (% of {:.1}° swing) | rod.force (% of {:.0} N range) | tip.deflection | chatter at rest | wall time | outcome |\n|---|---|---|---|---|---|---|---|\n",
        swing.to_degrees(),
        force_range
    );
    for r in rows {
        out.push_str(&format!(
            "| {} | {} ms | {} | {} | {:.2} s | {} |\n",
            r.scheme.name(),
            r.macro_step * 1e3,
            errors(r, swing, force_range),
            chatter(r),
            r.stats.wall_time,
            outcome(r)
        ));
    }
    out
}

/// The cells of `base.angle`, `rod.force` and `tip.deflection` errors of a row.
fn errors(r: &Row, swing: f64, force_range: f64) -> String {
    let d = r.deviation;
    match &r.failure {
        // The deviations of a diverged run up to its failure say nothing more.
        Some(_) => "— | — | —".to_string(),
        None => format!(
            "{:.3}° ({:.2} %) | {:.1} N ({:.2} %) | {:.2} mm",
            d.base_angle.to_degrees(),
            100.0 * d.base_angle / swing,
            d.rod_force,
            100.0 * d.rod_force / force_range,
            d.tip_deflection * MM,
        ),
    }
}

fn chatter(r: &Row) -> String {
    match r.failure {
        Some(_) => "—".into(),
        None => r.deviation.chatter.to_string(),
    }
}

/// The outcome cell of a row.
fn outcome(r: &Row) -> String {
    let text = match &r.failure {
        Some((message, t)) => format!("failed at t = {t:.3} s: {message}"),
        None if r.stats.forced > 0 => {
            format!("ok, {} steps accepted above tolerance", r.stats.forced)
        }
        None => "ok".to_string(),
    };
    text.replace('|', "\\|")
}

/// Every row of the page: each of `schemes` (but the adaptive one) at each of `steps`, then the
/// adaptive scheme at each of [`adaptive::FORCE_TOLERANCES`] when `schemes` holds it.
pub fn all_rows(
    scenario: &Scenario,
    fmus: &Fmus,
    steps: &[f64],
    schemes: &[Scheme],
    reference: &ReferenceResults,
    report: &mut dyn FnMut(&Row),
) -> Result<(Vec<Row>, Vec<adaptive::AdaptiveRow>), Error> {
    let mut rows = Vec::new();
    for &h in steps {
        for &scheme in schemes.iter().filter(|&&s| s != Scheme::Adaptive) {
            rows.push(compare(scenario, fmus, scheme, h, reference)?);
            report(rows.last().expect("pushed"));
        }
    }
    let mut adaptive_rows = Vec::new();
    if schemes.contains(&Scheme::Adaptive) {
        for force in adaptive::FORCE_TOLERANCES {
            adaptive_rows.push(adaptive::compare(scenario, fmus, force, reference)?);
            report(&adaptive_rows.last().expect("pushed").row);
        }
    }
    Ok((rows, adaptive_rows))
}

/// The page of [`RESULTS_PAGE`]: what was run, what the columns mean, the [`table`], the
/// adaptive scheme's [`adaptive::table`] and the [`timing::table`] of `floor`.
pub fn page(
    scenario: &Scenario,
    rows: &[Row],
    adaptive_rows: &[adaptive::AdaptiveRow],
    floor: &[timing::Shift],
    reference: &ReferenceResults,
) -> String {
    format!(
        "# Coupling error against the monolithic reference

Written by `flexarm-cosim coupling-error` (`cosim/src/accuracy.rs`); do not edit by hand. The test
`the_committed_coupling_error_page_is_current` (`cosim/tests/coupling_error.rs`) computes it again
and fails when any column but the wall time differs.

Scenario: {} ({} s).

Every scheme at each macro step runs through the two FMUs and is compared at every
communication point with the monolithic reference (`cosim::reference`: one Radau IIA solver over
arm and pneumatics, relative tolerance {REFERENCE_TOLERANCE:e}, sampled every {} ms; same schedule,
supply pressure and default arm). Columns: the max |error| of `base.angle` (and in % of its swing
in the reference), of `rod.force` (and in % of its range), of `tip.deflection`; *chatter at
rest*: steps with the valve closed at which the actuator's friction force changes sign and
changes back at the next step; the wall time of the co-simulation's time loop on the machine
that wrote this page; the outcome. A failed run shows no errors (it diverged before failing).

{}
{}
{}",
        scenario.description,
        scenario.stop_time,
        REFERENCE_INTERVAL * 1e3,
        table(rows, reference),
        adaptive::table(scenario, adaptive_rows, reference),
        timing::table(floor, reference)
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A scenario's actuator parameter lands in the field its declared name gives, an integer
    /// also where a real is declared; a name that is none is refused.
    #[test]
    fn scenario_parameters_are_set_by_their_declared_names() {
        let mut p = ActuatorParams::default();
        for (name, value) in [
            ("supply.pressure", toml::Value::Integer(500_000)),
            ("friction.Kv", toml::Value::Float(120.0)),
        ] {
            let v = value_of(&p, name, &value).unwrap();
            p.set(name, v).unwrap();
        }
        assert_eq!((p.supply.pressure, p.friction.kv), (5e5, 120.0));
        assert!(value_of(&p, "gas.R", &toml::Value::String("air".into())).is_none());
        assert!(p.set("supply.presure", Value::Real(1.0)).is_err());
    }
}
