// The one declaration of each FMU's interface is `modelDescription/<Model>.toml`.
// `build.rs` includes this file and turns each declaration into
// - `<Model>.xml`: the FMI 2.0 modelDescription.xml (ModelStructure derived, GUID inserted),
// - `<Model>.html`: documentation/index.html (every variable with unit, default and meaning),
// - `<Model>.rs`: the Rust side (variable table, value-reference constants, GUID, both texts),
// so the XML, the value references and the GUID cannot drift apart.
// The GUID is a hash of everything a master relies on (names, value references, types, causality,
// variability, units, start values, bounds, dependencies, capabilities) and of nothing else, so it
// changes when the interface changes and only then (descriptions may change freely).

use serde::Deserialize;
use sha2::{Digest, Sha256};
use std::fmt::Write;

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct Spec {
    pub model_name: String,
    pub description: String,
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
    pub default_experiment: Experiment,
    #[serde(rename = "variable")]
    pub variables: Vec<VarSpec>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct Experiment {
    pub start_time: f64,
    pub stop_time: f64,
    pub step_size: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields, rename_all = "camelCase")]
pub struct VarSpec {
    pub name: String,
    pub causality: String,
    pub variability: Option<String>,
    #[serde(rename = "type")]
    pub ty: Option<String>,
    pub unit: Option<String>,
    pub display_unit: Option<String>,
    pub start: Option<toml::Value>,
    pub min: Option<f64>,
    pub max: Option<f64>,
    pub description: String,
    /// Expands `name` into `name[1]` … `name[size]`.
    pub size: Option<usize>,
    /// Inputs this output depends on directly (ModelStructure/Outputs); empty: none.
    #[serde(default)]
    pub depends_on: Vec<String>,
    /// Enumeration type name and items.
    pub declared_type: Option<String>,
    #[serde(default)]
    pub items: Vec<[String; 2]>,
    /// Where the default comes from (documentation only).
    pub source: Option<String>,
}

/// One scalar variable after expansion of arrays; its value reference is its index.
pub struct Var {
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

/// Everything generated for one model.
#[derive(Debug)]
pub struct Generated {
    pub xml: String,
    pub html: String,
    pub rust: String,
}

const CAUSALITIES: [&str; 5] = [
    "parameter",
    "calculatedParameter",
    "input",
    "output",
    "local",
];
const TYPES: [&str; 4] = ["Real", "Integer", "Boolean", "Enumeration"];

/// The base units of [`base_units`], in its order (also `crate::fmi2::Unit::base`'s).
const BASE_UNITS: [&str; 5] = ["kg", "m", "s", "K", "rad"];

/// SI base-unit exponents (kg, m, s, K, rad) of every unit the models use.
fn base_units(unit: &str) -> Result<[i32; 5], String> {
    Ok(match unit {
        "1" => [0, 0, 0, 0, 0],
        "m" => [0, 1, 0, 0, 0],
        "m2" => [0, 2, 0, 0, 0],
        "m/s" => [0, 1, -1, 0, 0],
        "m/s2" => [0, 1, -2, 0, 0],
        "s/m" => [0, -1, 1, 0, 0],
        "kg" => [1, 0, 0, 0, 0],
        "kg/s" => [1, 0, -1, 0, 0],
        "kg/m3" => [1, -3, 0, 0, 0],
        "kg.m2" => [1, 2, 0, 0, 0],
        "N" => [1, 1, -2, 0, 0],
        "N/m" => [1, 0, -2, 0, 0],
        "N.s/m" => [1, 0, -1, 0, 0],
        "N.m" => [1, 2, -2, 0, 0],
        "Pa" => [1, -1, -2, 0, 0],
        "J" => [1, 2, -2, 0, 0],
        "K" => [0, 0, 0, 1, 0],
        "J/(kg.K)" => [0, 2, -2, -1, 0],
        "rad" => [0, 0, 0, 0, 1],
        "rad/s" => [0, 0, -1, 0, 1],
        "Hz" => [0, 0, -1, 0, 0],
        "s" => [0, 0, 1, 0, 0],
        _ => {
            return Err(format!(
                "unit {unit:?} has no base-unit definition in generator.rs"
            ))
        }
    })
}

/// Display units offered per unit: (name, factor) with display = factor · value.
fn display_units(unit: &str) -> &'static [(&'static str, f64)] {
    match unit {
        "m" => &[("mm", 1e3)],
        "Pa" => &[("bar", 1e-5), ("MPa", 1e-6)],
        "rad" => &[("deg", 57.295_779_513_082_32)],
        "rad/s" => &[("deg/s", 57.295_779_513_082_32)],
        "m2" => &[("mm2", 1e6)],
        _ => &[],
    }
}

pub fn generate(spec: &Spec) -> Result<Generated, String> {
    let vars = expand(spec)?;
    let guid = guid(spec, &vars);
    Ok(Generated {
        xml: xml(spec, &vars, &guid)?,
        html: html(spec, &vars, &guid),
        rust: rust(spec, &vars, &guid),
    })
}

fn expand(spec: &Spec) -> Result<Vec<Var>, String> {
    let mut vars = Vec::new();
    for v in &spec.variables {
        check_spec(v)?;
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
            return Err(format!("{}: dependsOn {d:?} is not an input", v.name));
        }
    }
    if let Some(d) = spec.initial_inputs.iter().find(|d| !is_input(d)) {
        return Err(format!("initialInputs: {d:?} is not an input"));
    }
    Ok(vars)
}

fn check_spec(v: &VarSpec) -> Result<(), String> {
    if !CAUSALITIES.contains(&v.causality.as_str()) {
        return Err(format!("{}: unknown causality {:?}", v.name, v.causality));
    }
    let ty = v.ty.as_deref().unwrap_or("Real");
    if !TYPES.contains(&ty) {
        return Err(format!("{}: unknown type {ty:?}", v.name));
    }
    let needs_start = matches!(v.causality.as_str(), "parameter" | "input");
    if needs_start != v.start.is_some() {
        return Err(format!(
            "{}: a {} {} a start value",
            v.name,
            v.causality,
            if needs_start {
                "needs"
            } else {
                "must not have"
            }
        ));
    }
    if ty == "Enumeration" && (v.declared_type.is_none() || v.items.is_empty()) {
        return Err(format!(
            "{}: an Enumeration needs declaredType and items",
            v.name
        ));
    }
    if ty == "Real" && v.unit.is_none() {
        return Err(format!("{}: a Real needs a unit", v.name));
    }
    if let Some(u) = &v.unit {
        base_units(u)?;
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

fn start_value(v: &VarSpec, index: usize, ty: &str) -> Result<Option<f64>, String> {
    let Some(start) = &v.start else {
        return Ok(None);
    };
    let value = match (start, v.size) {
        (toml::Value::Array(a), Some(n)) if a.len() == n => &a[index],
        (toml::Value::Array(_), _) => {
            return Err(format!("{}: start array length must equal size", v.name))
        }
        (s, _) => s,
    };
    let number = match (value, ty) {
        (toml::Value::Float(f), "Real") => *f,
        (toml::Value::Integer(i), "Real" | "Integer") => *i as f64,
        (toml::Value::Boolean(b), "Boolean") => f64::from(u8::from(*b)),
        (toml::Value::String(s), "Enumeration") => {
            let pos = v.items.iter().position(|[item, _]| item == s);
            pos.ok_or(format!("{}: start {s:?} is not an item", v.name))? as f64 + 1.0
        }
        _ => return Err(format!("{}: start {value} does not fit type {ty}", v.name)),
    };
    Ok(Some(number))
}

/// `arm.q[3]` → `ARM_Q_3`, `gas.R` → `GAS_R`.
fn ident(name: &str) -> String {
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

fn fmt_real(x: f64) -> String {
    format!("{x:?}")
}

fn guid(spec: &Spec, vars: &[Var]) -> String {
    let mut canon = format!(
        "{}|dd={}|init={:?}|od={}|ii={}|",
        spec.model_name,
        spec.provides_directional_derivative,
        spec.initial_inputs,
        spec.max_output_derivative_order,
        spec.can_interpolate_inputs
    );
    for v in vars {
        let _ = write!(
            canon,
            "{}|{}|{}|{}|{}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?}|{:?};",
            v.vr,
            v.name,
            v.ty,
            v.causality,
            v.variability,
            v.unit,
            v.start,
            v.min,
            v.max,
            v.depends_on,
            v.declared_type,
            v.items.iter().map(|i| &i[0]).collect::<Vec<_>>()
        );
    }
    let d = Sha256::digest(canon.as_bytes());
    let h: String = d.iter().take(16).map(|b| format!("{b:02x}")).collect();
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

fn xml(spec: &Spec, vars: &[Var], guid: &str) -> Result<String, String> {
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{guid}" description="{}" generationTool="flexarm build.rs" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        spec.model_name,
        escape(&spec.description)
    );
    let _ = writeln!(
        x,
        r#"  <CoSimulation modelIdentifier="{}" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="{}" maxOutputDerivativeOrder="{}" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="{}"/>"#,
        spec.model_name,
        spec.can_interpolate_inputs,
        spec.max_output_derivative_order,
        spec.provides_directional_derivative
    );
    unit_definitions(&mut x, vars)?;
    type_definitions(&mut x, vars);
    x.push_str("  <LogCategories>\n");
    for (name, what) in LOG_CATEGORIES {
        let _ = writeln!(x, r#"    <Category name="{name}" description="{what}"/>"#);
    }
    x.push_str("  </LogCategories>\n");
    let e = &spec.default_experiment;
    let _ = writeln!(
        x,
        r#"  <DefaultExperiment startTime="{}" stopTime="{}" stepSize="{}"/>"#,
        fmt_real(e.start_time),
        fmt_real(e.stop_time),
        fmt_real(e.step_size)
    );
    x.push_str("  <ModelVariables>\n");
    for v in vars {
        scalar_variable(&mut x, v);
    }
    x.push_str("  </ModelVariables>\n");
    model_structure(&mut x, vars, &spec.initial_inputs);
    x.push_str("</fmiModelDescription>\n");
    Ok(x)
}

/// The log categories the FMI layer knows (name, meaning); kept in step with `src/fmi2/logger.rs`.
const LOG_CATEGORIES: [(&str, &str); 3] = [
    (
        "logStatusError",
        "errors: bad input, illegal call sequence, failed steps",
    ),
    ("logStatusWarning", "warnings"),
    ("logCalls", "every FMI function call (debug logging)"),
];

/// The distinct units of `vars`, sorted.
fn used_units(vars: &[Var]) -> Vec<&str> {
    let mut units: Vec<&str> = vars.iter().filter_map(|v| v.unit.as_deref()).collect();
    units.sort_unstable();
    units.dedup();
    units
}

fn unit_definitions(x: &mut String, vars: &[Var]) -> Result<(), String> {
    x.push_str("  <UnitDefinitions>\n");
    for u in used_units(vars) {
        let e = base_units(u)?;
        let mut attrs = String::new();
        for (name, exp) in BASE_UNITS.iter().zip(e) {
            if exp != 0 {
                let _ = write!(attrs, r#" {name}="{exp}""#);
            }
        }
        let _ = writeln!(x, r#"    <Unit name="{}">"#, escape(u));
        let _ = writeln!(x, "      <BaseUnit{attrs}/>");
        for (name, factor) in display_units(u) {
            let _ = writeln!(
                x,
                r#"      <DisplayUnit name="{name}" factor="{}"/>"#,
                fmt_real(*factor)
            );
        }
        x.push_str("    </Unit>\n");
    }
    x.push_str("  </UnitDefinitions>\n");
    Ok(())
}

fn type_definitions(x: &mut String, vars: &[Var]) {
    let mut seen: Vec<&str> = Vec::new();
    let enums: Vec<&Var> = vars.iter().filter(|v| v.ty == "Enumeration").collect();
    if enums.is_empty() {
        return;
    }
    x.push_str("  <TypeDefinitions>\n");
    for v in enums {
        let name = v.declared_type.as_deref().unwrap_or_default();
        if seen.contains(&name) {
            continue;
        }
        seen.push(name);
        let _ = writeln!(x, r#"    <SimpleType name="{name}">"#);
        x.push_str("      <Enumeration>\n");
        for (i, [item, what]) in v.items.iter().enumerate() {
            let _ = writeln!(
                x,
                r#"        <Item name="{item}" value="{}" description="{}"/>"#,
                i + 1,
                escape(what)
            );
        }
        x.push_str("      </Enumeration>\n    </SimpleType>\n");
    }
    x.push_str("  </TypeDefinitions>\n");
}

fn scalar_variable(x: &mut String, v: &Var) {
    let initial = if v.causality == "calculatedParameter" || v.causality == "output" {
        r#" initial="calculated""#
    } else {
        ""
    };
    let _ = writeln!(
        x,
        r#"    <ScalarVariable name="{}" valueReference="{}" causality="{}" variability="{}"{initial} description="{}">"#,
        escape(&v.name),
        v.vr,
        v.causality,
        v.variability,
        escape(&v.description)
    );
    let mut attrs = String::new();
    if let Some(t) = &v.declared_type {
        let _ = write!(attrs, r#" declaredType="{t}""#);
    }
    if let Some(u) = &v.unit {
        let _ = write!(attrs, r#" unit="{}""#, escape(u));
    }
    if let Some(d) = &v.display_unit {
        let _ = write!(attrs, r#" displayUnit="{d}""#);
    }
    for (key, value) in [("min", v.min), ("max", v.max), ("start", v.start)] {
        if let Some(value) = value {
            let text = match v.ty.as_str() {
                "Real" => fmt_real(value),
                "Boolean" => (value != 0.0).to_string(),
                _ => format!("{}", value as i64),
            };
            let _ = write!(attrs, r#" {key}="{text}""#);
        }
    }
    let _ = writeln!(x, "      <{}{attrs}/>", v.ty);
    x.push_str("    </ScalarVariable>\n");
}

/// Outputs with their direct dependencies on inputs; InitialUnknowns = outputs and calculated
/// parameters, each depending on every parameter, on the model's `initial_inputs` and, for an
/// output, on its own direct dependencies. Written out, as a missing `dependencies` attribute
/// means "depends on every input", which makes an importer that sorts the initialization by
/// these graphs (OMSimulator) see an algebraic loop through every connection.
fn model_structure(x: &mut String, vars: &[Var], initial_inputs: &[String]) {
    let index = |name: &str| {
        vars.iter()
            .position(|v| v.name == name)
            .map(|i| i + 1)
            .unwrap_or(0)
    };
    let list = |indices: &[usize]| {
        indices
            .iter()
            .map(|i| i.to_string())
            .collect::<Vec<_>>()
            .join(" ")
    };
    let outputs = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == "output");
    x.push_str("  <ModelStructure>\n    <Outputs>\n");
    for (i, v) in outputs {
        let deps: Vec<usize> = v.depends_on.iter().map(|d| index(d)).collect();
        let _ = writeln!(
            x,
            r#"      <Unknown index="{}" dependencies="{}"/>"#,
            i + 1,
            list(&deps)
        );
    }
    x.push_str("    </Outputs>\n    <InitialUnknowns>\n");
    let initial = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == "output" || v.causality == "calculatedParameter");
    for (i, v) in initial {
        let mut deps: Vec<usize> = vars
            .iter()
            .enumerate()
            .filter(|(_, w)| w.causality == "parameter")
            .map(|(j, _)| j + 1)
            .chain(initial_inputs.iter().chain(&v.depends_on).map(|d| index(d)))
            .collect();
        deps.sort_unstable();
        deps.dedup();
        let _ = writeln!(
            x,
            r#"      <Unknown index="{}" dependencies="{}"/>"#,
            i + 1,
            list(&deps)
        );
    }
    x.push_str("    </InitialUnknowns>\n  </ModelStructure>\n");
}

fn html(spec: &Spec, vars: &[Var], guid: &str) -> String {
    let mut h = String::new();
    let _ = writeln!(
        h,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>{0}</title>\n<style>body{{font-family:sans-serif;max-width:70em;margin:auto}}table{{border-collapse:collapse}}td,th{{border:1px solid #bbb;padding:2px 6px;vertical-align:top}}</style></head><body>\n<h1>{0}</h1>\n<p>{1}</p>\n<p>FMI 2.0 co-simulation, GUID <code>{guid}</code>. All quantities SI; pressures absolute.</p>",
        spec.model_name,
        escape(&spec.description)
    );
    for causality in CAUSALITIES {
        let group: Vec<&Var> = vars.iter().filter(|v| v.causality == causality).collect();
        if group.is_empty() {
            continue;
        }
        let _ = writeln!(h, "<h2>{causality}</h2>\n<table><tr><th>name</th><th>type</th><th>unit</th><th>default</th><th>range</th><th>meaning</th><th>source of the default</th></tr>");
        for v in group {
            let start = v.start.map(|s| display_start(v, s)).unwrap_or_default();
            let range = match (v.min, v.max) {
                (None, None) => String::new(),
                (a, b) => format!(
                    "{} … {}",
                    a.map(fmt_real).unwrap_or_default(),
                    b.map(fmt_real).unwrap_or_default()
                ),
            };
            let _ = writeln!(
                h,
                "<tr><td><code>{}</code></td><td>{}</td><td>{}</td><td>{start}</td><td>{range}</td><td>{}</td><td>{}</td></tr>",
                escape(&v.name),
                v.ty,
                escape(v.unit.as_deref().unwrap_or("")),
                escape(&v.description),
                escape(v.source.as_deref().unwrap_or(""))
            );
        }
        h.push_str("</table>\n");
    }
    h.push_str("</body></html>\n");
    h
}

fn display_start(v: &Var, s: f64) -> String {
    match v.ty.as_str() {
        "Enumeration" => v
            .items
            .get(s as usize - 1)
            .map(|i| i[0].clone())
            .unwrap_or_default(),
        "Boolean" => (s != 0.0).to_string(),
        "Integer" => format!("{}", s as i64),
        _ => fmt_real(s),
    }
}

fn rust(spec: &Spec, vars: &[Var], guid: &str) -> String {
    let name = &spec.model_name;
    let mut r = String::new();
    let _ = writeln!(
        r,
        "// Generated by build.rs from modelDescription/{name}.toml; do not edit."
    );
    let _ = writeln!(
        r,
        "use crate::fmi2::{{marker, Causality, ModelInfo, Unit, VarType, Variability, Variable}};"
    );
    let _ = writeln!(
        r,
        "/// The GUID of modelDescription.xml.\npub const GUID: &str = \"{guid}\";"
    );
    let _ = writeln!(r, "/// modelDescription.xml, as packaged.\npub const MODEL_DESCRIPTION: &str = include_str!(concat!(env!(\"OUT_DIR\"), \"/{name}.xml\"));");
    let _ = writeln!(r, "/// documentation/index.html, as packaged.\npub const DOCUMENTATION: &str = include_str!(concat!(env!(\"OUT_DIR\"), \"/{name}.html\"));");
    let _ = writeln!(r, "/// Every scalar variable; the value reference is the index.\npub static VARIABLES: [Variable; {}] = [", vars.len());
    for v in vars {
        let opt = |x: Option<f64>| {
            x.map(|x| format!("Some({})", fmt_real(x)))
                .unwrap_or("None".into())
        };
        let _ = writeln!(
            r,
            "    Variable {{ name: {:?}, vr: {}, ty: VarType::{}, causality: Causality::{}, variability: Variability::{}, unit: {:?}, start: {}, min: {}, max: {} }},",
            v.name,
            v.vr,
            v.ty,
            camel(&v.causality),
            camel(&v.variability),
            v.unit.as_deref(),
            opt(v.start),
            opt(v.min),
            opt(v.max)
        );
    }
    r.push_str("];\n");
    let units = used_units(vars);
    let _ = writeln!(r, "/// Every unit the variables use, with its SI base-unit exponents.\npub static UNITS: [Unit; {}] = [", units.len());
    for u in units {
        let base = base_units(u).unwrap_or_default();
        let _ = writeln!(r, "    Unit {{ name: {u:?}, base: {base:?} }},");
    }
    r.push_str("];\n");
    let _ = writeln!(
        r,
        "/// The interface as the FMI layer sees it.\npub static INFO: ModelInfo = ModelInfo {{ name: {name:?}, guid: GUID, marker: marker(GUID), variables: &VARIABLES, units: &UNITS, provides_directional_derivative: {}, max_output_derivative_order: {}, can_interpolate_inputs: {}, model_description: MODEL_DESCRIPTION, documentation: DOCUMENTATION }};",
        spec.provides_directional_derivative, spec.max_output_derivative_order, spec.can_interpolate_inputs
    );
    r.push_str("/// Value references by name (`arm.q[3]` is `ARM_Q_3`; arrays also as `ARM_Q`).\n#[allow(dead_code)]\npub mod vr {\n");
    for v in vars {
        let _ = writeln!(r, "    pub const {}: u32 = {};", v.ident, v.vr);
    }
    for s in spec.variables.iter().filter(|s| s.size.is_some()) {
        let members: Vec<String> = vars
            .iter()
            .filter(|v| v.name.starts_with(&format!("{}[", s.name)))
            .map(|v| v.vr.to_string())
            .collect();
        let _ = writeln!(
            r,
            "    pub const {}: [u32; {}] = [{}];",
            ident(&s.name),
            members.len(),
            members.join(", ")
        );
    }
    r.push_str("}\n");
    r
}

fn camel(s: &str) -> String {
    let mut c = s.chars();
    c.next()
        .map(|f| f.to_ascii_uppercase().to_string() + c.as_str())
        .unwrap_or_default()
}
