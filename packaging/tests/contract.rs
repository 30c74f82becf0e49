//! The contract check: it passes the project's contract FMUs, names every kind of breach, and
//! the repository's copy of the contract equals the team's reference copy where one exists.

use packaging::contract::Contract;
use packaging::Role;
use std::path::{Path, PathBuf};

/// The FMUs the root manifest lists as the contract's, with their declarations.
fn contract_fmus() -> Vec<fmus::Fmu> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap();
    let meta = fmi_package::cargo::metadata(root).unwrap();
    let listed = packaging::listed(&meta).unwrap();
    let contract = listed.iter().filter(|l| l.role == Role::Contract);
    let package = |l: &packaging::Listed| fmus::all().into_iter().find(|f| f.package == l.package);
    contract
        .map(|l| package(l).expect("a contract FMU of fmus"))
        .collect()
}

fn description(name: &str) -> &'static str {
    contract_fmus()
        .into_iter()
        .find(|f| f.info.name == name)
        .expect("a contract FMU")
        .info
        .model_description
}

fn breaches(xml: &str) -> Vec<String> {
    Contract::ours().unwrap().check_xml(xml).unwrap()
}

#[test]
fn the_contract_fmus_honour_the_contract() {
    for fmu in contract_fmus() {
        assert_eq!(
            breaches(fmu.info.model_description),
            Vec::<String>::new(),
            "{}",
            fmu.info.name
        );
    }
}

/// The FMI 3.0 descriptions too: arrays stand for the contract's `name[i]`, units come from the
/// declared types.
#[test]
fn the_fmi3_descriptions_honour_the_contract() {
    for fmu in contract_fmus() {
        let xml = fmu.info.model_description_fmi3;
        assert_eq!(breaches(xml), Vec::<String>::new(), "{}", fmu.info.name);
    }
}

/// An FMI 3.0 array one element short breaches the contract at the missing element, and a unit
/// changed in a declared type is found at every variable of that type.
#[test]
fn fmi3_arrays_and_declared_units_are_checked() {
    let xml = contract_fmus()[1].info.model_description_fmi3;
    assert!(xml.contains("name=\"strain\""));
    let short = xml.replacen("<Dimension start=\"8\"/>", "<Dimension start=\"7\"/>", 2);
    assert_eq!(
        breaches(&short),
        [
            "FlexibleArm: missing output arm.q[8]",
            "FlexibleArm: missing output strain[8]"
        ]
    );
    let unit = xml.replace(
        "<Float64Type name=\"Hz\" unit=\"Hz\"/>",
        "<Float64Type name=\"Hz\" unit=\"1/s\"/>",
    );
    let found = breaches(&unit);
    assert_eq!(found.len(), 8, "{found:?}");
    assert!(
        found[0].contains("arm.naturalFrequency[1] has unit Some(\"1/s\")"),
        "{found:?}"
    );
}

#[test]
fn a_renamed_variable_is_missing() {
    let xml = description("FlexibleArm").replace("name=\"base.angle\"", "name=\"base.theta\"");
    assert_eq!(breaches(&xml), ["FlexibleArm: missing output base.angle"]);
}

#[test]
fn a_wrong_causality_unit_or_type_is_named() {
    let xml = description("PneumaticActuator");
    let line = xml
        .lines()
        .find(|l| l.contains("name=\"rod.force\""))
        .unwrap();
    let parameter = xml.replace(
        line,
        &line.replace("causality=\"output\"", "causality=\"local\""),
    );
    assert!(
        breaches(&parameter)[0].contains("rod.force has causality local"),
        "{:?}",
        breaches(&parameter)
    );
    let arm = description("FlexibleArm");
    let modes = arm.replace("<Integer", "<Real");
    assert!(breaches(&modes)
        .iter()
        .any(|b| b.contains("arm.modes is Real, the contract says Integer")));
}

#[test]
fn a_wrong_unit_is_named() {
    let xml = description("PneumaticActuator").replace("unit=\"Pa\"", "unit=\"bar\"");
    let b = breaches(&xml);
    assert!(
        b.iter()
            .any(|b| b.contains("supply.pressure has unit Some(\"bar\")")),
        "{b:?}"
    );
}

#[test]
fn enumeration_items_must_match_in_order() {
    let xml = description("FlexibleArm").replace("name=\"pinnedFree\"", "name=\"pinned\"");
    let b = breaches(&xml);
    assert!(
        b.iter().any(|b| b.contains("arm.modeFamily has items")),
        "{b:?}"
    );
}

#[test]
fn a_model_outside_the_contract_is_an_error() {
    let xml = description("FlexibleArm").replace(
        "modelIdentifier=\"FlexibleArm\"",
        "modelIdentifier=\"Other\"",
    );
    let e = Contract::ours()
        .unwrap()
        .check_xml(&xml)
        .unwrap_err()
        .to_string();
    assert!(e.contains("\"Other\" is not in the contract"), "{e}");
}

/// The team's reference copy of the contract: `shared/spec/` beside the repository, or
/// `$FLEXARM_SHARED/spec`. A user's clone has none.
fn reference_spec() -> PathBuf {
    std::env::var_os("FLEXARM_SHARED")
        .map(PathBuf::from)
        .unwrap_or_else(|| repo().join("../shared"))
        .join("spec")
}

fn repo() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Every name of the team's reference contract is still in ours, in the same role with the same
/// unit (ours may add: the rod force law), and its text is still ours word for word, the
/// extensions after it.
#[test]
fn the_repository_copy_extends_the_reference_contract() {
    let spec = reference_spec();
    let Ok(reference) = std::fs::read_to_string(spec.join("contract.json")) else {
        println!(
            "skipped: no reference contract at {} (a user's clone has none; docs/contract.json is the contract)",
            spec.display()
        );
        return;
    };
    let parse = |text: &str| -> serde_json::Value { serde_json::from_str(text).unwrap() };
    let (reference, ours) = (parse(&reference), parse(packaging::contract::CONTRACT_JSON));
    assert_eq!(missing(&reference, &ours, ""), Vec::<String>::new());
    let text = std::fs::read_to_string(spec.join("interface.md")).unwrap();
    let ours = std::fs::read_to_string(repo().join("docs/contract.md")).unwrap();
    let body = ours
        .split_once("\n---\n\n")
        .expect("the note, a rule, then the text")
        .1;
    assert!(
        body.starts_with(&text),
        "docs/contract.md no longer holds interface.md word for word"
    );
}

/// The paths of `reference` that `ours` lacks or gives another value (objects may add keys).
fn missing(reference: &serde_json::Value, ours: &serde_json::Value, at: &str) -> Vec<String> {
    match (reference, ours) {
        (serde_json::Value::Object(r), serde_json::Value::Object(o)) => r
            .iter()
            .flat_map(|(k, v)| match o.get(k) {
                Some(ov) => missing(v, ov, &format!("{at}/{k}")),
                None => vec![format!("{at}/{k}")],
            })
            .collect(),
        (r, o) if r == o => vec![],
        (r, o) => vec![format!("{at}: {r} became {o}")],
    }
}

#[test]
fn the_subset_check_finds_a_lost_name_and_a_changed_unit() {
    let reference = serde_json::json!({"A": {"outputs": {"x": "m", "y": "N"}}});
    let ours = serde_json::json!({"A": {"outputs": {"x": "mm", "z": "s"}, "inputs": {}}});
    assert_eq!(
        missing(&reference, &ours, ""),
        ["/A/outputs/x: \"m\" became \"mm\"", "/A/outputs/y"]
    );
}

/// The force law's ports are optional: an arm without them honours the contract, one that
/// declares them with another unit does not.
#[test]
fn the_force_law_ports_are_optional_but_checked_where_declared() {
    let arm = description("FlexibleArm");
    let renamed = arm.replace("name=\"forceLaw.stiffness\"", "name=\"other.k\"");
    assert_eq!(breaches(&renamed), Vec::<String>::new());
    let at = arm.find("name=\"forceLaw.stiffness\"").unwrap();
    let (head, tail) = arm.split_at(at);
    let reunit = format!("{head}{}", tail.replacen("unit=\"N/m\"", "unit=\"N\"", 1));
    assert_eq!(
        breaches(&reunit),
        ["FlexibleArm: forceLaw.stiffness has unit Some(\"N\"), the contract says \"N/m\""]
    );
}
