//! FMI 3.0 `<ModelVariables>`: typed elements (`Float64`, `Int32`, `Boolean`, `Enumeration`, …),
//! arrays with `<Dimension start="n"/>` expanded into scalars named `name[1]` … `name[n]`; a
//! unit given directly or through the variable's declared type (`Float64Type`).

use super::variable::{child, of_variable, required, start, Element, VarType, Variable};
use crate::error::{Error, Result};
use std::collections::HashMap;

type Enums = HashMap<String, Vec<(String, i32)>>;

/// Every scalar of the list, in order; each one's master value reference is its position.
pub(super) fn variables(
    root: roxmltree::Node,
    list: roxmltree::Node,
    enums: &Enums,
) -> Result<Vec<Variable>> {
    let units = type_units(root);
    let mut out = Vec::new();
    for node in list.children().filter(|n| n.is_element()) {
        let name = required(node, "name")?;
        let typed = || {
            let vr: u32 = required(node, "valueReference")?
                .parse()
                .map_err(Error::ValueReference)?;
            Ok((vr, kind(node, enums)?, length(node)?))
        };
        let (vr, kind, len) = typed().map_err(|e| of_variable(&name, e))?;
        for index in 0..len {
            out.push(Variable {
                name: if node.children().any(|c| c.has_tag_name("Dimension")) {
                    format!("{name}[{}]", index + 1)
                } else {
                    name.clone()
                },
                vr: out.len() as u32,
                element: Some(Element { vr, index, len }),
                causality: node.attribute("causality").unwrap_or("local").to_string(),
                kind: kind.clone(),
                start: start(node.attribute("start"), index),
                unit: node
                    .attribute("unit")
                    .or_else(|| units.get(node.attribute("declaredType")?).copied())
                    .map(str::to_string),
            });
        }
    }
    Ok(out)
}

/// The unit of each declared numeric type (`Float64Type name="Pressure" unit="Pa"`).
fn type_units<'a>(root: roxmltree::Node<'a, 'a>) -> HashMap<&'a str, &'a str> {
    let Some(types) = child(root, "TypeDefinitions") else {
        return HashMap::new();
    };
    types
        .children()
        .filter_map(|t| Some((t.attribute("name")?, t.attribute("unit")?)))
        .collect()
}

fn kind(node: roxmltree::Node, enums: &Enums) -> Result<VarType> {
    Ok(match node.tag_name().name() {
        "Float64" | "Float32" => VarType::Real,
        "Int8" | "UInt8" | "Int16" | "UInt16" | "Int32" | "UInt32" | "Int64" | "UInt64" => {
            VarType::Integer
        }
        "Boolean" => VarType::Boolean,
        "String" => VarType::String,
        "Enumeration" => {
            let declared = node.attribute("declaredType").unwrap_or_default();
            VarType::Enumeration(enums.get(declared).cloned().unwrap_or_default())
        }
        other => return Err(Error::UnknownType(other.to_string())),
    })
}

/// The number of values: the product of the fixed `Dimension`s (1 for a scalar).
fn length(node: roxmltree::Node) -> Result<usize> {
    node.children()
        .filter(|c| c.has_tag_name("Dimension"))
        .try_fold(1usize, |n, d| {
            let size: usize = d
                .attribute("start")
                .ok_or(Error::DimensionWithoutStart)?
                .parse()
                .map_err(Error::DimensionStart)?;
            Ok(n * size)
        })
}

#[cfg(test)]
mod tests {
    use crate::description::{FmiVersion, ModelDescription};
    use crate::variable::{Element, VarType};

    const XML: &str = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="3.0" modelName="M" instantiationToken="{t}">
  <CoSimulation modelIdentifier="Mid" canGetAndSetFMUState="true"/>
  <TypeDefinitions><EnumerationType name="E">
    <Item name="a" value="1"/><Item name="b" value="2"/></EnumerationType>
    <Float64Type name="Length" unit="m"/></TypeDefinitions>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent"/>
    <Float64 name="q" valueReference="7" causality="output" declaredType="Length" start="1 2.5 3"><Dimension start="3"/></Float64>
    <Float64 name="p" valueReference="8" causality="output" unit="Pa"/>
    <Enumeration name="e" valueReference="9" causality="parameter" declaredType="E" start="1"/>
  </ModelVariables>
</fmiModelDescription>"#;

    #[test]
    fn arrays_become_scalars_with_their_element() {
        let d = ModelDescription::parse(XML, "test").unwrap();
        assert_eq!(d.fmi_version, FmiVersion::V3);
        assert_eq!((d.guid.as_str(), d.can_get_and_set_state), ("{t}", true));
        let q2 = d.variable("q[2]").unwrap();
        assert_eq!(q2.vr, 2);
        assert_eq!(
            q2.element,
            Some(Element {
                vr: 7,
                index: 1,
                len: 3
            })
        );
        assert_eq!(q2.unit.as_deref(), Some("m"));
        assert_eq!(q2.start, Some(2.5), "its element of the array's start");
        assert!(d.variable("q").is_none() && d.variable("q[4]").is_none());
        assert_eq!(d.variable("p").unwrap().unit.as_deref(), Some("Pa"));
        let e = d.variable("e").unwrap();
        assert_eq!(
            e.kind,
            VarType::Enumeration(vec![("a".into(), 1), ("b".into(), 2)])
        );
        assert_eq!(
            e.element,
            Some(Element {
                vr: 9,
                index: 0,
                len: 1
            })
        );
    }
}
