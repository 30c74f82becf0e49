//! A scenario file (TOML): valve schedule, stop time, macro step, coupling scheme, parameter
//! overrides per FMU, output file names. `scenarios/paper.toml` is the paper's experiment.

use crate::error::{Error, Result};
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;
use std::str::FromStr;

/// The paper's experiment (section III), built into the CLI as its default.
pub const PAPER: &str = include_str!("../../scenarios/paper.toml");

/// Which of the contract's optional ports a fixed-step scheme connects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Connected {
    /// The arm's `piston.effectiveMass` and `piston.freeAcceleration` to the actuator (else 0).
    pub admittance: bool,
    /// The actuator's `forceLaw.*` to the arm (else the arm's stay 0: rod.force held).
    pub law: bool,
}

impl Connected {
    /// None of the optional ports: the contract's rod.force and piston.position, velocity.
    pub const NONE: Connected = Connected::new(false, false);
    /// The admittance ports.
    pub const ADMITTANCE: Connected = Connected::new(true, false);
    /// The force law's ports.
    pub const LAW: Connected = Connected::new(false, true);
    /// Both.
    pub const BOTH: Connected = Connected::new(true, true);

    const fn new(admittance: bool, law: bool) -> Self {
        Connected { admittance, law }
    }

    /// The suffix of the scheme's name: `-admittance`, `-law`, both or none.
    fn suffix(self) -> &'static str {
        match (self.admittance, self.law) {
            (false, false) => "",
            (true, false) => "-admittance",
            (false, true) => "-law",
            (true, true) => "-admittance-law",
        }
    }

    const ALL: [Connected; 4] = [
        Connected::NONE,
        Connected::ADMITTANCE,
        Connected::LAW,
        Connected::BOTH,
    ];
}

/// How the two FMUs exchange values each macro step.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Scheme {
    /// Actuator first with the arm's outputs at t, then the arm with the new rod.force.
    GaussSeidel(Connected),
    /// The arm first with rod.force at t, then the actuator with the arm's outputs at t + h.
    ArmFirst(Connected),
    /// Both from the values at t.
    Jacobi(Connected),
    /// Jacobi with admittance, the arm given rod.force at its mean over the step as its first
    /// derivative extrapolates it (`fmi2GetRealOutputDerivatives`): F + h/2 dF/dt.
    JacobiExtrapolated,
    /// Jacobi with admittance, the inputs interpolated over the step from the outputs' first
    /// derivatives (`fmi2SetRealInputDerivatives`): rod.force linear from F with dF/dt, the
    /// piston at constant acceleration dv/dt from piston.position and piston.velocity.
    JacobiInterpolated,
    /// Gauss-Seidel with admittance at variable macro steps (bounds and tolerance in
    /// `Scenario::adaptive`): rod.force linear over each step, the piston's path from its
    /// acceleration, the step chosen from the power bond's energy residual, rolled back when it
    /// fails, ending on every end-stop contact and valve change.
    Adaptive,
}

impl Scheme {
    /// Every scheme, in the order of the coupling-error table (docs/results/coupling-error.md).
    pub fn all() -> Vec<Scheme> {
        let fixed = [Scheme::GaussSeidel, Scheme::ArmFirst, Scheme::Jacobi];
        let mut all: Vec<Scheme> = fixed.iter().flat_map(|f| Connected::ALL.map(f)).collect();
        all.extend([
            Scheme::JacobiExtrapolated,
            Scheme::JacobiInterpolated,
            Scheme::Adaptive,
        ]);
        all
    }

    /// The optional ports the scheme connects.
    pub fn connected(self) -> Connected {
        match self {
            Scheme::GaussSeidel(c) | Scheme::ArmFirst(c) | Scheme::Jacobi(c) => c,
            Scheme::JacobiExtrapolated | Scheme::JacobiInterpolated | Scheme::Adaptive => {
                Connected::ADMITTANCE
            }
        }
    }

    /// Whether the actuator is given the arm's admittance.
    pub fn admittance(self) -> bool {
        self.connected().admittance
    }

    /// The name used in files and on the command line.
    pub fn name(self) -> String {
        match self {
            Scheme::GaussSeidel(c) => format!("gauss-seidel{}", c.suffix()),
            Scheme::ArmFirst(c) => format!("gauss-seidel-arm-first{}", c.suffix()),
            Scheme::Jacobi(c) => format!("jacobi{}", c.suffix()),
            Scheme::JacobiExtrapolated => "jacobi-extrapolated-admittance".into(),
            Scheme::JacobiInterpolated => "jacobi-interpolated-admittance".into(),
            Scheme::Adaptive => "adaptive".into(),
        }
    }
}

impl FromStr for Scheme {
    type Err = Error;
    fn from_str(s: &str) -> Result<Self> {
        Scheme::all()
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| Error::UnknownScheme {
                name: s.to_string(),
                known: Scheme::all().iter().map(|k| k.name()).collect(),
            })
    }
}

impl<'de> Deserialize<'de> for Scheme {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        String::deserialize(d)?
            .parse()
            .map_err(serde::de::Error::custom)
    }
}

/// Step-size control of the adaptive scheme.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, rename_all = "snake_case")]
pub struct Adaptive {
    /// Smallest macro step, s: a step this short is accepted whatever its error (and counted).
    pub min_step: f64,
    /// Largest macro step, s.
    pub max_step: f64,
    /// Energy residual of the power bond allowed per step, J (absolute part).
    pub tolerance: f64,
    /// ... plus this fraction of the energy that crossed the bond in the step.
    #[serde(default)]
    pub relative_tolerance: f64,
    /// The change of the actuator's rod.force at the step's end allowed when it is stepped
    /// again along the path the arm's piston took, N.
    pub force_tolerance: f64,
}

impl Default for Adaptive {
    fn default() -> Self {
        Adaptive {
            min_step: 1e-5,
            max_step: 0.1,
            tolerance: 1e-4,
            relative_tolerance: 1e-2,
            force_tolerance: 1.0,
        }
    }
}

/// The valve command over time.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Valve {
    /// `[time s, command]` steps, piecewise constant from each time on; 0 before the first.
    pub schedule: Vec<[f64; 2]>,
}

impl Valve {
    /// The command in force at `t` (a step at `t` counts within a millionth of `h`).
    pub fn command(&self, t: f64, h: f64) -> f64 {
        let t = t + 1e-6 * h;
        self.schedule
            .iter()
            .take_while(|[ti, _]| *ti <= t)
            .last()
            .map_or(0.0, |[_, c]| *c)
    }

    /// The first schedule entry out of order or out of range, if any.
    fn refused(&self) -> Option<Error> {
        let mut last = f64::NEG_INFINITY;
        for (entry, &[time, command]) in self.schedule.iter().enumerate() {
            if !(time.is_finite() && time >= 0.0 && time > last) {
                return Some(Error::ScheduleTime { entry, time });
            }
            if !(-1.0..=1.0).contains(&command) {
                return Some(Error::ScheduleCommand { entry, command });
            }
            last = time;
        }
        None
    }
}

/// Settings of one FMU.
#[derive(Debug, Clone, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FmuSettings {
    /// Start values set after instantiation: float for Real, integer for Integer or
    /// Enumeration, string for an Enumeration item, boolean for Boolean.
    #[serde(default)]
    pub parameters: BTreeMap<String, toml::Value>,
}

/// Output file names, relative to the output folder.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Output {
    pub csv: String,
    /// The PNGs are `<plots>_<figure>.png`.
    pub plots: String,
}

impl Default for Output {
    fn default() -> Self {
        Output {
            csv: "flexarm.csv".into(),
            plots: "flexarm".into(),
        }
    }
}

/// One experiment.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    #[serde(default)]
    pub description: String,
    /// s
    pub stop_time: f64,
    /// Communication step, s.
    pub macro_step: f64,
    pub scheme: Scheme,
    #[serde(default)]
    pub adaptive: Adaptive,
    pub valve: Valve,
    #[serde(default)]
    pub actuator: FmuSettings,
    #[serde(default)]
    pub arm: FmuSettings,
    #[serde(default)]
    pub output: Output,
}

impl Scenario {
    /// Parses and validates TOML text; `origin` names it in errors.
    pub fn parse(text: &str, origin: &str) -> Result<Self> {
        let s: Scenario = toml::from_str(text).map_err(|source| Error::ParseScenario {
            origin: origin.to_string(),
            source,
        })?;
        s.validate(|| origin.to_string())?;
        Ok(s)
    }

    /// Reads and parses a scenario file.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path).map_err(|source| Error::Read {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, &path.display().to_string())
    }

    /// The paper's experiment.
    pub fn paper() -> Self {
        Self::parse(PAPER, "scenarios/paper.toml").expect("the shipped scenario is valid")
    }

    /// The same scenario with another macro step (validated).
    pub fn with_macro_step(mut self, h: f64) -> Result<Self> {
        self.macro_step = h;
        self.validate(|| format!("macro step {h}"))?;
        Ok(self)
    }

    /// The same scenario with another stop time (validated).
    pub fn with_stop_time(mut self, t: f64) -> Result<Self> {
        self.stop_time = t;
        self.validate(|| format!("stop time {t}"))?;
        Ok(self)
    }

    /// Number of macro steps to reach `stop_time`.
    pub fn steps(&self) -> usize {
        (self.stop_time / self.macro_step - 1e-9).ceil() as usize
    }

    /// Checks the settings; `context` names what was read or changed in the error.
    fn validate(&self, context: impl FnOnce() -> String) -> Result<()> {
        self.settings_refused().map_or(Ok(()), |refused| {
            Err(Error::Scenario {
                context: context(),
                source: Box::new(refused),
            })
        })
    }

    /// The first setting that does not hold, if any.
    fn settings_refused(&self) -> Option<Error> {
        let positive = [
            ("stop_time", self.stop_time),
            ("macro_step", self.macro_step),
            ("adaptive.min_step", self.adaptive.min_step),
            ("adaptive.tolerance", self.adaptive.tolerance),
            ("adaptive.force_tolerance", self.adaptive.force_tolerance),
        ];
        if let Some(&(setting, value)) = positive.iter().find(|(_, v)| !(v.is_finite() && *v > 0.0))
        {
            return Some(Error::NotPositive { setting, value });
        }
        if self.macro_step > self.stop_time {
            return Some(Error::StepExceedsStop {
                macro_step: self.macro_step,
                stop_time: self.stop_time,
            });
        }
        let adaptive = &self.adaptive;
        if !(adaptive.relative_tolerance.is_finite() && adaptive.relative_tolerance >= 0.0) {
            return Some(Error::RelativeTolerance);
        }
        if !(adaptive.max_step.is_finite() && adaptive.max_step >= adaptive.min_step) {
            return Some(Error::MaxStep {
                max: adaptive.max_step,
                min: adaptive.min_step,
            });
        }
        self.valve.refused()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_paper_scenario_extends_rests_retracts_rests() {
        let s = Scenario::paper();
        let h = s.macro_step;
        let commands: Vec<f64> = s.valve.schedule.iter().map(|[_, c]| *c).collect();
        assert_eq!(commands, [1.0, 0.0, -1.0, 0.0]);
        assert_eq!(s.valve.command(0.0, h), 1.0);
        let [t_rest, _] = s.valve.schedule[1];
        assert_eq!(s.valve.command(t_rest - h, h), 1.0);
        assert_eq!(s.valve.command(t_rest, h), 0.0);
        assert_eq!(s.steps() as f64 * h, s.stop_time);
    }

    #[test]
    fn a_shorter_stop_time_takes_fewer_steps_and_a_bad_one_is_named() {
        let s = Scenario::paper().with_stop_time(2.0).unwrap();
        assert_eq!(s.steps() as f64 * s.macro_step, 2.0);
        let e = crate::report(&Scenario::paper().with_stop_time(1e-4).unwrap_err());
        assert!(e.contains("stop time") && e.contains("exceeds"), "{e}");
    }

    #[test]
    fn bad_settings_are_named() {
        let bad = PAPER.replace("macro_step = 0.001", "macro_step = -1.0");
        let refused =
            |text: &str, origin| crate::report(&Scenario::parse(text, origin).unwrap_err());
        let e = refused(&bad, "x.toml");
        assert!(e.contains("x.toml") && e.contains("macro_step"), "{e}");
        let bad = PAPER.replace("[1.5, 0.0]", "[1.5, 2.0]");
        assert!(refused(&bad, "x").contains("outside -1..1"));
        let bad = PAPER.replace("\"gauss-seidel-admittance\"", "\"newton\"");
        assert!(refused(&bad, "x").contains("unknown coupling scheme"));
    }
}
