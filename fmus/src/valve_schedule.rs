//! The ValveSchedule FMU: a signal source for the actuator's `valve.command`, a piecewise-constant
//! schedule given as parameters. With it a system file is closed (every connection joins two
//! components), so an importer runs the paper's experiment (section III: extend, rest, retract,
//! rest) from the file alone.
//!
//! The output at a communication point t is the command in force at t: `schedule.command[k]` for
//! the last k with `schedule.time[k]` ≤ t, 0 before the first. A switch inside a step
//! [t, t + h) therefore shows at t + h, the first point at which it holds; a master that passes
//! this output on with the other outputs of t (Jacobi) gives the actuator command(t) over
//! [t, t + h], as the project's master does.

use fmi_export::{Context, Model, ModelError, ModelInfo, StepError, Values};
use interface::{parameters, types, write_outputs};
use serde::{Deserialize, Serialize};

/// Variable table, value references and GUID, generated from `modelDescription/ValveSchedule.toml`,
/// with its types and their conversion.
pub mod interface {
    /// The model's parameters and output, generated from its declaration.
    pub mod types {
        include!(concat!(env!("OUT_DIR"), "/types_ValveSchedule.rs"));
    }
    include!(concat!(env!("OUT_DIR"), "/ValveSchedule.rs"));
    include!(concat!(env!("OUT_DIR"), "/ValveSchedule.convert.rs"));
}

pub fn info() -> &'static ModelInfo {
    &interface::INFO
}

/// A schedule time within this fraction of the step after t + h counts as reached at t + h.
const TIME_SLACK: f64 = 1e-6;

/// The schedule: (time, command) entries, times strictly increasing.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ValveSchedule {
    entries: Vec<(f64, f64)>,
}

impl ValveSchedule {
    /// The first `schedule.count` entries, checked.
    fn new(values: &Values) -> Result<Self, ModelError> {
        let schedule = parameters(values).schedule;
        let (count, capacity) = (schedule.count, schedule.time.len());
        if !(1..=capacity as i32).contains(&count) {
            return Err(format!(
                "{} = {count} must be 1 ... {capacity}",
                types::name::SCHEDULE_COUNT
            )
            .into());
        }
        let entries: Vec<(f64, f64)> = schedule
            .time
            .into_iter()
            .zip(schedule.command)
            .take(count as usize)
            .collect();
        let mut last = f64::NEG_INFINITY;
        for (k, &(t, c)) in entries.iter().enumerate() {
            if !(t.is_finite() && t >= 0.0 && t > last) {
                return Err(format!(
                    "{}[{}] = {t} must be finite, >= 0 and after the entry before",
                    types::name::SCHEDULE_TIME,
                    k + 1
                )
                .into());
            }
            if !(-1.0..=1.0).contains(&c) {
                return Err(format!(
                    "{}[{}] = {c} is outside -1 ... 1",
                    types::name::SCHEDULE_COMMAND,
                    k + 1
                )
                .into());
            }
            last = t;
        }
        Ok(ValveSchedule { entries })
    }

    /// The command in force at `t`; a switch up to `slack` after `t` counts as reached.
    pub fn command(&self, t: f64, slack: f64) -> f64 {
        self.entries
            .iter()
            .take_while(|(ti, _)| *ti <= t + slack)
            .last()
            .map_or(0.0, |&(_, c)| c)
    }

    /// The output: the command in force at `t` (see [`Self::command`]).
    fn write(&self, values: &mut Values, t: f64, slack: f64) {
        let valve = types::outputs::Valve {
            command: self.command(t, slack),
        };
        write_outputs(values, &types::Outputs { valve });
    }
}

impl Model for ValveSchedule {
    fn info() -> &'static ModelInfo {
        info()
    }

    /// The start time is the schedule's origin: the output is the command at t = 0.
    fn initialize(values: &mut Values, _ctx: &Context) -> Result<Self, ModelError> {
        let model = ValveSchedule::new(values)?;
        model.write(values, 0.0, 0.0);
        Ok(model)
    }

    fn update_outputs(&mut self, _values: &mut Values, _ctx: &Context) -> Result<(), ModelError> {
        Ok(())
    }

    fn do_step(
        &mut self,
        values: &mut Values,
        t: f64,
        h: f64,
        _ctx: &Context,
    ) -> Result<(), StepError> {
        self.write(values, t + h, TIME_SLACK * h);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use interface::vr;

    fn defaults() -> (Values, ValveSchedule) {
        let mut values = Values::from_starts(info());
        let model = ValveSchedule::initialize(&mut values, &Context::detached(0.0)).unwrap();
        (values, model)
    }

    /// The declared defaults are the paper scenario of scenarios/paper.toml.
    #[test]
    fn the_defaults_are_the_paper_scenario() {
        let text = include_str!("../../scenarios/paper.toml");
        let scenario: toml::Table = toml::from_str(text).unwrap();
        let want: Vec<(f64, f64)> = scenario["valve"]["schedule"]
            .as_array()
            .unwrap()
            .iter()
            .map(|e| (e[0].as_float().unwrap(), e[1].as_float().unwrap()))
            .collect();
        assert_eq!(defaults().1.entries, want);
    }

    /// Stepping at 1 ms, the output after each step is the command in force at its end, found
    /// independently by counting the schedule times passed on an exact (integer) clock.
    #[test]
    fn each_communication_point_holds_the_command_in_force_there() {
        let (mut values, mut model) = defaults();
        assert_eq!(values.get(vr::VALVE_COMMAND), 1.0);
        let (h, mut t) = (1e-3, 0.0);
        for k in 1..=6000 {
            model
                .do_step(&mut values, t, h, &Context::detached(t))
                .unwrap();
            t += h; // accumulates round-off, as a master's clock does
            let passed = [1500, 3000, 4500].iter().filter(|&&s| k >= s).count();
            let want = [1.0, 0.0, -1.0, 0.0][passed];
            assert_eq!(values.get(vr::VALVE_COMMAND), want, "after step {k}");
        }
    }

    /// A switch inside a step shows at the step's end, and not before.
    #[test]
    fn a_switch_inside_a_step_shows_at_its_end() {
        let (mut values, mut model) = defaults();
        model
            .do_step(&mut values, 1.2, 0.25, &Context::detached(1.2))
            .unwrap();
        assert_eq!(values.get(vr::VALVE_COMMAND), 1.0);
        model
            .do_step(&mut values, 1.45, 0.1, &Context::detached(1.45))
            .unwrap();
        assert_eq!(values.get(vr::VALVE_COMMAND), 0.0);
    }

    #[test]
    fn a_bad_schedule_is_refused_naming_the_entry() {
        for (r, value, name) in [
            (vr::SCHEDULE_TIME[2], 1.0, "schedule.time[3]"),
            (vr::SCHEDULE_COMMAND[1], 1.5, "schedule.command[2]"),
            (vr::SCHEDULE_COUNT, 9.0, "schedule.count"),
        ] {
            let mut values = Values::from_starts(info());
            values.set(r, value);
            let e = ValveSchedule::initialize(&mut values, &Context::detached(0.0)).unwrap_err();
            assert!(e.to_string().contains(name), "{e}");
        }
    }

    #[test]
    fn before_the_first_entry_the_command_is_zero() {
        let mut values = Values::from_starts(info());
        values.set(vr::SCHEDULE_TIME[0], 0.5);
        let model = ValveSchedule::initialize(&mut values, &Context::detached(0.0)).unwrap();
        assert_eq!(values.get(vr::VALVE_COMMAND), 0.0);
        assert_eq!(model.command(0.5, 0.0), 1.0);
    }
}
