//! The system files' structure, from the FMUs' declarations.

use super::*;

fn system(source: Option<&'static ModelInfo>, actuator: &'static ModelInfo) -> System {
    let parts = Parts {
        name: "S",
        source,
        actuator,
        arm: fmus::arm::info(),
        stop_time: 10.0,
        version: Version::Fmi2,
    };
    System::new(parts, 34.5).unwrap()
}

fn contract_system() -> System {
    system(None, fmus::actuator::info())
}

fn closed_system() -> System {
    let schedule = fmus::valve_schedule::info();
    system(Some(schedule), fmus::actuator::info())
}

fn connections(s: &System) -> Vec<String> {
    let mut got: Vec<String> = s
        .connections
        .iter()
        .map(|c| {
            format!(
                "{}.{} -> {}.{}",
                c.from.unwrap_or("system"),
                c.from_connector,
                c.to,
                c.to_connector
            )
        })
        .collect();
    got.sort();
    got
}

/// The connections of the contract's "The system" and of its force law (docs/contract.md),
/// written out by hand.
#[test]
fn the_connections_are_the_contracts() {
    let got = connections(&contract_system());
    let law = [
        "stiffness",
        "damping",
        "dampingBand",
        "farDamping",
        "rate",
        "time",
        "position",
        "velocity",
    ]
    .map(|n| format!("actuator.forceLaw.{n} -> arm.forceLaw.{n}"));
    let mut want = vec![
        "actuator.rod.force -> arm.rod.force",
        "arm.piston.position -> actuator.piston.position",
        "arm.piston.velocity -> actuator.piston.velocity",
        "arm.piston.effectiveMass -> actuator.piston.effectiveMass",
        "arm.piston.freeAcceleration -> actuator.piston.freeAcceleration",
        "system.valveCommand -> actuator.valve.command",
    ];
    want.extend(law.iter().map(String::as_str));
    want.sort();
    assert_eq!(got, want);
}

/// With the schedule the valve command comes from it: the system has no input left.
#[test]
fn the_closed_system_joins_every_connection_between_two_components() {
    let closed = closed_system();
    assert!(closed.inputs().is_empty());
    assert!(closed.connections.iter().all(|c| c.from.is_some()));
    let mut want: Vec<String> = connections(&contract_system())
        .into_iter()
        .filter(|c| !c.starts_with("system."))
        .chain(["schedule.valve.command -> actuator.valve.command".into()])
        .collect();
    want.sort();
    assert_eq!(connections(&closed), want);
    let ssd = closed.ssd().unwrap();
    let doc = roxmltree::Document::parse(&ssd).unwrap();
    let system = doc
        .descendants()
        .find(|n| n.has_tag_name("System"))
        .unwrap();
    let first = system.first_element_child().unwrap();
    assert_eq!(
        first.tag_name().name(),
        "Elements",
        "no empty ssd:Connectors"
    );
    let experiment = doc
        .descendants()
        .find(|n| n.has_tag_name("DefaultExperiment"))
        .unwrap();
    assert_eq!(experiment.attribute("stopTime"), Some("10.0"));
    let algorithm = experiment
        .descendants()
        .find(|n| n.has_tag_name("FixedStepAlgorithm"))
        .unwrap();
    assert_eq!(algorithm.attribute("baseStepSize"), Some("1e-3"));
}

/// OMSimulator reads the system type from its annotation, the last child of `ssd:System`.
#[test]
fn the_system_ends_with_the_openmodelica_annotation() {
    for s in [contract_system(), closed_system()] {
        let ssd = s.ssd().unwrap();
        let doc = roxmltree::Document::parse(&ssd).unwrap();
        let system = doc
            .descendants()
            .find(|n| n.has_tag_name("System"))
            .unwrap();
        let last = system.last_element_child().unwrap();
        assert_eq!(last.tag_name().name(), "Annotations");
        let annotation = last.first_element_child().unwrap();
        assert_eq!(annotation.attribute("type"), Some("org.openmodelica"));
        let master = annotation
            .descendants()
            .find(|n| n.has_tag_name("FixedStepMaster"))
            .unwrap();
        assert_eq!(master.attribute("description"), Some("oms-ma"));
        assert_eq!(master.attribute("stepSize"), Some("1e-3"));
        assert_eq!(master.attribute("relativeTolerance"), Some("1e-4"));
    }
}

#[test]
fn an_input_fed_by_two_components_is_refused() {
    let parts = Parts {
        name: "S",
        source: Some(fmus::actuator::info()),
        actuator: fmus::actuator::info(),
        arm: fmus::arm::info(),
        stop_time: 1.0,
        version: Version::Fmi2,
    };
    let e = System::new(parts, 0.0).err().unwrap().to_string();
    assert!(e.contains("arm.rod.force"), "{e}");
}

#[test]
fn the_stroke_is_bound_equal_in_both_and_the_initial_force_to_the_static_force() {
    let s = contract_system();
    let of = |c: &str, p: &str| {
        s.bindings
            .iter()
            .find(|b| b.component == c && b.parameter == p)
            .map(|b| b.value)
    };
    assert_eq!(of(ACTUATOR, "cylinder.stroke"), Some(0.102));
    assert_eq!(of(ARM, "cylinder.stroke"), Some(0.102));
    assert_eq!(of(ACTUATOR, "initial.force"), Some(34.5));
    assert_eq!(s.bindings.len(), 3);
}

#[test]
fn the_swap_in_shares_the_arm_side_unchanged() {
    let swap = system(None, fmus::spring_damper::info());
    let arm_side = |s: &System| -> Vec<String> {
        s.connections
            .iter()
            .filter(|c| c.to == ARM || c.from == Some(ARM))
            .map(|c| format!("{:?}", c))
            .collect()
    };
    assert_eq!(arm_side(&swap), arm_side(&contract_system()));
}

#[test]
fn differing_defaults_of_a_shared_parameter_are_refused() {
    assert_eq!(shared_value("x", Some(1.0), Some(1.0)).unwrap(), 1.0);
    let e = shared_value("cylinder.stroke", Some(0.1), Some(0.2))
        .unwrap_err()
        .to_string();
    assert!(e.contains("cylinder.stroke"), "{e}");
    assert!(shared_value("x", Some(1.0), None).is_err());
}

#[test]
fn system_connector_names_have_no_dots() {
    assert_eq!(system_name("valve.command"), "valveCommand");
    assert_eq!(system_name("a.b[2]"), "aB2");
}

#[test]
fn every_connector_unit_is_declared() {
    let ssd = contract_system().ssd().unwrap();
    let doc = roxmltree::Document::parse(&ssd).unwrap();
    let declared: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("Unit"))
        .filter_map(|n| n.attribute("name"))
        .collect();
    let used: Vec<&str> = doc
        .descendants()
        .filter(|n| n.has_tag_name("Real"))
        .filter_map(|n| n.attribute("unit"))
        .collect();
    assert!(!used.is_empty());
    assert!(used.iter().all(|u| declared.contains(u)), "{used:?}");
    assert!(ssd.contains(r#"<ssd:Connector name="rod.force" kind="output"><ssc:Real unit="N"/>"#));
}

#[test]
fn a_unit_states_its_factor_and_offset_unless_1_and_0() {
    let unit = |base, factor, offset| fmi_export::Unit {
        name: "u",
        base,
        factor,
        offset,
    };
    assert_eq!(
        ssc_unit(&unit(&[("kg", 1), ("m", 1), ("s", -2)], 1.0, 0.0)),
        "    <ssc:Unit name=\"u\"><ssc:BaseUnit kg=\"1\" m=\"1\" s=\"-2\"/></ssc:Unit>\n"
    );
    assert_eq!(
        ssc_unit(&unit(&[("K", 1)], 1.0, 273.15)),
        "    <ssc:Unit name=\"u\"><ssc:BaseUnit K=\"1\" offset=\"273.15\"/></ssc:Unit>\n"
    );
    assert_eq!(
        ssc_unit(&unit(&[("s", -1), ("mol", 1)], 1e-3, 0.0)),
        "    <ssc:Unit name=\"u\"><ssc:BaseUnit s=\"-1\" mol=\"1\" factor=\"0.001\"/></ssc:Unit>\n"
    );
}

/// The diagram as a person would draw it: every element in a row in the system's order (the
/// signal source, the actuator, the arm), none overlapping or flipped; every connector placed, inputs on the left edge and outputs on the right.
#[test]
fn the_elements_stand_in_a_row_with_inputs_left_and_outputs_right() {
    let ssd = closed_system().ssd().unwrap();
    let doc = roxmltree::Document::parse(&ssd).unwrap();
    let number = |n: roxmltree::Node, a: &str| n.attribute(a).unwrap().parse::<f64>().unwrap();
    let boxes: Vec<(String, [f64; 4])> = doc
        .descendants()
        .filter(|n| n.has_tag_name("Component"))
        .map(|c| {
            let g = c
                .children()
                .find(|n| n.has_tag_name("ElementGeometry"))
                .expect("every element placed");
            let corners = ["x1", "y1", "x2", "y2"].map(|a| number(g, a));
            (c.attribute("name").unwrap().to_string(), corners)
        })
        .collect();
    let names: Vec<&str> = boxes.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["schedule", "actuator", "arm"]);
    for pair in boxes.windows(2) {
        assert!(
            pair[0].1[2] < pair[1].1[0],
            "{} overlaps {}",
            pair[0].0,
            pair[1].0
        );
    }
    assert!(
        boxes.iter().all(|(_, b)| b[0] < b[2] && b[1] < b[3]),
        "unflipped"
    );
    for c in doc.descendants().filter(|n| n.has_tag_name("Connector")) {
        let g = c
            .children()
            .find(|n| n.has_tag_name("ConnectorGeometry"))
            .expect("every connector placed");
        let (x, y) = (number(g, "x"), number(g, "y"));
        let side = match c.attribute("kind") {
            Some("input" | "parameter") => 0.0,
            _ => 1.0,
        };
        assert!(x == side && 0.0 < y && y < 1.0, "{:?}", c.attribute("name"));
    }
}
