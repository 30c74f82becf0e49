//! One source of truth: each packaged modelDescription.xml agrees with the variable table the
//! FMI layer uses (names, value references, types, causality, start values), its GUID is the
//! library's, ModelStructure lists exactly what the standard wants, and the GUID changes with the
//! interface and only with it. Both descriptions state the package's version, authors and licence.

use fmi_export::{Causality, VarType};
use fmi_export_build as generator;

/// The FMI 3.0 description and the FMI 3.0 table agree: the token is the GUID, each variable
/// (after `time`) is the table's in order, with its value reference, its array's length and a
/// start value per element equal to the scalars' start values.
#[test]
fn the_fmi3_xml_and_the_fmi3_table_agree() {
    for fmu in fmus::all() {
        let info = fmu.info;
        let doc = roxmltree::Document::parse(info.model_description_fmi3).expect("well-formed XML");
        let root = doc.root_element();
        assert_eq!(root.attribute("instantiationToken"), Some(info.guid));
        let list = root
            .children()
            .find(|n| n.has_tag_name("ModelVariables"))
            .unwrap();
        let vars: Vec<_> = list.children().filter(|n| n.is_element()).collect();
        assert_eq!(vars[0].attribute("causality"), Some("independent"));
        let time = info.fmi3_time_vr.to_string();
        assert_eq!(vars[0].attribute("valueReference"), Some(time.as_str()));
        assert_eq!(vars.len() - 1, info.fmi3_variables.len());
        for (node, v) in vars[1..].iter().zip(info.fmi3_variables) {
            assert_eq!(node.attribute("name"), Some(v.name));
            let vr = v.vr.to_string();
            assert_eq!(node.attribute("valueReference"), Some(vr.as_str()));
            let size = node.children().find(|c| c.has_tag_name("Dimension"));
            let size = size
                .and_then(|d| d.attribute("start"))
                .map(|s| s.parse().unwrap());
            assert_eq!(size, v.size, "{}", v.name);
            let Some(start) = node.attribute("start") else {
                continue;
            };
            let starts: Vec<f64> = start
                .split(' ')
                .map(|s| match s {
                    "true" | "false" => f64::from(u8::from(s == "true")),
                    _ => s.parse().unwrap(),
                })
                .collect();
            let scalars: Vec<f64> = v
                .scalars()
                .map(|k| info.variables[k as usize].start.unwrap())
                .collect();
            assert_eq!(starts, scalars, "{}", v.name);
        }
    }
}

/// FMI 3.0 value references are positions in `ModelVariables` (1-based, `time` first), so every
/// reference of the ModelStructure (an unknown's `valueReference`, each of its `dependencies`)
/// names the same variable read either way: as the standard's value reference, or as FMI 2.0's
/// 1-based index into the variable list (OMSimulator 3.0.0 reads it so). The outputs are listed
/// in the order of `ModelVariables`, and each dependency is an input or a parameter.
#[test]
fn the_fmi3_value_references_are_the_positions_in_model_variables() {
    for fmu in fmus::all().into_iter().filter(|f| f.fmi3) {
        let doc = roxmltree::Document::parse(fmu.info.model_description_fmi3).unwrap();
        let root = doc.root_element();
        let child = |name: &str| root.children().find(|n| n.has_tag_name(name)).unwrap();
        let vars: Vec<_> = child("ModelVariables")
            .children()
            .filter(|n| n.is_element())
            .collect();
        for (position, node) in (1..).zip(&vars) {
            let vr = node.attribute("valueReference").unwrap();
            assert_eq!(vr, position.to_string(), "{:?}", node.attribute("name"));
        }
        let at = |vr: &str| vars[vr.parse::<usize>().unwrap() - 1];
        let causality = |vr: &str| at(vr).attribute("causality").unwrap_or("local");
        let structure: Vec<_> = child("ModelStructure")
            .children()
            .filter(|n| n.is_element())
            .collect();
        let outputs: Vec<&str> = vars
            .iter()
            .filter(|n| n.attribute("causality") == Some("output"))
            .map(|n| n.attribute("valueReference").unwrap())
            .collect();
        let listed: Vec<&str> = structure
            .iter()
            .filter(|n| n.has_tag_name("Output"))
            .map(|n| n.attribute("valueReference").unwrap())
            .collect();
        assert_eq!(
            listed, outputs,
            "{}: Outputs in ModelVariables' order",
            fmu.package
        );
        for unknown in structure {
            let vr = unknown.attribute("valueReference").unwrap();
            assert!(
                matches!(causality(vr), "output" | "calculatedParameter"),
                "{vr}"
            );
            for d in unknown
                .attribute("dependencies")
                .unwrap()
                .split_whitespace()
            {
                assert!(
                    matches!(causality(d), "input" | "parameter"),
                    "{}: {vr} depends on {d}, a {}",
                    fmu.package,
                    causality(d)
                );
            }
        }
    }
}

#[test]
fn the_xml_and_the_variable_table_agree() {
    for fmu in fmus::all() {
        let info = fmu.info;
        let doc = roxmltree::Document::parse(info.model_description).expect("well-formed XML");
        let root = doc.root_element();
        assert_eq!(root.attribute("guid"), Some(info.guid));
        let vars: Vec<_> = root
            .descendants()
            .filter(|n| n.has_tag_name("ScalarVariable"))
            .collect();
        assert_eq!(vars.len(), info.variables.len());
        for (node, v) in vars.iter().zip(info.variables) {
            assert_eq!(node.attribute("name"), Some(v.name));
            assert_eq!(
                node.attribute("valueReference"),
                Some(v.vr.to_string().as_str())
            );
            let causality = format!("{:?}", v.causality);
            assert!(node
                .attribute("causality")
                .unwrap()
                .eq_ignore_ascii_case(&causality));
            let kind = node.children().find(|c| c.is_element()).unwrap();
            assert_eq!(kind.tag_name().name(), format!("{:?}", v.ty));
            let start = kind.attribute("start").map(|s| match v.ty {
                VarType::Boolean => f64::from(u8::from(s == "true")),
                _ => s.parse::<f64>().unwrap(),
            });
            assert_eq!(start, v.start, "{}", v.name);
        }
        let index = |name: &str| {
            (vars
                .iter()
                .position(|n| n.attribute("name") == Some(name))
                .unwrap()
                + 1)
            .to_string()
        };
        let listed = |section: &str| -> Vec<String> {
            let s = root
                .descendants()
                .find(|n| n.has_tag_name(section))
                .unwrap();
            s.children()
                .filter(|c| c.is_element())
                .map(|c| c.attribute("index").unwrap().to_string())
                .collect()
        };
        let of = |pred: &dyn Fn(Causality) -> bool| -> Vec<String> {
            info.variables
                .iter()
                .filter(|v| pred(v.causality))
                .map(|v| index(v.name))
                .collect()
        };
        assert_eq!(listed("Outputs"), of(&|c| c == Causality::Output));
        assert_eq!(
            listed("InitialUnknowns"),
            of(&|c| matches!(c, Causality::Output | Causality::CalculatedParameter))
        );
    }
}

fn spec(name: &str) -> generator::Spec {
    let text = std::fs::read_to_string(format!(
        "{}/../modelDescription/{name}.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    toml::from_str(&text).unwrap()
}

/// The package as this crate's Cargo.toml states it (the workspace's, as for the build script).
fn package() -> generator::Package {
    let (name, version) = (env!("CARGO_PKG_NAME"), env!("CARGO_PKG_VERSION"));
    let (authors, license) = (env!("CARGO_PKG_AUTHORS"), env!("CARGO_PKG_LICENSE"));
    generator::Package::from_cargo(name, version, authors, license).unwrap()
}

fn guid(s: &generator::Spec) -> String {
    guid_of(s, &package())
}

fn guid_of(s: &generator::Spec, package: &generator::Package) -> String {
    let xml = generator::generate(s, package).unwrap().xml;
    let start = xml.find("guid=\"").unwrap() + 6;
    xml[start..start + 38].to_string()
}

#[test]
fn the_guid_follows_the_interface_and_nothing_else() {
    for fmu in fmus::all() {
        let original = spec(fmu.info.name);
        assert_eq!(
            guid(&original),
            fmu.info.guid,
            "the build used this declaration"
        );
        let mut words = spec(fmu.info.name);
        words.description.push_str(" (reworded)");
        words.variables[0].description.push_str(" (reworded)");
        assert_eq!(
            guid(&words),
            fmu.info.guid,
            "descriptions are not the interface"
        );
        let mut next = package();
        next.version.push_str("-next");
        next.authors.push("Someone Else".into());
        assert_eq!(
            guid_of(&original, &next),
            fmu.info.guid,
            "the version and the authors are not the interface"
        );
        let mut unit = spec(fmu.info.name);
        let real = unit
            .variables
            .iter_mut()
            .find(|v| v.unit.is_some())
            .unwrap();
        let other = if real.unit.as_deref() == Some("m") {
            "m2"
        } else {
            "m"
        };
        real.unit = Some(other.into());
        assert_ne!(guid(&unit), fmu.info.guid);
        let mut start = spec(fmu.info.name);
        let p = start
            .variables
            .iter_mut()
            .find(|v| v.causality == "parameter" && v.ty.is_none())
            .unwrap();
        let value = toml::Value::Float(12.5);
        p.start = Some(match p.size {
            Some(n) => toml::Value::Array(vec![value; n]),
            None => value,
        });
        assert_ne!(guid(&start), fmu.info.guid);
        let mut initial = spec(fmu.info.name);
        let first_input = initial.variables.iter().find(|v| v.causality == "input");
        if let Some(input) = first_input.map(|v| v.name.clone()) {
            initial.initial_inputs = match initial.initial_inputs.is_empty() {
                true => vec![input],
                false => vec![],
            };
            assert_ne!(
                guid(&initial),
                fmu.info.guid,
                "initialInputs are the interface"
            );
        }
        let mut fewer = spec(fmu.info.name);
        let last = fewer
            .variables
            .iter()
            .rposition(|v| v.causality == "parameter");
        fewer.variables.remove(last.expect("a parameter"));
        assert_ne!(guid(&fewer), fmu.info.guid);
    }
}

#[test]
fn a_bad_declaration_is_refused() {
    let mut s = spec("PneumaticActuator");
    s.variables[0].start = None;
    assert!(generator::generate(&s, &package())
        .unwrap_err()
        .to_string()
        .contains("needs a start"));
    let mut s = spec("PneumaticActuator");
    s.variables[0].unit = Some("furlong".into());
    assert!(generator::generate(&s, &package()).is_err());
    let mut s = spec("PneumaticActuator");
    let out = s
        .variables
        .iter_mut()
        .find(|v| v.causality == "output")
        .unwrap();
    out.depends_on = vec!["rod.force".into()];
    assert!(generator::generate(&s, &package())
        .unwrap_err()
        .to_string()
        .contains("not an input"));
    let mut s = spec("PneumaticActuator");
    s.initial_inputs = vec!["rod.force".into()];
    assert!(generator::generate(&s, &package())
        .unwrap_err()
        .to_string()
        .contains("initialInputs"));
}

/// Both descriptions and the documentation state the version, authors and licence of the
/// workspace's Cargo.toml, the copyright holders as LICENSE names them; no build time.
#[test]
fn each_fmu_states_its_version_authors_and_licence() {
    let license = include_str!("../../LICENSE");
    let holders = license
        .lines()
        .find(|l| l.starts_with("Copyright"))
        .unwrap();
    assert!(license.starts_with(&format!("{} License", env!("CARGO_PKG_LICENSE"))));
    for fmu in fmus::all() {
        let info = fmu.info;
        for xml in [info.model_description, info.model_description_fmi3] {
            let doc = roxmltree::Document::parse(xml).unwrap();
            let root = doc.root_element();
            let attr = |name| root.attribute(name).unwrap_or_default();
            assert_eq!(attr("version"), env!("CARGO_PKG_VERSION"), "{}", info.name);
            assert_eq!(attr("author"), env!("CARGO_PKG_AUTHORS"), "{}", info.name);
            assert_eq!(attr("copyright"), holders, "{}", info.name);
            assert_eq!(attr("license"), env!("CARGO_PKG_LICENSE"), "{}", info.name);
            assert_eq!(root.attribute("generationDateAndTime"), None);
        }
        let stated = format!("Version {}, by ", env!("CARGO_PKG_VERSION"));
        assert!(info.documentation.contains(&stated), "{}", info.name);
        assert!(info.documentation.contains(holders), "{}", info.name);
    }
}
