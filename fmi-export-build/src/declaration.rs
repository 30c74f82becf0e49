//! The declaration of one model (`<Model>.toml`), checked and expanded into scalar variables.

use crate::error::Error;
use crate::icon::IconSpec;
use crate::units::{UnitSpec, Units};
use serde::Deserialize;

/// A model's declaration, as written in `<Model>.toml` (the field names in camelCase there).
#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct Spec {
    /// `modelName`, also the modelIdentifier: the name of the model's shared library.
    pub model_name: String,
    /// What the model is, for the modelDescription.
    pub description: String,
    /// Whether the model answers `Model::partial_derivative`.
    pub provides_directional_derivative: bool,
    /// Inputs the model reads when it builds its start state in Initialization Mode (the
    /// actuator's initial pressures hold its force at `piston.position`): every initial unknown
    /// depends on them, on every parameter, and an output also on its `dependsOn`.
    pub initial_inputs: Vec<String>,
    /// Highest order `fmi2GetRealOutputDerivatives` answers (0: none).
    #[serde(default)]
    pub max_output_derivative_order: u32,
    /// `canInterpolateInputs`: `fmi2SetRealInputDerivatives` is accepted.
    #[serde(default)]
    pub can_interpolate_inputs: bool,
    /// `[defaultExperiment]`.
    pub default_experiment: Experiment,
    /// `generationTool` of the modelDescription; default: this crate and its version.
    #[serde(default)]
    pub generation_tool: Option<String>,
    /// The `[[variable]]` entries, in value-reference order.
    #[serde(rename = "variable")]
    pub variables: Vec<VarSpec>,
    /// The `[[terminal]]` entries: groups of variables that connect together.
    #[serde(default, rename = "terminal")]
    pub terminals: Vec<TerminalSpec>,
    /// `[icon]`: the shapes of the model's icon.
    #[serde(default)]
    pub icon: Option<IconSpec>,
    /// The `[[unit]]` entries: the model's own units, beside those built in (a unit declared
    /// here under a built-in name replaces the built-in one for this model).
    #[serde(default, rename = "unit")]
    pub units: Vec<UnitSpec>,
}

impl Spec {
    /// The `generationTool` written into the modelDescription.
    pub fn generation_tool(&self) -> &str {
        self.generation_tool
            .as_deref()
            .unwrap_or(concat!("fmi-export-build ", env!("CARGO_PKG_VERSION")))
    }
}

/// The modelDescription's DefaultExperiment.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct Experiment {
    /// `startTime` (s).
    pub start_time: f64,
    /// `stopTime` (s).
    pub stop_time: f64,
    /// `stepSize` (s): the communication step the model is meant for.
    pub step_size: f64,
}

/// One `[[terminal]]` of the declaration.
#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct TerminalSpec {
    /// The terminal's name, which variables give as their `terminal`.
    pub name: String,
    /// What the terminal is.
    pub description: String,
    /// `terminalKind`: what it connects to (vendor kinds start with `_`).
    pub terminal_kind: Option<String>,
    /// `matchingRule` (default `bus`: members match by name, a partner may lack some).
    pub matching_rule: Option<String>,
}

/// One `[[variable]]` of the declaration (an array when it has a `size`).
#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct VarSpec {
    /// The structured name (`arm.length`; an array's elements add `[i]`).
    pub name: String,
    /// `parameter`, `calculatedParameter`, `input`, `output` or `local`.
    pub causality: String,
    /// Default: `fixed` for parameters, `continuous` for Reals, else `discrete`.
    pub variability: Option<String>,
    /// `Real` (default), `Integer`, `Boolean` or `Enumeration`.
    #[serde(rename = "type")]
    pub ty: Option<String>,
    /// The unit (required for a Real): one built in (`src/units.toml`) or of the model's own
    /// `[[unit]]`s.
    pub unit: Option<String>,
    /// The unit a tool shows by default, one of the unit's display units (`bar`, `mm`, `deg`, …).
    pub display_unit: Option<String>,
    /// The start value (an array for a sized variable, an item name for an enumeration):
    /// required for parameters and inputs, refused for the others.
    pub start: Option<toml::Value>,
    /// The smallest value the model accepts.
    pub min: Option<f64>,
    /// The largest value the model accepts.
    pub max: Option<f64>,
    /// What the variable is, for the modelDescription and the documentation.
    pub description: String,
    /// Expands `name` into `name[1]` … `name[size]`.
    pub size: Option<usize>,
    /// Inputs this output depends on directly (ModelStructure/Outputs); empty: none.
    #[serde(default)]
    pub depends_on: Vec<String>,
    /// Enumeration type name and items.
    pub declared_type: Option<String>,
    /// The enumeration's items, `[name, meaning]`, valued 1, 2, … in order.
    #[serde(default)]
    pub items: Vec<[String; 2]>,
    /// Where the default comes from (documentation only).
    pub source: Option<String>,
    /// The `[[terminal]]` this variable is a member of.
    pub terminal: Option<String>,
}

/// One scalar variable after expansion of arrays; its value reference is its index.
pub(crate) struct Var {
    pub name: String,
    pub ident: String,
    pub vr: u32,
    pub ty: String,
    pub causality: String,
    pub variability: String,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub start: Option<f64>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: String,
    pub source: Option<String>,
    pub depends_on: Vec<String>,
    pub declared_type: Option<String>,
    pub items: Vec<[String; 2]>,
}

pub(crate) const CAUSALITIES: [&str; 5] = [
    "parameter",
    "calculatedParameter",
    "input",
    "output",
    "local",
];
const TYPES: [&str; 4] = ["Real", "Integer", "Boolean", "Enumeration"];

/// The declaration's variables, each array expanded into its scalars, checked (with `units`, the
/// units the declaration may use).
pub(crate) fn expand(spec: &Spec, units: &Units) -> Result<Vec<Var>, Error> {
    let mut vars = Vec::new();
    for v in &spec.variables {
        check_spec(v, units)?;
        let names: Vec<String> = match v.size {
            None => vec![v.name.clone()],
            Some(n) => (1..=n).map(|i| format!("{}[{i}]", v.name)).collect(),
        };
        for (i, name) in names.iter().enumerate() {
            let ty = v.ty.clone().unwrap_or_else(|| "Real".into());
            let start = start_value(v, i, &ty)?;
            vars.push(Var {
                name: name.clone(),
                ident: ident(name),
                vr: vars.len() as u32,
                variability: v
                    .variability
                    .clone()
                    .unwrap_or_else(|| default_variability(&v.causality, &ty)),
                ty,
                causality: v.causality.clone(),
                unit: v.unit.clone(),
                display_unit: v.display_unit.clone(),
                start,
                min: v.min,
                max: v.max,
                description: v.description.clone(),
                source: v.source.clone(),
                depends_on: v.depends_on.clone(),
                declared_type: v.declared_type.clone(),
                items: v.items.clone(),
            });
        }
    }
    let is_input = |d: &String| vars.iter().any(|w| &w.name == d && w.causality == "input");
    for v in &vars {
        if let Some(d) = v.depends_on.iter().find(|d| !is_input(d)) {
            return Err(Error::DependsOnNoInput {
                variable: v.name.clone(),
                input: d.clone(),
            });
        }
    }
    if let Some(d) = spec.initial_inputs.iter().find(|d| !is_input(d)) {
        return Err(Error::InitialInputNoInput { input: d.clone() });
    }
    Ok(vars)
}

fn check_spec(v: &VarSpec, units: &Units) -> Result<(), Error> {
    let variable = || v.name.clone();
    if !CAUSALITIES.contains(&v.causality.as_str()) {
        return Err(Error::UnknownCausality {
            variable: variable(),
            causality: v.causality.clone(),
        });
    }
    if v.size == Some(0) {
        return Err(Error::ZeroSize {
            variable: variable(),
        });
    }
    let ty = v.ty.as_deref().unwrap_or("Real");
    if ty == "String" {
        return Err(Error::StringVariable {
            variable: variable(),
        });
    }
    if !TYPES.contains(&ty) {
        return Err(Error::UnknownType {
            variable: variable(),
            ty: ty.into(),
            known: TYPES.to_vec(),
        });
    }
    let needs_start = matches!(v.causality.as_str(), "parameter" | "input");
    if needs_start != v.start.is_some() {
        return Err(Error::Start {
            variable: variable(),
            causality: v.causality.clone(),
            needed: needs_start,
        });
    }
    if ty == "Enumeration" && (v.declared_type.is_none() || v.items.is_empty()) {
        return Err(Error::EnumerationIncomplete {
            variable: variable(),
        });
    }
    if ty == "Real" && v.unit.is_none() {
        return Err(Error::RealWithoutUnit {
            variable: variable(),
        });
    }
    match (&v.unit, &v.display_unit) {
        (Some(u), display) => {
            let unit = units.get(u).map_err(|e| Error::VariableUnit {
                variable: variable(),
                source: Box::new(e),
            })?;
            if let Some(d) = display.as_ref().filter(|d| unit.display(d).is_none()) {
                return Err(Error::UnknownDisplayUnit {
                    variable: variable(),
                    display: d.clone(),
                    unit: u.clone(),
                    known: unit.display.iter().map(|d| d.name.clone()).collect(),
                });
            }
        }
        (None, Some(_)) => {
            return Err(Error::DisplayUnitWithoutUnit {
                variable: variable(),
            })
        }
        (None, None) => {}
    }
    Ok(())
}

fn default_variability(causality: &str, ty: &str) -> String {
    match causality {
        "parameter" | "calculatedParameter" => "fixed",
        _ if ty == "Real" => "continuous",
        _ => "discrete",
    }
    .into()
}

fn start_value(v: &VarSpec, index: usize, ty: &str) -> Result<Option<f64>, Error> {
    let Some(start) = &v.start else {
        return Ok(None);
    };
    let value = match (start, v.size) {
        (toml::Value::Array(a), Some(n)) if a.len() == n => &a[index],
        (toml::Value::Array(_), _) => {
            return Err(Error::StartLength {
                variable: v.name.clone(),
            })
        }
        (s, _) => s,
    };
    let number = match (value, ty) {
        (toml::Value::Float(f), "Real") => *f,
        (toml::Value::Integer(i), "Real" | "Integer") => *i as f64,
        (toml::Value::Boolean(b), "Boolean") => f64::from(u8::from(*b)),
        (toml::Value::String(s), "Enumeration") => {
            let pos = v.items.iter().position(|[item, _]| item == s);
            let no_item = || Error::StartNoItem {
                variable: v.name.clone(),
                start: s.clone(),
            };
            pos.ok_or_else(no_item)? as f64 + 1.0
        }
        _ => {
            return Err(Error::StartType {
                variable: v.name.clone(),
                start: value.clone(),
                ty: ty.into(),
            })
        }
    };
    Ok(Some(number))
}

/// `arm.q[3]` → `ARM_Q_3`, `gas.R` → `GAS_R`.
pub(crate) fn ident(name: &str) -> String {
    let mut out = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_ascii_uppercase() && i > 0 && name.as_bytes()[i - 1].is_ascii_lowercase() {
            out.push('_');
        }
        match c {
            '.' | '[' => out.push('_'),
            ']' => {}
            _ => out.push(c.to_ascii_uppercase()),
        }
    }
    out
}

/// `forceLaw` → `ForceLaw`, `input` → `Input`.
pub(crate) fn camel(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
        .unwrap_or_default()
}

/// The FMI 3.0 value reference of the independent variable `time`, the first of
/// `ModelVariables`. Every FMI 3.0 value reference is its variable's 1-based position there
/// (`time` 1, the declared variables 2, 3, … in order): the standard allows any numbering, and
/// importers that read `dependencies` as FMI 2.0's 1-based indices into the variable list then
/// read them right.
pub(crate) const FMI3_TIME_VR: u32 = 1;

/// One declared variable as FMI 3.0 sees it: a scalar, or an array (`size`) whose elements are
/// the consecutive scalars `name[1]` … `name[size]` of the FMI 2.0 interface.
pub(crate) struct Array<'a> {
    pub name: &'a str,
    pub size: Option<usize>,
    pub elements: &'a [Var],
    vr: u32,
}

impl Array<'_> {
    /// The FMI 3.0 value reference: the position in `ModelVariables` (see [`FMI3_TIME_VR`]).
    pub fn vr(&self) -> u32 {
        self.vr
    }

    /// The FMI 2.0 value reference of the first element, where the elements begin in the
    /// scalar table.
    pub fn first(&self) -> u32 {
        self.elements[0].vr
    }

    /// Whether `scalar` (an FMI 2.0 name such as `arm.q[3]`) is one of its elements.
    pub fn holds(&self, scalar: &str) -> bool {
        self.elements.iter().any(|v| v.name == scalar)
    }
}

/// The declaration's variables in order, each with its expanded scalars and its FMI 3.0 value
/// reference.
pub(crate) fn arrays<'a>(spec: &'a Spec, vars: &'a [Var]) -> Vec<Array<'a>> {
    let mut rest = vars;
    (FMI3_TIME_VR + 1..)
        .zip(&spec.variables)
        .map(|(vr, s)| {
            let (elements, tail) = rest.split_at(s.size.unwrap_or(1));
            rest = tail;
            Array {
                name: &s.name,
                size: s.size,
                elements,
                vr,
            }
        })
        .collect()
}

/// A declaration of the model `name` with what every one needs (no directional derivatives, no
/// initial inputs, 0 to 1 s in steps of 0.1 s) and the tables `tables`, for tests.
#[cfg(test)]
pub(crate) fn test_spec(name: &str, description: &str, tables: &str) -> Spec {
    let head = format!(
        "modelName = {name:?}\ndescription = {description:?}\nprovidesDirectionalDerivative = \
         false\ninitialInputs = []\n[defaultExperiment]\nstartTime = 0.0\nstopTime = 1.0\n\
         stepSize = 0.1\n"
    );
    toml::from_str(&format!("{head}{tables}")).unwrap()
}
