//! The parts of modelDescription.xml (FMI 2.0 or 3.0) that a co-simulation master needs. An
//! FMI 3.0 array is seen as its scalars `name[1]`, `name[2]`, … (the FMI 2.0 naming), each with
//! a value reference of its own in the master (see [`Element`]).

use super::variable::{child, of_variable, required, start, VarType, Variable};
use crate::error::{Error, Result};
use std::collections::HashMap;

/// The FMI version of a description.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FmiVersion {
    V2,
    V3,
}

/// What a master needs of modelDescription.xml.
#[derive(Debug, Clone)]
pub struct ModelDescription {
    pub fmi_version: FmiVersion,
    pub model_name: String,
    /// FMI 2.0 `guid`, FMI 3.0 `instantiationToken`.
    pub guid: String,
    pub model_identifier: String,
    pub can_get_and_set_state: bool,
    pub variables: Vec<Variable>,
    by_name: HashMap<String, usize>,
}

impl ModelDescription {
    /// Parses the XML text; `origin` names the file in errors.
    pub fn parse(xml: &str, origin: &str) -> Result<Self> {
        Self::read(xml).map_err(|e| Error::Load {
            fmu: origin.to_string(),
            source: Box::new(e),
        })
    }

    /// [`ModelDescription::parse`], the errors without the file.
    pub(crate) fn read(xml: &str) -> Result<Self> {
        let doc = roxmltree::Document::parse(xml).map_err(Error::Xml)?;
        let root = doc.root_element();
        let version = match root.attribute("fmiVersion") {
            Some("2.0") => FmiVersion::V2,
            Some(v) if v.starts_with("3.") => FmiVersion::V3,
            other => {
                return Err(Error::FmiVersion {
                    found: other.unwrap_or("none").to_string(),
                })
            }
        };
        let cs = child(root, "CoSimulation").ok_or(Error::NoCoSimulation)?;
        let enums = enumerations(root);
        let list = child(root, "ModelVariables").ok_or(Error::NoModelVariables)?;
        let variables = match version {
            FmiVersion::V2 => list
                .children()
                .filter(|n| n.has_tag_name("ScalarVariable"))
                .map(|n| variable(n, &enums))
                .collect::<Result<Vec<_>>>()?,
            FmiVersion::V3 => super::description3::variables(root, list, &enums)?,
        };
        let (token, state) = match version {
            FmiVersion::V2 => ("guid", "canGetAndSetFMUstate"),
            FmiVersion::V3 => ("instantiationToken", "canGetAndSetFMUState"),
        };
        let by_name = variables
            .iter()
            .enumerate()
            .map(|(i, v)| (v.name.clone(), i))
            .collect();
        Ok(ModelDescription {
            fmi_version: version,
            model_name: root.attribute("modelName").unwrap_or_default().to_string(),
            guid: required(root, token)?,
            model_identifier: required(cs, "modelIdentifier")?,
            can_get_and_set_state: cs.attribute(state) == Some("true"),
            variables,
            by_name,
        })
    }

    /// The variable called `name`, if declared.
    pub fn variable(&self, name: &str) -> Option<&Variable> {
        self.by_name.get(name).map(|&i| &self.variables[i])
    }
}

/// Enumeration types by name: their items (FMI 2.0 `SimpleType`/`Enumeration`, FMI 3.0
/// `EnumerationType`).
fn enumerations(root: roxmltree::Node) -> HashMap<String, Vec<(String, i32)>> {
    let Some(types) = child(root, "TypeDefinitions") else {
        return HashMap::new();
    };
    types
        .children()
        .filter(|n| n.has_tag_name("SimpleType") || n.has_tag_name("EnumerationType"))
        .filter_map(|t| {
            let list = if t.has_tag_name("EnumerationType") {
                t
            } else {
                child(t, "Enumeration")?
            };
            let items = list
                .children()
                .filter(|i| i.has_tag_name("Item"))
                .filter_map(|i| {
                    Some((
                        i.attribute("name")?.to_string(),
                        i.attribute("value")?.parse().ok()?,
                    ))
                })
                .collect();
            Some((t.attribute("name")?.to_string(), items))
        })
        .collect()
}

/// One FMI 2.0 `<ScalarVariable>`; what is wrong in it comes with the variable's name.
fn variable(
    node: roxmltree::Node,
    enums: &HashMap<String, Vec<(String, i32)>>,
) -> Result<Variable> {
    let name = required(node, "name")?;
    let typed = || {
        let vr = required(node, "valueReference")?
            .parse()
            .map_err(Error::ValueReference)?;
        let ty = node
            .children()
            .find(|n| n.is_element())
            .ok_or(Error::NoTypeElement)?;
        let kind = match ty.tag_name().name() {
            "Real" => VarType::Real,
            "Integer" => VarType::Integer,
            "Boolean" => VarType::Boolean,
            "String" => VarType::String,
            "Enumeration" => {
                let declared = ty.attribute("declaredType").unwrap_or_default();
                VarType::Enumeration(enums.get(declared).cloned().unwrap_or_default())
            }
            other => return Err(Error::UnknownType(other.to_string())),
        };
        Ok((vr, ty, kind))
    };
    let (vr, ty, kind) = typed().map_err(|e| of_variable(&name, e))?;
    Ok(Variable {
        causality: node.attribute("causality").unwrap_or("local").to_string(),
        unit: ty.attribute("unit").map(str::to_string),
        start: start(ty.attribute("start"), 0),
        name,
        vr,
        element: None,
        kind,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const XML: &str = r#"<?xml version="1.0"?>
<fmiModelDescription fmiVersion="2.0" modelName="M" guid="{g}">
  <CoSimulation modelIdentifier="Mid" canGetAndSetFMUstate="true"/>
  <TypeDefinitions><SimpleType name="E"><Enumeration>
    <Item name="a" value="1"/><Item name="b" value="2"/></Enumeration></SimpleType></TypeDefinitions>
  <ModelVariables>
    <ScalarVariable name="x" valueReference="3" causality="output"><Real unit="m"/></ScalarVariable>
    <ScalarVariable name="e" valueReference="4" causality="parameter"><Enumeration declaredType="E" start="1"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;

    #[test]
    fn reads_names_references_causalities_units_and_enumerations() {
        let d = ModelDescription::parse(XML, "test").unwrap();
        assert_eq!(
            (d.guid.as_str(), d.model_identifier.as_str()),
            ("{g}", "Mid")
        );
        assert!(d.can_get_and_set_state);
        let x = d.variable("x").unwrap();
        assert_eq!(
            (x.vr, x.causality.as_str(), x.unit.as_deref()),
            (3, "output", Some("m"))
        );
        let e = d.variable("e").unwrap();
        assert_eq!(
            e.kind,
            VarType::Enumeration(vec![("a".into(), 1), ("b".into(), 2)])
        );
        assert_eq!((x.start, e.start), (None, Some(1.0)));
        assert!(d.variable("y").is_none());
    }

    #[test]
    fn refuses_model_exchange_only_and_fmi1() {
        let me = XML.replace(
            "<CoSimulation modelIdentifier=\"Mid\" canGetAndSetFMUstate=\"true\"/>",
            "",
        );
        let Err(Error::Load { fmu, source }) = ModelDescription::parse(&me, "t") else {
            panic!("a model-exchange FMU is refused")
        };
        assert!(fmu == "t" && matches!(*source, Error::NoCoSimulation));
        let v1 = XML.replace("fmiVersion=\"2.0\"", "fmiVersion=\"1.0\"");
        assert!(matches!(
            ModelDescription::read(&v1),
            Err(Error::FmiVersion { found }) if found == "1.0"
        ));
    }

    #[test]
    fn a_variable_that_does_not_read_is_named() {
        let bad = XML.replace("valueReference=\"3\"", "valueReference=\"three\"");
        let Err(Error::Variable { name, source }) = ModelDescription::read(&bad) else {
            panic!("a valueReference that is no number is refused")
        };
        assert!(name == "x" && matches!(*source, Error::ValueReference(_)));
    }
}
