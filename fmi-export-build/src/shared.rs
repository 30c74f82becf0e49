//! The elements the FMI 2.0 and FMI 3.0 modelDescriptions write alike.

use crate::declaration::{Spec, Var};
use crate::error::Error;
use crate::units::Units;
use crate::xmlw::{some, Attrs, Xml};
use crate::{fmt_real, Package, LOG_CATEGORIES};

/// `fmiModelDescription`'s attributes: `fmiVersion`, `modelName`, the model's identity (`guid`
/// or `instantiationToken`), what both versions write alike (the description, the package's
/// `author`, `version`, `copyright` and `license`, the tool, the naming convention), then `tail`.
pub(crate) fn root_attributes<'a>(
    spec: &Spec,
    package: &Package,
    fmi_version: &str,
    (id, value): (&'a str, &str),
    tail: Attrs<'a>,
) -> Attrs<'a> {
    let mut attrs = vec![
        ("fmiVersion", some(fmi_version)),
        ("modelName", some(&spec.model_name)),
        (id, some(value)),
        ("description", some(&spec.description)),
        ("author", some(package.author())),
        ("version", some(&package.version)),
        ("copyright", some(package.copyright())),
        ("license", some(&package.license)),
        ("generationTool", some(spec.generation_tool())),
        ("variableNamingConvention", some("structured")),
    ];
    attrs.extend(tail);
    attrs
}

/// The distinct units of `vars`, sorted.
pub(crate) fn used_units(vars: &[Var]) -> Vec<&str> {
    let mut units: Vec<&str> = vars.iter().filter_map(|v| v.unit.as_deref()).collect();
    units.sort_unstable();
    units.dedup();
    units
}

/// `<UnitDefinitions>`: every unit used, with its SI base-unit exponents (those other than 0),
/// its factor and offset (unless 1 and 0) and its display units.
pub(crate) fn unit_definitions(x: &mut Xml, vars: &[Var], units: &Units) -> Result<(), Error> {
    x.open("UnitDefinitions", vec![]);
    for u in used_units(vars) {
        let unit = units.get(u)?;
        x.open("Unit", vec![("name", some(u))]);
        let mut base: Attrs = unit.base().map(|(name, exp)| (name, some(exp))).collect();
        base.push((
            "factor",
            (unit.factor != 1.0).then(|| fmt_real(unit.factor)),
        ));
        base.push((
            "offset",
            (unit.offset != 0.0).then(|| fmt_real(unit.offset)),
        ));
        x.empty("BaseUnit", base);
        for d in &unit.display {
            x.empty(
                "DisplayUnit",
                vec![
                    ("name", some(&d.name)),
                    ("factor", some(fmt_real(d.factor))),
                    ("offset", (d.offset != 0.0).then(|| fmt_real(d.offset))),
                ],
            );
        }
        x.close("Unit");
    }
    x.close("UnitDefinitions");
    Ok(())
}

/// `<LogCategories>`: [`LOG_CATEGORIES`].
pub(crate) fn log_categories(x: &mut Xml) {
    x.open("LogCategories", vec![]);
    for (name, what) in LOG_CATEGORIES {
        x.empty(
            "Category",
            vec![("name", some(name)), ("description", some(what))],
        );
    }
    x.close("LogCategories");
}

/// `<DefaultExperiment>` of the declaration.
pub(crate) fn default_experiment(x: &mut Xml, spec: &Spec) {
    let e = &spec.default_experiment;
    x.empty(
        "DefaultExperiment",
        vec![
            ("startTime", some(fmt_real(e.start_time))),
            ("stopTime", some(fmt_real(e.stop_time))),
            ("stepSize", some(fmt_real(e.step_size))),
        ],
    );
}

/// The `<Item>`s of an enumeration variable's type, valued 1, 2, … in order.
pub(crate) fn enumeration_items(x: &mut Xml, v: &Var) {
    for (i, [item, what]) in v.items.iter().enumerate() {
        x.empty(
            "Item",
            vec![
                ("name", some(item)),
                ("value", some(i + 1)),
                ("description", some(what)),
            ],
        );
    }
}

/// A start, min or max value as the modelDescription writes it for the variable's type.
pub(crate) fn value_text(v: &Var, value: f64) -> String {
    match v.ty.as_str() {
        "Real" => fmt_real(value),
        "Boolean" => (value != 0.0).to_string(),
        _ => format!("{}", value as i64),
    }
}
