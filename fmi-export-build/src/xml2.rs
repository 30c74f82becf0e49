//! The FMI 2.0 `modelDescription.xml` of a declaration, written with quick-xml (every attribute
//! escaped).

use crate::declaration::{Spec, Var};
use crate::error::Error;
use crate::shared::{
    default_experiment, enumeration_items, log_categories, root_attributes, unit_definitions,
    value_text,
};
use crate::units::Units;
use crate::xmlw::{some, Xml};
use crate::Package;

pub(crate) fn xml(
    spec: &Spec,
    package: &Package,
    vars: &[Var],
    units: &Units,
    guid: &str,
) -> Result<String, Error> {
    let mut x = Xml::document();
    let id = ("guid", guid);
    let attrs = root_attributes(
        spec,
        package,
        "2.0",
        id,
        vec![("numberOfEventIndicators", some(0))],
    );
    x.open("fmiModelDescription", attrs);
    co_simulation(&mut x, spec);
    unit_definitions(&mut x, vars, units)?;
    type_definitions(&mut x, vars);
    log_categories(&mut x);
    default_experiment(&mut x, spec);
    x.open("ModelVariables", vec![]);
    for v in vars {
        scalar_variable(&mut x, v);
    }
    x.close("ModelVariables");
    model_structure(&mut x, vars, &spec.initial_inputs);
    x.close("fmiModelDescription");
    x.finish()
}

/// The capabilities: what the FMI 2.0 layer of `fmi-export` offers for every model, and what the
/// declaration says of this one.
fn co_simulation(x: &mut Xml, spec: &Spec) {
    x.empty(
        "CoSimulation",
        vec![
            ("modelIdentifier", some(&spec.model_name)),
            ("needsExecutionTool", some(false)),
            ("canHandleVariableCommunicationStepSize", some(true)),
            ("canInterpolateInputs", some(spec.can_interpolate_inputs)),
            (
                "maxOutputDerivativeOrder",
                some(spec.max_output_derivative_order),
            ),
            ("canRunAsynchronuously", some(false)),
            ("canBeInstantiatedOnlyOncePerProcess", some(false)),
            ("canNotUseMemoryManagementFunctions", some(true)),
            ("canGetAndSetFMUstate", some(true)),
            ("canSerializeFMUstate", some(true)),
            (
                "providesDirectionalDerivative",
                some(spec.provides_directional_derivative),
            ),
        ],
    );
}

fn type_definitions(x: &mut Xml, vars: &[Var]) {
    let enums: Vec<&Var> = vars.iter().filter(|v| v.ty == "Enumeration").collect();
    if enums.is_empty() {
        return;
    }
    let mut seen: Vec<&str> = Vec::new();
    x.open("TypeDefinitions", vec![]);
    for v in enums {
        let name = v.declared_type.as_deref().unwrap_or_default();
        if seen.contains(&name) {
            continue;
        }
        seen.push(name);
        x.open("SimpleType", vec![("name", some(name))]);
        x.open("Enumeration", vec![]);
        enumeration_items(x, v);
        x.close("Enumeration");
        x.close("SimpleType");
    }
    x.close("TypeDefinitions");
}

fn scalar_variable(x: &mut Xml, v: &Var) {
    let calculated = v.causality == "calculatedParameter" || v.causality == "output";
    x.open(
        "ScalarVariable",
        vec![
            ("name", some(&v.name)),
            ("valueReference", some(v.vr)),
            ("causality", some(&v.causality)),
            ("variability", some(&v.variability)),
            ("initial", calculated.then(|| "calculated".to_string())),
            ("description", some(&v.description)),
        ],
    );
    let text = |value: f64| value_text(v, value);
    x.empty(
        &v.ty,
        vec![
            ("declaredType", v.declared_type.clone()),
            ("unit", v.unit.clone()),
            ("displayUnit", v.display_unit.clone()),
            ("min", v.min.map(text)),
            ("max", v.max.map(text)),
            ("start", v.start.map(text)),
        ],
    );
    x.close("ScalarVariable");
}

/// Outputs with their direct dependencies on inputs; InitialUnknowns = outputs and calculated
/// parameters, each depending on every parameter, on the model's `initial_inputs` and, for an
/// output, on its own direct dependencies. Written out, as a missing `dependencies` attribute
/// means "depends on every input", which makes an importer that sorts the initialization by
/// these graphs (OMSimulator) see an algebraic loop through every connection.
fn model_structure(x: &mut Xml, vars: &[Var], initial_inputs: &[String]) {
    let index = |name: &str| {
        vars.iter()
            .position(|v| v.name == name)
            .map(|i| i + 1)
            .unwrap_or(0)
    };
    let unknown = |x: &mut Xml, i: usize, deps: &[usize]| {
        let list: Vec<String> = deps.iter().map(|d| d.to_string()).collect();
        x.empty(
            "Unknown",
            vec![
                ("index", some(i + 1)),
                ("dependencies", some(list.join(" "))),
            ],
        );
    };
    x.open("ModelStructure", vec![]);
    x.open("Outputs", vec![]);
    for (i, v) in vars
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality == "output")
    {
        let deps: Vec<usize> = v.depends_on.iter().map(|d| index(d)).collect();
        unknown(x, i, &deps);
    }
    x.close("Outputs");
    x.open("InitialUnknowns", vec![]);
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
        unknown(x, i, &deps);
    }
    x.close("InitialUnknowns");
    x.close("ModelStructure");
}
