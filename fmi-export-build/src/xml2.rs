//! The FMI 2.0 `modelDescription.xml` of a declaration.

use crate::declaration::{Spec, Var};
use crate::units::{base_units, display_units, BASE_UNITS};
use crate::{fmt_real, LOG_CATEGORIES};
use std::fmt::Write;

pub(crate) fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

pub(crate) fn xml(spec: &Spec, vars: &[Var], guid: &str) -> Result<String, String> {
    let mut x = String::new();
    let _ = writeln!(x, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        x,
        r#"<fmiModelDescription fmiVersion="2.0" modelName="{}" guid="{guid}" description="{}" generationTool="{}" variableNamingConvention="structured" numberOfEventIndicators="0">"#,
        spec.model_name,
        escape(&spec.description),
        escape(spec.generation_tool())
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

/// The distinct units of `vars`, sorted.
pub(crate) fn used_units(vars: &[Var]) -> Vec<&str> {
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
