//! Parameter overrides, value references of the coupling, and the initialization of the paper:
//! the system starts at rest, the actuator's pressures holding the arm's static rod force.

use crate::error::{Error, Result};
use crate::scenario::Connected;
use fmi_import::{Fmu, Instance, VarType, Variable};
use std::collections::BTreeMap;

/// The arm's outputs that the actuator takes, in this order, under the same names.
const PISTON: [&str; 4] = [
    "piston.position",
    "piston.velocity",
    "piston.effectiveMass",
    "piston.freeAcceleration",
];

/// The rod force and its law, in this order, under the same names on both sides.
pub const FORCE: [&str; 9] = [
    "rod.force",
    "forceLaw.stiffness",
    "forceLaw.damping",
    "forceLaw.dampingBand",
    "forceLaw.farDamping",
    "forceLaw.rate",
    "forceLaw.time",
    "forceLaw.position",
    "forceLaw.velocity",
];

/// The inputs the master sets on (the actuator, the arm) when it connects `c`, each from the
/// other FMU's output of the same name but `valve.command`, which is the schedule's.
pub fn connected_inputs(c: Connected) -> (Vec<&'static str>, Vec<&'static str>) {
    let piston = &PISTON[..if c.admittance { PISTON.len() } else { 2 }];
    let forces = &FORCE[..if c.law { FORCE.len() } else { 1 }];
    let actuator = std::iter::once("valve.command").chain(piston.iter().copied());
    (actuator.collect(), forces.to_vec())
}

/// Value references of the coupled variables.
pub struct Ports {
    pub arm_piston: [u32; 4],
    pub act_piston: [u32; 4],
    /// rod.force and its law from the actuator to the arm, when the law is connected (else
    /// rod.force alone): rod.force first.
    pub act_forces: Vec<u32>,
    pub arm_forces: Vec<u32>,
    pub act_command: u32,
    pub arm_work: u32,
    /// Whether the admittance ports are connected (else the actuator gets mass 0).
    pub admittance: bool,
}

impl Ports {
    pub fn new(act: &Instance, arm: &Instance, admittance: bool, law: bool) -> Result<Self> {
        let forces = |i: &Instance| -> Result<Vec<u32>> {
            FORCE[..if law { FORCE.len() } else { 1 }]
                .iter()
                .map(|name| Ok(i.vr(name)?))
                .collect()
        };
        let four = |i: &Instance| -> Result<[u32; 4]> {
            Ok([
                i.vr(PISTON[0])?,
                i.vr(PISTON[1])?,
                i.vr(PISTON[2])?,
                i.vr(PISTON[3])?,
            ])
        };
        Ok(Ports {
            arm_piston: four(arm)?,
            act_piston: four(act)?,
            act_forces: forces(act)?,
            arm_forces: forces(arm)?,
            act_command: act.vr("valve.command")?,
            arm_work: arm.vr("rod.work")?,
            admittance,
        })
    }

    /// The actuator's rod.force.
    pub fn act_force(&self) -> u32 {
        self.act_forces[0]
    }

    /// The arm's rod.force.
    pub fn arm_force(&self) -> u32 {
        self.arm_forces[0]
    }
}

/// Every Real output of the FMU, in the order of its model description.
pub fn real_outputs(fmu: &Fmu) -> Vec<&Variable> {
    fmu.description()
        .variables
        .iter()
        .filter(|v| v.causality == "output" && v.kind == VarType::Real)
        .collect()
}

/// Sets the scenario's parameter overrides, each by its declared type.
pub fn apply_parameters(i: &Instance, parameters: &BTreeMap<String, toml::Value>) -> Result<()> {
    for (name, value) in parameters {
        let setting = setting(i, name, value).map_err(|e| Error::Parameter {
            fmu: i.name().to_string(),
            name: name.clone(),
            source: Box::new(e),
        })?;
        match setting {
            Setting::Real(x) => i.set_real(name, x),
            Setting::Integer(n) => i.set_integer(name, n),
            Setting::Boolean(b) => i.set_boolean(name, b),
        }?;
    }
    Ok(())
}

/// An override as the FMI call that sets it takes it.
enum Setting {
    Real(f64),
    /// Also an enumeration's item.
    Integer(i32),
    Boolean(bool),
}

/// The override of `name`, an error saying why when the FMU has no such parameter or the value
/// does not fit it (what the FMU itself refuses comes from its call, with its log message).
fn setting(i: &Instance, name: &str, value: &toml::Value) -> Result<Setting> {
    let v = i
        .fmu()
        .description()
        .variable(name)
        .ok_or_else(|| Error::NoSuchVariable {
            fmu: i.fmu().label().to_string(),
        })?;
    if v.causality != "parameter" {
        return Err(Error::NotAParameter {
            causality: v.causality.clone(),
        });
    }
    Ok(match (&v.kind, value) {
        (VarType::Real, toml::Value::Float(x)) => Setting::Real(*x),
        (VarType::Real, toml::Value::Integer(n)) => Setting::Real(*n as f64),
        (VarType::Integer | VarType::Enumeration(_), toml::Value::Integer(n)) => {
            Setting::Integer(i32::try_from(*n).map_err(|_| Error::OutOfRange(*n))?)
        }
        (VarType::Enumeration(items), toml::Value::String(s)) => {
            let Some((_, n)) = items.iter().find(|(item, _)| item == s) else {
                return Err(Error::NoItem {
                    item: s.clone(),
                    known: items.iter().map(|(k, _)| k.clone()).collect(),
                });
            };
            Setting::Integer(*n)
        }
        (VarType::Boolean, toml::Value::Boolean(b)) => Setting::Boolean(*b),
        (kind, value) => {
            return Err(Error::WrongType {
                kind: kind.name(),
                value: value.clone(),
            })
        }
    })
}

/// Initialization Mode as the paper starts: the arm reports its static rod force and piston
/// position; the actuator takes them as `initial.force` and its position input, so that its
/// pressures hold the arm at rest; inputs are exchanged before both leave Initialization Mode.
pub fn initialize(act: &Instance, arm: &Instance, ports: &Ports, command: f64) -> Result<()> {
    for i in [act, arm] {
        i.setup(0.0)?;
        i.enter_initialization()?;
    }
    let static_force = arm.get_real("rod.staticForce")?;
    act.set_real("initial.force", static_force)?;
    let mut piston = [0.0; 4];
    arm.get_reals(&ports.arm_piston, &mut piston)?;
    if !ports.admittance {
        piston[2] = 0.0;
        piston[3] = 0.0;
    }
    act.set_reals(&ports.act_piston, &piston)?;
    act.set_reals(&[ports.act_command], &[command])?;
    let mut force = vec![0.0; ports.act_forces.len()];
    act.get_reals(&ports.act_forces, &mut force)?;
    arm.set_reals(&ports.arm_forces, &force)?;
    for i in [act, arm] {
        i.exit_initialization()?;
    }
    Ok(())
}
