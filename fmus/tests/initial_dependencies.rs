//! ModelStructure/InitialUnknowns tells an importer which inputs each initial unknown depends on
//! in Initialization Mode (OMSimulator builds its initialization order from it: an unknown that
//! seems to depend on an input it never reads turns every connection into an algebraic loop).
//! Checked against each model itself: initialized again with one input changed, every initial
//! unknown that moves must list that input among its dependencies.

use fmi_export::{Causality, Model, ModelInfo, Values};

/// The dependencies of each InitialUnknown (by variable name), as the packaged XML lists them.
fn declared(info: &ModelInfo) -> Vec<(String, Vec<String>)> {
    let doc = roxmltree::Document::parse(info.model_description).unwrap();
    let name = |index: &str| {
        let i: usize = index.parse().unwrap();
        info.variables[i - 1].name.to_string()
    };
    let section = doc
        .descendants()
        .find(|n| n.has_tag_name("InitialUnknowns"))
        .unwrap();
    section
        .children()
        .filter(|n| n.is_element())
        .map(|n| {
            let deps = n
                .attribute("dependencies")
                .expect("dependencies written out")
                .split_whitespace()
                .map(name)
                .collect();
            (name(n.attribute("index").unwrap()), deps)
        })
        .collect()
}

fn initial_values<M: Model>(change: Option<(u32, f64)>) -> Values {
    let mut values = Values::from_starts(M::info());
    if let Some((vr, delta)) = change {
        values.set(vr, values.get(vr) + delta);
    }
    M::initialize(&mut values, &fmi_export::Context::detached(0.0)).expect("initializes");
    values
}

fn check<M: Model>() {
    let info = M::info();
    let unknowns = declared(info);
    assert!(!unknowns.is_empty());
    let base = initial_values::<M>(None);
    let inputs = info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Input);
    let mut moved = 0;
    for input in inputs {
        let delta = 1e-3 * input.start.unwrap_or(0.0).abs().max(1.0);
        let changed = initial_values::<M>(Some((input.vr, delta)));
        for (unknown, deps) in &unknowns {
            let vr = info.by_name(unknown).unwrap().vr;
            if changed.get(vr) != base.get(vr) {
                moved += 1;
                assert!(
                    deps.iter().any(|d| d == input.name),
                    "{}: {unknown} moves with {} in Initialization Mode but does not list it",
                    info.name,
                    input.name
                );
            }
        }
    }
    println!("{}: {moved} (initial unknown, input) pairs move", info.name);
}

#[test]
fn the_actuators_initial_unknowns_list_the_inputs_they_read() {
    check::<fmus::actuator::PneumaticActuator>();
}

#[test]
fn the_arms_initial_unknowns_list_the_inputs_they_read() {
    check::<fmus::arm::FlexibleArmFmu>();
}

#[test]
fn the_swap_ins_and_the_sources_initial_unknowns_list_the_inputs_they_read() {
    check::<fmus::spring_damper::SpringDamper>();
    check::<fmus::valve_schedule::ValveSchedule>();
}

/// The arm's outputs that the actuator reads do not depend on rod.force at initialization either,
/// so the pair has no algebraic loop in Initialization Mode.
#[test]
fn the_arms_coupling_outputs_depend_on_no_input_at_initialization() {
    let info = fmus::arm::info();
    for (unknown, deps) in declared(info) {
        if unknown.starts_with("piston.") && unknown != "piston.acceleration" {
            assert!(!deps.iter().any(|d| d == "rod.force"), "{unknown}");
        }
    }
}
