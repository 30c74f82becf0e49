//! The interface contract check of a packaged FMU (`docs/contract.md`, machine-readable in
//! `docs/contract.json`): every variable the contract names is declared with its causality, type,
//! unit (its own or its declared type's) and, for an enumeration, its items in order. An FMI 3.0
//! FMU is checked by the same contract: its types by their FMI 2.0 names (`Float64` is `Real`,
//! `Int32` is `Integer`), an array `arm.q` with `<Dimension start="8"/>` as `arm.q[1]` …
//! `arm.q[8]`. Optional variables (the rod force law's ports, an extension) may be left out;
//! declared, they are checked like the others.

use crate::error::Error;
use fmi_package::archive::read_text;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

/// The contract as the repository carries it.
pub const CONTRACT_JSON: &str = include_str!("../../docs/contract.json");

/// Names → unit (`None`: no unit, e.g. an Integer or Enumeration) for one role.
type Names = BTreeMap<String, Option<String>>;

/// The variables the contract asks of one model, by role.
#[derive(Deserialize)]
#[serde(rename_all = "camelCase", deny_unknown_fields)]
struct ModelContract {
    inputs: Names,
    outputs: Names,
    parameters: Names,
    calculated_parameters: Names,
    /// Outputs and inputs a model may leave out (the extensions of `docs/contract.md`).
    #[serde(default)]
    optional_outputs: Names,
    #[serde(default)]
    optional_inputs: Names,
}

/// `contract.json`: the two models, the non-Real types, the enumerations' items.
#[derive(Deserialize)]
pub struct Contract {
    types: BTreeMap<String, String>,
    enumerations: BTreeMap<String, Vec<String>>,
    /// By modelIdentifier: every other key of the file.
    #[serde(flatten)]
    models: BTreeMap<String, ModelContract>,
}

/// One declared variable: causality, type element, unit, declared type.
struct Declared {
    causality: String,
    kind: String,
    unit: Option<String>,
    declared_type: Option<String>,
}

/// One declared simple type: unit and enumeration items.
struct SimpleType {
    unit: Option<String>,
    items: Vec<String>,
}

const TYPES: [&str; 5] = ["Real", "Integer", "Boolean", "String", "Enumeration"];
/// FMI 3.0's declared types of the variables above.
const TYPES3_DECLARED: [&str; 2] = ["Float64Type", "EnumerationType"];
/// FMI 3.0's variable elements and the FMI 2.0 type each stands for.
const TYPES3: [(&str, &str); 5] = [
    ("Float64", "Real"),
    ("Int32", "Integer"),
    ("Boolean", "Boolean"),
    ("String", "String"),
    ("Enumeration", "Enumeration"),
];

impl Contract {
    /// The repository's contract.
    pub fn ours() -> Result<Contract, Error> {
        serde_json::from_str(CONTRACT_JSON).map_err(Error::ContractJson)
    }

    /// Every breach of the contract by the FMU at `path` (empty: it honours the contract).
    pub fn check_fmu(&self, path: &Path) -> Result<Vec<String>, Error> {
        let xml = read_model_description(path)?;
        self.check_xml(&xml).map_err(|e| Error::Check {
            fmu: path.into(),
            source: Box::new(e),
        })
    }

    /// Every breach by the model described in `xml`; an error if it is no contract model.
    pub fn check_xml(&self, xml: &str) -> Result<Vec<String>, Error> {
        let doc = roxmltree::Document::parse(xml).map_err(|source| fmi_package::Error::Xml {
            what: "modelDescription.xml".into(),
            source,
        })?;
        let root = doc.root_element();
        let ident = child(root, "CoSimulation")
            .ok_or(Error::NoCoSimulation)?
            .attribute("modelIdentifier")
            .unwrap_or_default();
        let model = self
            .models
            .get(ident)
            .ok_or_else(|| Error::NotInContract(ident.into()))?;
        let (types, vars) = (simple_types(root), variables(root));
        let roles = [
            ("input", &model.inputs, false),
            ("output", &model.outputs, false),
            ("parameter", &model.parameters, false),
            ("calculatedParameter", &model.calculated_parameters, false),
            ("output", &model.optional_outputs, true),
            ("input", &model.optional_inputs, true),
        ];
        Ok(roles
            .into_iter()
            .flat_map(|(causality, names, optional)| {
                names.iter().map(move |n| (causality, n, optional))
            })
            .filter(|(_, (name, _), optional)| !optional || vars.contains_key(name.as_str()))
            .filter_map(|(causality, (name, unit), _)| {
                self.breach(ident, name, causality, unit.as_deref(), &vars, &types)
            })
            .collect())
    }

    /// What is wrong with `name` as declared, if anything.
    fn breach(
        &self,
        ident: &str,
        name: &str,
        causality: &str,
        unit: Option<&str>,
        vars: &BTreeMap<String, Declared>,
        types: &BTreeMap<String, SimpleType>,
    ) -> Option<String> {
        let Some(v) = vars.get(name) else {
            return Some(format!("{ident}: missing {causality} {name}"));
        };
        if v.causality != causality {
            return Some(format!(
                "{ident}: {name} has causality {}, the contract says {causality}",
                v.causality
            ));
        }
        let want = self.types.get(name).map_or("Real", String::as_str);
        if v.kind != want {
            return Some(format!(
                "{ident}: {name} is {}, the contract says {want}",
                v.kind
            ));
        }
        let decl = v.declared_type.as_ref().and_then(|t| types.get(t));
        let found = v.unit.clone().or_else(|| decl.and_then(|d| d.unit.clone()));
        if unit.is_some() && found.as_deref() != unit {
            return Some(format!(
                "{ident}: {name} has unit {found:?}, the contract says {:?}",
                unit.unwrap_or_default()
            ));
        }
        let items = self.enumerations.get(name)?;
        let declared = decl.map(|d| d.items.clone()).unwrap_or_default();
        (declared != *items)
            .then(|| format!("{ident}: {name} has items {declared:?}, the contract says {items:?}"))
    }
}

fn read_model_description(path: &Path) -> Result<String, Error> {
    let file = std::fs::File::open(path).map_err(|source| fmi_package::Error::Read {
        path: path.into(),
        source,
    })?;
    Ok(read_text(file, path, "modelDescription.xml")?)
}

fn child<'a>(node: roxmltree::Node<'a, 'a>, tag: &str) -> Option<roxmltree::Node<'a, 'a>> {
    node.children().find(|c| c.has_tag_name(tag))
}

/// The type element (`Real`, `Integer`, …) of a variable or a simple type.
fn type_element<'a>(node: roxmltree::Node<'a, 'a>) -> Option<roxmltree::Node<'a, 'a>> {
    node.children()
        .find(|c| TYPES.iter().any(|t| c.has_tag_name(*t)))
}

fn simple_types(root: roxmltree::Node) -> BTreeMap<String, SimpleType> {
    root.descendants()
        .filter(|n| {
            n.has_tag_name("SimpleType") || TYPES3_DECLARED.iter().any(|t| n.has_tag_name(*t))
        })
        .filter_map(|t| {
            // FMI 3.0's types hold their unit and items themselves.
            let kind = if t.has_tag_name("SimpleType") {
                type_element(t)?
            } else {
                t
            };
            let items = kind
                .children()
                .filter(|i| i.has_tag_name("Item"))
                .filter_map(|i| i.attribute("name").map(str::to_string))
                .collect();
            let unit = kind.attribute("unit").map(str::to_string);
            Some((t.attribute("name")?.to_string(), SimpleType { unit, items }))
        })
        .collect()
}

fn variables(root: roxmltree::Node) -> BTreeMap<String, Declared> {
    if root
        .attribute("fmiVersion")
        .is_some_and(|v| v.starts_with('3'))
    {
        return variables3(root);
    }
    root.descendants()
        .filter(|n| n.has_tag_name("ScalarVariable"))
        .filter_map(|v| {
            let kind = type_element(v);
            let name = kind.map_or("none", |k| k.tag_name().name());
            Some((v.attribute("name")?.to_string(), declared(v, kind, name)))
        })
        .collect()
}

/// A variable's causality, type name, unit and declared type; `kind` holds the last two.
fn declared(v: roxmltree::Node, kind: Option<roxmltree::Node>, type_name: &str) -> Declared {
    Declared {
        causality: v.attribute("causality").unwrap_or("local").to_string(),
        kind: type_name.to_string(),
        unit: kind.and_then(|k| k.attribute("unit")).map(str::to_string),
        declared_type: kind
            .and_then(|k| k.attribute("declaredType"))
            .map(str::to_string),
    }
}

/// FMI 3.0: each variable is its type's element; an array stands for its elements `name[i]`.
fn variables3(root: roxmltree::Node) -> BTreeMap<String, Declared> {
    let Some(list) = child(root, "ModelVariables") else {
        return BTreeMap::new();
    };
    let mut out = BTreeMap::new();
    for v in list.children().filter(|n| n.is_element()) {
        let Some(name) = v.attribute("name") else {
            continue;
        };
        let tag = v.tag_name().name();
        let ty = TYPES3
            .iter()
            .find(|(t, _)| *t == tag)
            .map_or(tag, |(_, t)| *t);
        let size: Option<usize> = child(v, "Dimension")
            .and_then(|d| d.attribute("start"))
            .and_then(|s| s.parse().ok());
        match size {
            None => {
                out.insert(name.to_string(), declared(v, Some(v), ty));
            }
            Some(n) => {
                for i in 1..=n {
                    out.insert(format!("{name}[{i}]"), declared(v, Some(v), ty));
                }
            }
        }
    }
    out
}
