//! The FMI 3.0 `modelDescription.xml` of a declaration, written with quick-xml (every attribute
//! escaped). Same variables, units, log categories and dependencies as the FMI 2.0 one; each
//! `size` variable is one array with a `<Dimension>` instead of `size` scalars. A Float64's unit
//! and display unit are those of its declared type, one `Float64Type` per pair, as the Reference
//! FMUs write them (importers such as `fmi-sim` read units only there). Value references are
//! positions in `ModelVariables` (`declaration::FMI3_TIME_VR`), their own numbering, not FMI
//! 2.0's.

use crate::declaration::{arrays, Array, Spec, Var, FMI3_TIME_VR};
use crate::error::Error;
use crate::shared::{
    default_experiment, enumeration_items, log_categories, root_attributes, unit_definitions,
    value_text,
};
use crate::units::Units;
use crate::xmlw::{some, Xml};
use crate::Package;

/// The independent variable FMI 3.0 asks for, first in `ModelVariables`.
const TIME: &str = "time";

pub(crate) fn xml(
    spec: &Spec,
    package: &Package,
    vars: &[Var],
    units: &Units,
    token: &str,
) -> Result<String, Error> {
    if vars.iter().any(|v| v.name == TIME) {
        return Err(Error::Time { name: TIME });
    }
    let mut x = Xml::document();
    let id = ("instantiationToken", token);
    let attrs = root_attributes(spec, package, "3.0", id, vec![]);
    x.open("fmiModelDescription", attrs);
    co_simulation(&mut x, spec);
    unit_definitions(&mut x, vars, units)?;
    type_definitions(&mut x, vars);
    log_categories(&mut x);
    default_experiment(&mut x, spec);
    let arrays = arrays(spec, vars);
    x.open("ModelVariables", vec![]);
    x.empty(
        "Float64",
        vec![
            ("name", some(TIME)),
            ("valueReference", some(FMI3_TIME_VR)),
            ("description", some("Simulation time")),
            ("causality", some("independent")),
            ("variability", some("continuous")),
        ],
    );
    for a in &arrays {
        variable(&mut x, a);
    }
    x.close("ModelVariables");
    model_structure(&mut x, &arrays, &spec.initial_inputs);
    x.close("fmiModelDescription");
    x.finish()
}

/// The capabilities: what the FMI 3.0 layer of `fmi-export` offers for every model, and what the
/// declaration says of this one.
fn co_simulation(x: &mut Xml, spec: &Spec) {
    x.empty(
        "CoSimulation",
        vec![
            ("modelIdentifier", some(&spec.model_name)),
            ("needsExecutionTool", some(false)),
            ("canBeInstantiatedOnlyOncePerProcess", some(false)),
            ("canGetAndSetFMUState", some(true)),
            ("canSerializeFMUState", some(true)),
            (
                "providesDirectionalDerivatives",
                some(spec.provides_directional_derivative),
            ),
            ("providesAdjointDerivatives", some(false)),
            ("providesPerElementDependencies", some(false)),
            (
                "maxOutputDerivativeOrder",
                some(spec.max_output_derivative_order),
            ),
            ("providesIntermediateUpdate", some(false)),
            ("mightReturnEarlyFromDoStep", some(false)),
            ("canReturnEarlyAfterIntermediateUpdate", some(false)),
            ("canHandleVariableCommunicationStepSize", some(true)),
            ("hasEventMode", some(false)),
        ],
    );
}

/// The declared type of a Float64 with `unit` and `display_unit`: named by the unit, and the
/// display unit in brackets.
fn float_type(v: &Var) -> Option<String> {
    let unit = v.unit.as_deref().filter(|_| v.ty == "Real")?;
    Some(match &v.display_unit {
        Some(d) => format!("{unit} [{d}]"),
        None => unit.to_string(),
    })
}

fn type_definitions(x: &mut Xml, vars: &[Var]) {
    let mut floats: Vec<&Var> = vars.iter().filter(|v| float_type(v).is_some()).collect();
    floats.sort_by_key(|v| float_type(v));
    floats.dedup_by_key(|v| float_type(v));
    let mut enums: Vec<&Var> = vars.iter().filter(|v| v.ty == "Enumeration").collect();
    enums.sort_by_key(|v| v.declared_type.clone());
    enums.dedup_by_key(|v| v.declared_type.clone());
    if floats.is_empty() && enums.is_empty() {
        return;
    }
    x.open("TypeDefinitions", vec![]);
    for v in floats {
        x.empty(
            "Float64Type",
            vec![
                ("name", float_type(v)),
                ("unit", v.unit.clone()),
                ("displayUnit", v.display_unit.clone()),
            ],
        );
    }
    for v in enums {
        x.open("EnumerationType", vec![("name", v.declared_type.clone())]);
        enumeration_items(x, v);
        x.close("EnumerationType");
    }
    x.close("TypeDefinitions");
}

/// The FMI 3.0 element of an FMI 2.0 type.
fn tag(ty: &str) -> &'static str {
    match ty {
        "Integer" => "Int32",
        "Boolean" => "Boolean",
        "Enumeration" => "Enumeration",
        _ => "Float64",
    }
}

fn variable(x: &mut Xml, a: &Array) {
    let v = &a.elements[0];
    let initial = matches!(v.causality.as_str(), "calculatedParameter" | "output");
    let bound = |b: Option<f64>| b.map(|b| value_text(v, b));
    // Every element has a start value or none does (the declaration checks start against size).
    let start = v.start.map(|_| {
        let values: Vec<String> = a
            .elements
            .iter()
            .map(|e| value_text(e, e.start.unwrap_or_default()))
            .collect();
        values.join(" ")
    });
    let attrs = vec![
        ("name", some(a.name)),
        ("valueReference", some(a.vr())),
        ("description", some(&v.description)),
        ("causality", some(&v.causality)),
        ("variability", some(&v.variability)),
        ("initial", initial.then(|| "calculated".to_string())),
        (
            "declaredType",
            v.declared_type.clone().or_else(|| float_type(v)),
        ),
        ("min", bound(v.min)),
        ("max", bound(v.max)),
        ("start", start),
    ];
    let Some(size) = a.size else {
        x.empty(tag(&v.ty), attrs);
        return;
    };
    x.open(tag(&v.ty), attrs);
    x.empty("Dimension", vec![("start", some(size))]);
    x.close(tag(&v.ty));
}

/// As the FMI 2.0 ModelStructure (see `xml2::model_structure`), by value reference: outputs with
/// their direct dependencies on inputs; initial unknowns (outputs and calculated parameters) on
/// every parameter, the model's initial inputs and, for an output, its direct dependencies.
fn model_structure(x: &mut Xml, arrays: &[Array], initial_inputs: &[String]) {
    let vr_of = |scalar: &String| {
        arrays
            .iter()
            .find(|a| a.holds(scalar))
            .map_or(0, |a| a.vr())
    };
    let list = |mut vrs: Vec<u32>| {
        vrs.sort_unstable();
        vrs.dedup();
        let text: Vec<String> = vrs.iter().map(u32::to_string).collect();
        some(text.join(" "))
    };
    let causality = |a: &&Array| a.elements[0].causality.clone();
    x.open("ModelStructure", vec![]);
    for a in arrays.iter().filter(|a| causality(a) == "output") {
        let deps = a.elements[0].depends_on.iter().map(vr_of).collect();
        x.empty(
            "Output",
            vec![
                ("valueReference", some(a.vr())),
                ("dependencies", list(deps)),
            ],
        );
    }
    let parameters: Vec<u32> = arrays
        .iter()
        .filter(|a| causality(a) == "parameter")
        .map(Array::vr)
        .collect();
    let initial = arrays
        .iter()
        .filter(|a| matches!(causality(a).as_str(), "output" | "calculatedParameter"));
    for a in initial {
        let own = initial_inputs.iter().chain(&a.elements[0].depends_on);
        let deps = parameters.iter().copied().chain(own.map(vr_of)).collect();
        x.empty(
            "InitialUnknown",
            vec![
                ("valueReference", some(a.vr())),
                ("dependencies", list(deps)),
            ],
        );
    }
    x.close("ModelStructure");
}
