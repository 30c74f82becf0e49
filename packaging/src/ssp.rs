//! The system file `<System>.ssp` (SSP 1.0): `SystemStructure.ssd` and its FMUs under
//! `resources/`: the actuator and the arm, and in a closed system also a signal source for the
//! valve (the component `schedule`).
//!
//! Everything in the `.ssd` comes from the FMUs' declarations ([`ModelInfo`]):
//! - each component exposes its inputs, outputs and calculated parameters as connectors, with
//!   their units (so an importer records every output, not only the coupled ones), plus the
//!   parameters the system binds;
//! - a connection joins every output of one component to the input of the same name of another
//!   (for the contract's FMUs: actuator `rod.force` and its `forceLaw.*` → arm, arm `piston.position`,
//!   `piston.velocity`, `piston.effectiveMass`, `piston.freeAcceleration` → actuator; the
//!   schedule's `valve.command` → actuator);
//! - a diagram: the components in a row in the system's order, inputs and parameters on each
//!   box's left edge, outputs on its right (`ssd:ElementGeometry`, `ssd:ConnectorGeometry`);
//! - every input left unconnected becomes a system input, its name without dots
//!   (`valve.command` → `valveCommand`: OMSimulator rejects dots in system connector names);
//!   a system without one is closed, which libcosim's loader needs (it refuses connections from
//!   system connectors);
//! - `ssd:System` ends with OMSimulator's annotation declaring it a fixed-step weakly coupled
//!   system (without one OMSimulator cannot add the system and aborts), and `DefaultExperiment`
//!   holds libcosim's annotation choosing its fixed-step algorithm; each tool ignores the other's;
//! - parameter bindings (inline `ParameterValues` on each component, names as in the FMU, values
//!   in the variable's own unit) keep shared values consistent: a parameter both components
//!   declare (`cylinder.stroke`) gets the same value in both, and the actuator's `initial.force`
//!   gets the arm's `rod.staticForce` at the default parameters, so the pair starts at rest.

use fmi_export::{Causality, ModelInfo, VarType, Variable};
use fmi_export_build::escape;
use fmi_package::archive::{self, Entry};
use fmi_package::Version;
use packaging::Error;
use std::fmt::Write;
use std::path::{Path, PathBuf};

/// The component names in every system file: the actuator's slot and the arm's, and the valve
/// command's source where there is one.
pub const ACTUATOR: &str = "actuator";
pub const ARM: &str = "arm";
pub const SCHEDULE: &str = "schedule";
/// The actuator parameter that takes the arm's `rod.staticForce`.
pub const INITIAL_FORCE: &str = "initial.force";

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

/// An actuator and the arm (and a valve source), connected and parameterized.
pub struct System {
    pub name: &'static str,
    pub components: Vec<Component>,
    pub connections: Vec<Connection>,
    pub bindings: Vec<Binding>,
    /// `DefaultExperiment`'s stop time, s.
    pub stop_time: f64,
    /// The FMI version of its FMUs.
    pub version: Version,
}

/// What a system is made of: its name, the actuator's and the arm's FMU, the valve source's if
/// the system is closed, and the stop time of its `DefaultExperiment`.
pub struct Parts {
    pub name: &'static str,
    pub source: Option<&'static ModelInfo>,
    pub actuator: &'static ModelInfo,
    pub arm: &'static ModelInfo,
    pub stop_time: f64,
    /// The FMI version of the FMUs: an FMI 3.0 component exposes no array (SSP 1.0 connectors
    /// are scalars; FMI 3.0 has no `name[i]` variables).
    pub version: Version,
}

impl System {
    /// The system of `parts`; `static_force` is the arm's `rod.staticForce` at the parameters
    /// bound here (its defaults).
    pub fn new(parts: Parts, static_force: f64) -> Result<Self, Error> {
        let source = parts.source.map(|info| Component {
            name: SCHEDULE,
            info,
        });
        let components: Vec<Component> = source
            .into_iter()
            .chain([
                Component {
                    name: ACTUATOR,
                    info: parts.actuator,
                },
                Component {
                    name: ARM,
                    info: parts.arm,
                },
            ])
            .collect();
        let connections = connections(&components)?;
        let bindings = bindings(parts.actuator, parts.arm, static_force)?;
        let system = System {
            name: parts.name,
            components,
            connections,
            bindings,
            stop_time: parts.stop_time,
            version: parts.version,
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
    fn check_names(&self) -> Result<(), Error> {
        let ok = |s: &str| {
            s.chars()
                .all(|c| c.is_ascii_alphanumeric() || "._[]".contains(c))
        };
        let names = self.components.iter().flat_map(|c| {
            std::iter::once(c.info.name).chain(c.info.variables.iter().map(|v| v.name))
        });
        match names.chain([self.name]).find(|n| !ok(n)) {
            Some(bad) => Err(Error::NotStructured(bad.into())),
            None => Ok(()),
        }
    }

    /// `SystemStructure.ssd`.
    pub fn ssd(&self) -> Result<String, Error> {
        let mut x = String::new();
        x.push_str("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
        let p = packaging::system::workspace_package();
        let _ = writeln!(
            x,
            r#"<ssd:SystemStructureDescription xmlns:ssc="{SSC}" xmlns:ssd="{SSD}" xmlns:ssv="{SSV}" xmlns:osp="{OSP}" version="1.0" name="{0}" author="{1}" fileversion="{2}" copyright="{3}" license="{4}" generationTool="flexarm packaging">"#,
            self.name,
            escape(&p.author()),
            escape(&p.version),
            escape(&p.copyright()),
            escape(&p.license)
        );
        let _ = writeln!(x, r#"  <ssd:System name="{}">"#, self.name);
        let inputs: Vec<(&str, &Variable)> = self.inputs();
        connectors(&mut x, "    ", inputs.iter().map(|&(n, v)| (n, "input", v)));
        x.push_str("    <ssd:Elements>\n");
        for (position, c) in self.components.iter().enumerate() {
            self.component_xml(&mut x, c, position);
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
        x.push_str("    </ssd:Connections>\n");
        x.push_str(OMS_ANNOTATION);
        x.push_str("  </ssd:System>\n");
        self.units(&mut x)?;
        let _ = writeln!(
            x,
            r#"  <ssd:DefaultExperiment startTime="0.0" stopTime="{:?}">"#,
            self.stop_time
        );
        x.push_str(OSP_ANNOTATION);
        x.push_str("  </ssd:DefaultExperiment>\n");
        x.push_str("</ssd:SystemStructureDescription>\n");
        Ok(x)
    }

    /// `c`, the component at `position` from the left of the diagram.
    fn component_xml(&self, x: &mut String, c: &Component, position: usize) {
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
        let scalar = |v: &Variable| {
            self.version == Version::Fmi2
                || c.info
                    .fmi3_variable_of(v.vr)
                    .is_some_and(|a| a.size.is_none())
        };
        let exposed = c.info.variables.iter().filter(|v| {
            let kind = matches!(
                v.causality,
                Causality::Input | Causality::Output | Causality::CalculatedParameter
            );
            (kind || bound.iter().any(|b| b.parameter == v.name)) && scalar(v)
        });
        connectors(
            x,
            "        ",
            exposed.map(|v| (v.name, kind(v.causality), v)),
        );
        let (x1, y1, x2, y2) = element_box(position);
        let _ = writeln!(
            x,
            r#"        <ssd:ElementGeometry x1="{x1}" y1="{y1}" x2="{x2}" y2="{y2}"/>"#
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

    /// `ssd:Units`: every unit a connector uses, with its SI base-unit exponents, factor and
    /// offset.
    fn units(&self, x: &mut String) -> Result<(), Error> {
        let mut units: Vec<&fmi_export::Unit> = Vec::new();
        for c in &self.components {
            for u in c.info.units {
                match units.iter().find(|w| w.name == u.name) {
                    Some(w) if *w != u => {
                        return Err(Error::UnitConflict {
                            unit: u.name.into(),
                            fmu: c.info.name.into(),
                        })
                    }
                    Some(_) => {}
                    None => units.push(u),
                }
            }
        }
        units.sort_by_key(|u| u.name);
        x.push_str("  <ssd:Units>\n");
        for u in units {
            x.push_str(&ssc_unit(u));
        }
        x.push_str("  </ssd:Units>\n");
        Ok(())
    }

    /// Writes `path`: the `.ssd`, each component's `.fmu`, read from `fmu_file(its info)`, and
    /// `docs` (`documentation/…`).
    pub fn write(
        &self,
        path: &Path,
        fmu_file: impl Fn(&ModelInfo) -> PathBuf,
        docs: &[Entry],
    ) -> Result<(), Error> {
        let mut entries = vec![Entry::file("SystemStructure.ssd", self.ssd()?)];
        entries.extend(
            docs.iter()
                .map(|e| Entry::file(e.name.clone(), e.bytes.clone())),
        );
        for c in &self.components {
            let file = fmu_file(c.info);
            let bytes = std::fs::read(&file)
                .map_err(|source| fmi_package::Error::Read { path: file, source })?;
            entries.push(Entry::file(resource(c.info), bytes));
        }
        Ok(archive::write_zip(path, entries)?)
    }
}

/// OMSimulator's vendor annotation: the system is weakly coupled (`oms-ma`, its fixed-step
/// master) at a 1 ms macro step, the step at which every coupling scheme holds, with its own
/// default relative tolerance: OMSimulator takes the FMUs' tolerance from here when no tolerance
/// is set through its API, and without the attribute it passes them 0, which they refuse.
const OMS_ANNOTATION: &str = concat!(
    "    <ssd:Annotations>\n",
    "      <ssc:Annotation type=\"org.openmodelica\">\n",
    "        <oms:Annotations xmlns:oms=\"https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd\">\n",
    "          <oms:SimulationInformation>\n",
    "            <oms:FixedStepMaster description=\"oms-ma\" stepSize=\"1e-3\" relativeTolerance=\"1e-4\"/>\n",
    "          </oms:SimulationInformation>\n",
    "        </oms:Annotations>\n",
    "      </ssc:Annotation>\n",
    "    </ssd:Annotations>\n",
);

/// libcosim's (Open Simulation Platform) annotation of the `DefaultExperiment`: its fixed-step
/// algorithm at 1 ms (without an algorithm its loader has none to run and crashes). Its parser
/// matches the `osp:` prefix literally and takes any attribute of `osp:Algorithm` for an
/// algorithm, so the namespace is declared on the root element.
const OSP_ANNOTATION: &str = concat!(
    "    <ssd:Annotations>\n",
    "      <ssc:Annotation type=\"com.opensimulationplatform\">\n",
    "        <osp:Algorithm>\n",
    "          <osp:FixedStepAlgorithm baseStepSize=\"1e-3\"/>\n",
    "        </osp:Algorithm>\n",
    "      </ssc:Annotation>\n",
    "    </ssd:Annotations>\n",
);

const OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";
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

/// The diagram: the components as boxes of [`BOX`] side in a row, left to right in the
/// system's order (the signal source, the actuator, the arm), [`BOX`] apart. No
/// `ssd:SystemGeometry`: OMSimulator 3.0.0 refuses the file with it ("Wrong xml schema
/// detected. Unexpected tag"), though the SSP 1.0 schema allows it.
const BOX: i32 = 20;

/// `ssd:ElementGeometry` of the component at `position` (x1, y1, x2, y2: lower left, upper right).
fn element_box(position: usize) -> (i32, i32, i32, i32) {
    let x1 = 2 * BOX * position as i32;
    (x1, 0, x1 + BOX, BOX)
}

/// `ssd:Connectors` with each connector's type, unit and place; none when `list` is empty (the
/// schema wants at least one connector in it). Inputs and parameters sit on the element's left
/// edge, outputs and calculated parameters on its right, each side spread evenly from the top
/// (`ssd:ConnectorGeometry`: 0,0 the lower-left corner, 1,1 the upper-right).
fn connectors<'a>(
    x: &mut String,
    indent: &str,
    list: impl Iterator<Item = (&'a str, &'static str, &'a Variable)>,
) {
    let list: Vec<_> = list.collect();
    if list.is_empty() {
        return;
    }
    let left = |kind: &str| matches!(kind, "input" | "parameter");
    let count = |on_left: bool| list.iter().filter(|c| left(c.1) == on_left).count();
    let (n_left, n_right) = (count(true), count(false));
    let (mut k_left, mut k_right) = (0, 0);
    let _ = writeln!(x, "{indent}<ssd:Connectors>");
    for &(name, kind, v) in &list {
        let ty = match (v.ty, v.unit) {
            (VarType::Real, Some(u)) => format!(r#"<ssc:Real unit="{u}"/>"#),
            (VarType::Real, None) => "<ssc:Real/>".into(),
            (VarType::Integer, _) => "<ssc:Integer/>".into(),
            (VarType::Boolean, _) => "<ssc:Boolean/>".into(),
            // The enumeration's type comes from the FMU (the standard's default).
            (VarType::Enumeration, _) => String::new(),
        };
        let (side, k, n) = match left(kind) {
            true => (0, &mut k_left, n_left),
            false => (1, &mut k_right, n_right),
        };
        *k += 1;
        let y = 1.0 - *k as f64 / (n + 1) as f64;
        let _ = writeln!(
            x,
            r#"{indent}  <ssd:Connector name="{name}" kind="{kind}">{ty}<ssd:ConnectorGeometry x="{side}" y="{y:.4}"/></ssd:Connector>"#
        );
    }
    let _ = writeln!(x, "{indent}</ssd:Connectors>");
}

/// Every output of one component to the input of the same name of another; the inputs left
/// over come from system inputs. An input two components would feed is refused.
fn connections(components: &[Component]) -> Result<Vec<Connection>, Error> {
    let mut list: Vec<Connection> = Vec::new();
    for to in components {
        let inputs = to.info.variables.iter();
        for input in inputs.filter(|v| v.causality == Causality::Input) {
            let feeds = components.iter().filter(|c| c.name != to.name).filter(|c| {
                c.info
                    .by_name(input.name)
                    .is_some_and(|v| v.causality == Causality::Output)
            });
            let mut feeds = feeds.map(|c| c.name);
            let connection = |from: Option<&'static str>, from_connector: String| Connection {
                from,
                from_connector,
                to: to.name,
                to_connector: input.name,
            };
            list.push(match (feeds.next(), feeds.next()) {
                (Some(a), Some(b)) => {
                    return Err(Error::TwoFeeds {
                        component: to.name.into(),
                        input: input.name.into(),
                        first: a.into(),
                        second: b.into(),
                    })
                }
                (Some(from), None) => connection(Some(from), input.name.into()),
                (None, _) => connection(None, system_name(input.name)),
            });
        }
    }
    Ok(list)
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

/// The parameters both the actuator and the arm declare, at their common default, and the
/// actuator's `initial.force` at `static_force`.
fn bindings(
    actuator: &'static ModelInfo,
    arm: &'static ModelInfo,
    static_force: f64,
) -> Result<Vec<Binding>, Error> {
    let mut list = Vec::new();
    for p in actuator
        .variables
        .iter()
        .filter(|v| v.causality == Causality::Parameter)
    {
        let Some(q) = arm.by_name(p.name) else {
            continue;
        };
        let value = shared_value(p.name, p.start, q.start)?;
        for (component, parameter) in [(ACTUATOR, p.name), (ARM, q.name)] {
            list.push(Binding {
                component,
                parameter,
                value,
            });
        }
    }
    let force = actuator
        .by_name(INITIAL_FORCE)
        .filter(|v| v.causality == Causality::Parameter)
        .ok_or_else(|| Error::NoParameter {
            model: actuator.name.into(),
            parameter: INITIAL_FORCE.into(),
        })?;
    list.push(Binding {
        component: ACTUATOR,
        parameter: force.name,
        value: static_force,
    });
    Ok(list)
}

/// The `ssc:Unit` line of `u`: its SI base-unit exponents, its factor and offset unless 1 and 0.
fn ssc_unit(u: &fmi_export::Unit) -> String {
    let mut attrs = String::new();
    for (name, exp) in u.base {
        let _ = write!(attrs, r#" {name}="{exp}""#);
    }
    if u.factor != 1.0 {
        let _ = write!(attrs, r#" factor="{:?}""#, u.factor);
    }
    if u.offset != 0.0 {
        let _ = write!(attrs, r#" offset="{:?}""#, u.offset);
    }
    format!(
        "    <ssc:Unit name=\"{}\"><ssc:BaseUnit{attrs}/></ssc:Unit>\n",
        escape(u.name)
    )
}

/// The value of a parameter both FMUs declare: their defaults must agree.
fn shared_value(name: &str, a: Option<f64>, b: Option<f64>) -> Result<f64, Error> {
    match (a, b) {
        (Some(a), Some(b)) if a == b => Ok(a),
        _ => Err(Error::DefaultsDiffer {
            parameter: name.into(),
            first: a,
            second: b,
        }),
    }
}

#[cfg(test)]
mod tests;
