//! The reference cases of this project's FMUs ([`packaging::references`]): a short one named after
//! each FMU (for a model this file does not know, 1 s of 10 ms steps with every input at its
//! start value), and for the contract's two also `paper`, the paper's experiment, whose inputs
//! are what the other FMU gave in the coupled run of `scenarios/paper.toml`.

use cosim::{Results, Scenario};
use packaging::references::Case;
use packaging::Error;
use std::f64::consts::TAU;
use std::path::Path;

/// The coupled run is sampled at every `PAPER_SAMPLE`-th communication point (5 ms).
const PAPER_SAMPLE: usize = 5;

/// The paper's experiment, run by the master on the two packaged FMUs.
pub fn paper_run(actuator: &Path, arm: &Path) -> Result<(Scenario, Results), Error> {
    let scenario = Scenario::paper();
    let fmus = cosim::Fmus::open(actuator, arm).map_err(|e| Error::PaperRun(Box::new(e)))?;
    let mut results = cosim::run(&scenario, &fmus, scenario.scheme);
    match results.error.take() {
        Some(e) => Err(Error::PaperRun(Box::new(e))),
        None => Ok((scenario, results)),
    }
}

/// The cases of the model `name`, whose inputs are `declared` (name, start value);
/// `static_force` is the arm's rod.staticForce.
pub fn of(
    name: &str,
    declared: &[(String, f64)],
    paper: &(Scenario, Results),
    static_force: f64,
) -> Result<Vec<Case>, Error> {
    let start = |input: &str| {
        let declared = declared.iter().find(|(n, _)| n == input);
        declared.map_or(0.0, |(_, start)| *start)
    };
    let (x0, h) = (start("piston.position"), 1e-3);
    // The piston swinging 20 mm about its start at 1 Hz.
    let position = |t: f64| x0 + 0.02 * (TAU * t).sin();
    let velocity = |t: f64| 0.02 * TAU * (TAU * t).cos();
    let own = match name {
        "PneumaticActuator" => Case::of(
            name,
            "The valve opened fully at 0.1 s, the piston held at its start",
            h,
            1000,
            &[("valve.command", &|t| if t >= 0.1 { 1.0 } else { 0.0 })],
        ),
        "FlexibleArm" => Case::of(
            name,
            "The rod force swinging 5 N about the static force at 1 Hz",
            h,
            2000,
            &[("rod.force", &|t| static_force + 5.0 * (TAU * t).sin())],
        ),
        "ValveSchedule" => Case::of(name, "The default schedule", 0.01, 1000, &[]),
        "SpringDamperActuator" => Case::of(
            name,
            "The piston swinging 20 mm about its start at 1 Hz",
            h,
            1000,
            &[
                ("piston.position", &position),
                ("piston.velocity", &velocity),
            ],
        ),
        "PneumaticSpring" => Case::of(
            name,
            "The piston swinging 20 mm about its start at 1 Hz",
            0.01,
            200,
            &[("piston.position", &position)],
        ),
        _ => Case::of(name, "Every input at its start value", 0.01, 100, &[]),
    };
    let mut cases = vec![own];
    let (actuator, arm) = cosim::coupling::connected_inputs(paper.0.scheme.connected());
    let coupled = match name {
        "PneumaticActuator" => Some(("arm", actuator)),
        "FlexibleArm" => Some(("actuator", arm)),
        _ => None,
    };
    if let Some((other, inputs)) = coupled {
        cases.push(paper_case(name, other, &inputs, paper)?);
    }
    Ok(cases)
}

/// `paper` for `name`: each of the `inputs` the master connected, from the coupled run's column
/// of the `other` FMU's output (`valve.command`: the master's own column), sampled at 5 ms.
fn paper_case(
    name: &str,
    other: &str,
    inputs: &[&str],
    (scenario, results): &(Scenario, Results),
) -> Result<Case, Error> {
    let h = scenario.macro_step * PAPER_SAMPLE as f64;
    let steps = scenario.steps() / PAPER_SAMPLE;
    let sampled = |column: &str| -> Result<Vec<f64>, Error> {
        let values = results
            .require(column)
            .map_err(|source| Error::PaperColumn {
                column: column.into(),
                source: Box::new(source),
            })?;
        let picked: Vec<f64> = values
            .iter()
            .step_by(PAPER_SAMPLE)
            .take(steps + 1)
            .copied()
            .collect();
        match picked.len() == steps + 1 {
            true => Ok(picked),
            false => Err(Error::PaperRows {
                column: column.into(),
                rows: values.len(),
            }),
        }
    };
    let times = sampled("time")?;
    if let Some(k) = (0..=steps).find(|&k| (times[k] - k as f64 * h).abs() > 1e-9) {
        return Err(Error::PaperTime {
            row: k * PAPER_SAMPLE,
            time: times[k],
            expected: k as f64 * h,
        });
    }
    let columns = inputs.iter().map(|input| {
        let column = match *input {
            "valve.command" => input.to_string(),
            _ => format!("{other}.{input}"),
        };
        Ok((input.to_string(), sampled(&column)?))
    });
    Ok(Case {
        name: "paper".into(),
        description: format!(
            "{} ({name} alone, {h} s steps, on what the other FMU gave it in the coupled run)",
            scenario.description
        ),
        step: h,
        steps,
        inputs: columns.collect::<Result<_, Error>>()?,
    })
}
