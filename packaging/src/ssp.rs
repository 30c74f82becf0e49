//! The system file `<System>.ssp` (SSP 1.0): `SystemStructure.ssd` and the two FMUs under
//! `resources/`.
//!
//! Everything in the `.ssd` comes from the FMUs' declarations ([`ModelInfo`]):
//! - each component exposes its inputs, outputs and calculated parameters as connectors, with
//!   their units (so an importer records every output, not only the coupled ones), plus the
//!   parameters the system binds;
//! - a connection joins every output of one component to the input of the same name of the other
//!   (for the contract's FMUs: actuator `rod.force` → arm, arm `piston.position`,
//!   `piston.velocity`, `piston.effectiveMass`, `piston.freeAcceleration` → actuator);
//! - every input left unconnected becomes a system input, its name without dots
//!   (`valve.command` → `valveCommand`: OMSimulator rejects dots in system connector names);
//! - parameter bindings (inline `ParameterValues` on each component, names as in the FMU, values
//!   in the variable's own unit) keep shared values consistent: a parameter both components
//!   declare (`cylinder.stroke`) gets the same value in both, and the actuator's `initial.force`
//!   gets the arm's `rod.staticForce` at the default parameters, so the pair starts at rest.

use crate::archive::{self, Entry};
use flexarm::fmi2::{Causality, ModelInfo, VarType, Variable};
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// The component names in every system file: the actuator's slot and the arm's.
pub const ACTUATOR: &str = "actuator";
pub const ARM: &str = "arm";
/// The actuator parameter that takes the arm's `rod.staticForce`.
pub const INITIAL_FORCE: &str = "initial.force";
/// The scenario the tests run (valve +1, 0, −1, 0), s.
const STOP_TIME: f64 = 6.0;

/// One FMU instance of the system.
pub struct Component {
    pub name: &'static str,
    pub info: &'static ModelInfo,
}

/// A connection; `from: None` is a system connector.
#[derive(Debug, PartialEq)]
pub struct Connection {
    pub from: Option<&'static str>,
    pub from_connector: String,
    pub to: &'static str,
    pub to_connector: &'static str,
}

/// A parameter value bound to one component's variable.
#[derive(Debug, PartialEq)]
pub struct Binding {
    pub component: &'static str,
    pub parameter: &'static str,
    pub value: f64,
}

/// An actuator and the arm, connected and parameterized.
pub struct System {
    pub name: &'static str,
    pub components: [Component; 2],
    pub connections: Vec<Connection>,
    pub bindings: Vec<Binding>,
}

impl System {
    /// The system of `actuator` and `arm`; `static_force` is the arm's `rod.staticForce` at the
    /// parameters bound here (its defaults).
    pub fn new(
        name: &'static str,
        actuator: &'static ModelInfo,
        arm: &'static ModelInfo,
        static_force: f64,
    ) -> Result<Self, String> {
        let components = [
            Component {
                name: ACTUATOR,
                info: actuator,
            },
            Component {
                name: ARM,
                info: arm,
            },
        ];
        let connections = connections(&components);
        let bindings = bindings(&components, static_force)?;
        let system = System {
            name,
            components,
            connections,
            bindings,
        };
        system.check_names()?;
        Ok(system)
    }

    /// The system inputs: the start connectors of the connections from the system.
    pub fn inputs(&self) -> Vec<(&str, &'static Variable)> {
        self.connections
            .iter()
            .filter(|c| c.from.is_none())
            .filter_map(|c| {
                let v = self.component(c.to)?.info.by_name(c.to_connector)?;
                Some((c.from_connector.as_str(), v))
            })
            .collect()
    }

    fn component(&self, name: &str) -> Option<&Component> {
        self.components.iter().find(|c| c.name == name)
    }

    /// Names go into XML attributes unescaped: structured names only.
    fn check_names(&self) -> Result<(), String> {
        let ok = |s: &str| {
            s.chars()
                .all(|c| c.is_ascii_alphanumeric() || "._[]".contains(c))
        };
        let names = self.components.iter().flat_map(|c| {
            std::iter::once(c.info.name).chain(c.info.variables.iter().map(|v| v.name))
        });
        match names.chain([self.name]).find(|n| !ok(n)) {
            Some(bad) => Err(format!("{bad:?} is not a structured name")),
            None => Ok(()),
        }
    }

    /// `SystemStructure.ssd`.
    pub fn ssd(&self) -> Result<String, String> {
        let mut x = String::new();
        x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let _ = writeln!(
            x,
            r#"<ssd:SystemStructureDescription xmlns:ssc="{SSC}" xmlns:ssd="{SSD}" xmlns:ssv="{SSV}" version="1.0" name="{0}" generationTool="flexarm packaging">"#,
            self.name
        );
        let _ = writeln!(x, r#"  <ssd:System name="{}">"#, self.name);
        let inputs: Vec<(&str, &Variable)> = self.inputs();
        connectors(&mut x, "    ", inputs.iter().map(|&(n, v)| (n, "input", v)));
        x.push_str("    <ssd:Elements>\n");
        for c in &self.components {
            self.component_xml(&mut x, c);
        }
        x.push_str("    </ssd:Elements>\n    <ssd:Connections>\n");
        for c in &self.connections {
            let start = c
                .from
                .map(|f| format!(r#"startElement="{f}" "#))
                .unwrap_or_default();
            let _ = writeln!(
                x,
                r#"      <ssd:Connection {start}startConnector="{}" endElement="{}" endConnector="{}"/>"#,
                c.from_connector, c.to, c.to_connector
            );
        }
        x.push_str("    </ssd:Connections>\n  </ssd:System>\n");
        self.units(&mut x)?;
        let _ = writeln!(
            x,
            r#"  <ssd:DefaultExperiment startTime="0.0" stopTime="{STOP_TIME:?}"/>"#
        );
        x.push_str("</ssd:SystemStructureDescription>\n");
        Ok(x)
    }

    fn component_xml(&self, x: &mut String, c: &Component) {
        let _ = writeln!(
            x,
            r#"      <ssd:Component name="{}" type="application/x-fmu-sharedlibrary" source="{}">"#,
            c.name,
            resource(c.info)
        );
        let bound: Vec<&Binding> = self
            .bindings
            .iter()
            .filter(|b| b.component == c.name)
            .collect();
        let exposed = c.info.variables.iter().filter(|v| {
            matches!(
                v.causality,
                Causality::Input | Causality::Output | Causality::CalculatedParameter
            ) || bound.iter().any(|b| b.parameter == v.name)
        });
        connectors(
            x,
            "        ",
            exposed.map(|v| (v.name, kind(v.causality), v)),
        );
        if !bound.is_empty() {
            x.push_str("        <ssd:ParameterBindings>\n          <ssd:ParameterBinding>\n            <ssd:ParameterValues>\n");
            let _ = writeln!(
                x,
                r#"              <ssv:ParameterSet version="1.0" name="{}Parameters">"#,
                c.name
            );
            x.push_str("                <ssv:Parameters>\n");
            for b in bound {
                let _ = writeln!(
                    x,
                    r#"                  <ssv:Parameter name="{}"><ssv:Real value="{:?}"/></ssv:Parameter>"#,
                    b.parameter, b.value
                );
            }
            x.push_str("                </ssv:Parameters>\n              </ssv:ParameterSet>\n            </ssd:ParameterValues>\n          </ssd:ParameterBinding>\n        </ssd:ParameterBindings>\n");
        }
        x.push_str("      </ssd:Component>\n");
    }

    /// `ssd:Units`: every unit a connector uses, with its SI base-unit exponents.
    fn units(&self, x: &mut String) -> Result<(), String> {
        let mut units: Vec<&flexarm::fmi2::Unit> = Vec::new();
        for c in &self.components {
            for u in c.info.units {
                match units.iter().find(|w| w.name == u.name) {
                    Some(w) if w.base != u.base => {
                        return Err(format!(
                            "unit {:?}: {} and another FMU define it differently",
                            u.name, c.info.name
                        ))
                    }
                    Some(_) => {}
                    None => units.push(u),
                }
            }
        }
        units.sort_by_key(|u| u.name);
        x.push_str("  <ssd:Units>\n");
        for u in units {
            let mut attrs = String::new();
            for (name, exp) in flexarm::fmi2::Unit::BASE_NAMES.iter().zip(u.base) {
                if exp != 0 {
                    let _ = write!(attrs, r#" {name}="{exp}""#);
                }
            }
            let _ = writeln!(
                x,
                r#"    <ssc:Unit name="{}"><ssc:BaseUnit{attrs}/></ssc:Unit>"#,
                u.name
            );
        }
        x.push_str("  </ssd:Units>\n");
        Ok(())
    }

    /// Writes `path`: the `.ssd` and each component's `.fmu`, read from `fmu_file(its info)`.
    pub fn write(
        &self,
        path: &Path,
        fmu_file: impl Fn(&ModelInfo) -> PathBuf,
    ) -> Result<(), String> {
        let mut entries = vec![Entry::file("SystemStructure.ssd", self.ssd()?)];
        for c in &self.components {
            let file = fmu_file(c.info);
            let bytes = std::fs::read(&file).map_err(|e| format!("{}: {e}", file.display()))?;
            entries.push(Entry::file(resource(c.info), bytes));
        }
        archive::write_zip(path, entries)
    }
}

const SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";

fn resource(info: &ModelInfo) -> String {
    format!("resources/{}.fmu", info.name)
}

fn kind(c: Causality) -> &'static str {
    match c {
        Causality::Input => "input",
        Causality::Output => "output",
        Causality::Parameter => "parameter",
        Causality::CalculatedParameter => "calculatedParameter",
        Causality::Local => "inout",
    }
}

/// `ssd:Connectors` with each connector's type and unit.
fn connectors<'a>(
    x: &mut String,
    indent: &str,
    list: impl Iterator<Item = (&'a str, &'static str, &'a Variable)>,
) {
    let _ = writeln!(x, "{indent}<ssd:Connectors>");
    for (name, kind, v) in list {
        let ty = match (v.ty, v.unit) {
            (VarType::Real, Some(u)) => format!(r#"<ssc:Real unit="{u}"/>"#),
            (VarType::Real, None) => "<ssc:Real/>".into(),
            (VarType::Integer, _) => "<ssc:Integer/>".into(),
            (VarType::Boolean, _) => "<ssc:Boolean/>".into(),
            // The enumeration's type comes from the FMU (the standard's default).
            (VarType::Enumeration, _) => String::new(),
        };
        let _ = writeln!(
            x,
            r#"{indent}  <ssd:Connector name="{name}" kind="{kind}">{ty}</ssd:Connector>"#
        );
    }
    let _ = writeln!(x, "{indent}</ssd:Connectors>");
}

/// Every output of one component to the input of the same name of the other; the inputs left
/// over come from system inputs.
fn connections(components: &[Component; 2]) -> Vec<Connection> {
    let mut list = Vec::new();
    for from in components {
        for to in components.iter().filter(|c| c.name != from.name) {
            for out in from
                .info
                .variables
                .iter()
                .filter(|v| v.causality == Causality::Output)
            {
                if let Some(input) = to.info.by_name(out.name) {
                    if input.causality == Causality::Input {
                        list.push(Connection {
                            from: Some(from.name),
                            from_connector: out.name.into(),
                            to: to.name,
                            to_connector: input.name,
                        });
                    }
                }
            }
        }
    }
    for to in components {
        for input in to
            .info
            .variables
            .iter()
            .filter(|v| v.causality == Causality::Input)
        {
            if !list
                .iter()
                .any(|c| c.to == to.name && c.to_connector == input.name)
            {
                list.push(Connection {
                    from: None,
                    from_connector: system_name(input.name),
                    to: to.name,
                    to_connector: input.name,
                });
            }
        }
    }
    list
}

/// `valve.command` → `valveCommand`.
pub fn system_name(name: &str) -> String {
    let mut out = String::new();
    let mut upper = false;
    for c in name.chars() {
        if c.is_ascii_alphanumeric() {
            out.push(if upper { c.to_ascii_uppercase() } else { c });
            upper = false;
        } else {
            upper = true;
        }
    }
    out
}

/// The parameters both components declare, at their common default, and the actuator's
/// `initial.force` at `static_force`.
fn bindings(components: &[Component; 2], static_force: f64) -> Result<Vec<Binding>, String> {
    let [actuator, arm] = components;
    let mut list = Vec::new();
    for p in actuator
        .info
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
    {
        let Some(q) = arm.info.by_name(p.name) else {
            continue;
        };
        let value = shared_value(p.name, p.start, q.start)?;
        for c in components {
            list.push(Binding {
                component: c.name,
                parameter: if c.name == ACTUATOR { p.name } else { q.name },
                value,
            });
        }
    }
    let force = actuator
        .info
        .by_name(INITIAL_FORCE)
        .filter(|v| v.causality == Causality::Parameter)
        .ok_or_else(|| {
            format!(
                "{} declares no parameter {INITIAL_FORCE}",
                actuator.info.name
            )
        })?;
    list.push(Binding {
        component: ACTUATOR,
        parameter: force.name,
        value: static_force,
    });
    Ok(list)
}

/// The value of a parameter both FMUs declare: their defaults must agree.
fn shared_value(name: &str, a: Option<f64>, b: Option<f64>) -> Result<f64, String> {
    match (a, b) {
        (Some(a), Some(b)) if a == b => Ok(a),
        _ => Err(format!(
            "{name}: the two FMUs' defaults differ ({a:?} and {b:?}); the system needs one value"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contract_system() -> System {
        System::new(
            "FlexibleArmSystem",
            flexarm::actuator::fmu::info(),
            flexarm::arm::fmu::info(),
            34.5,
        )
        .unwrap()
    }

    /// The connections of docs/contract.md, "The system", written out by hand.
    #[test]
    fn the_connections_are_the_contracts() {
        let mut got: Vec<String> = contract_system()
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
        let mut want = vec![
            "actuator.rod.force -> arm.rod.force",
            "arm.piston.position -> actuator.piston.position",
            "arm.piston.velocity -> actuator.piston.velocity",
            "arm.piston.effectiveMass -> actuator.piston.effectiveMass",
            "arm.piston.freeAcceleration -> actuator.piston.freeAcceleration",
            "system.valveCommand -> actuator.valve.command",
        ];
        want.sort();
        assert_eq!(got, want);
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
        let swap = System::new(
            "SpringDamperSystem",
            flexarm::spring_damper::info(),
            flexarm::arm::fmu::info(),
            34.5,
        )
        .unwrap();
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
        assert_eq!(shared_value("x", Some(1.0), Some(1.0)), Ok(1.0));
        let e = shared_value("cylinder.stroke", Some(0.1), Some(0.2)).unwrap_err();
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
        assert!(
            ssd.contains(r#"<ssd:Connector name="rod.force" kind="output"><ssc:Real unit="N"/>"#)
        );
    }
}
