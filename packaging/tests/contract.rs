//! The contract check: it passes the project's contract FMUs, names every kind of breach, and
//! the repository's copy of the contract equals the team's reference copy where one exists.

use fmus::Role;
use packaging::contract::Contract;
use std::path::PathBuf;

fn contract_fmus() -> Vec<fmus::Fmu> {
    fmus::all()
        .into_iter()
        .filter(|f| f.role == Role::Contract)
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
    let e = Contract::ours().unwrap().check_xml(&xml).unwrap_err();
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

#[test]
fn the_repository_copy_equals_the_reference_contract() {
    let spec = reference_spec();
    let Ok(reference) = std::fs::read_to_string(spec.join("contract.json")) else {
        println!(
            "skipped: no reference contract at {} (a user's clone has none; docs/contract.json is the contract)",
            spec.display()
        );
        return;
    };
    assert_eq!(
        packaging::contract::CONTRACT_JSON,
        reference,
        "docs/contract.json has drifted"
    );
    let text = std::fs::read_to_string(spec.join("interface.md")).unwrap();
    let ours = std::fs::read_to_string(repo().join("docs/contract.md")).unwrap();
    let body = ours
        .split_once("\n---\n\n")
        .expect("the note, a rule, then the text")
        .1;
    assert_eq!(body, text, "docs/contract.md has drifted from interface.md");
}
