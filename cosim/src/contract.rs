//! What the coupling needs of each FMU (docs/contract.md): names, causalities, Real type, units.
//! Checked before anything is instantiated, so a breach is named, not crashed into.

use crate::error::{Error, Result};
use fmi_import::{Fmu, VarType};

/// (name, causality, unit) the master reads or writes on the actuator.
pub const ACTUATOR: &[(&str, &str, &str)] = &[
    ("valve.command", "input", "1"),
    ("piston.position", "input", "m"),
    ("piston.velocity", "input", "m/s"),
    ("piston.effectiveMass", "input", "kg"),
    ("piston.freeAcceleration", "input", "m/s2"),
    ("rod.force", "output", "N"),
    ("chamber1.pressure", "output", "Pa"),
    ("chamber2.pressure", "output", "Pa"),
    ("friction.force", "output", "N"),
    ("initial.force", "parameter", "N"),
];

/// (name, causality, unit) the master reads or writes on the arm.
pub const ARM: &[(&str, &str, &str)] = &[
    ("rod.force", "input", "N"),
    ("piston.position", "output", "m"),
    ("piston.velocity", "output", "m/s"),
    ("piston.effectiveMass", "output", "kg"),
    ("piston.freeAcceleration", "output", "m/s2"),
    ("base.angle", "output", "rad"),
    ("tip.deflection", "output", "m"),
    ("rod.staticForce", "calculatedParameter", "N"),
];

/// Every breach of `needs` by `fmu` (playing `role`), as one error listing them all.
pub fn check(fmu: &Fmu, role: &'static str, needs: &[(&str, &str, &str)]) -> Result<()> {
    let d = fmu.description();
    let breaches: Vec<String> = needs
        .iter()
        .filter_map(|&(name, causality, unit)| {
            let expected = format!("{causality} Real in {unit}");
            let Some(v) = d.variable(name) else {
                return Some(format!("no variable `{name}` (expected: {expected})"));
            };
            let found_unit = v.unit.as_deref().unwrap_or("no unit");
            let ok = v.causality == causality
                && v.kind == VarType::Real
                && v.unit.as_deref() == Some(unit);
            (!ok).then(|| {
                format!(
                    "`{name}` is declared {} {} in {found_unit}, expected {expected}",
                    v.causality,
                    v.kind.name()
                )
            })
        })
        .collect();
    if breaches.is_empty() {
        Ok(())
    } else {
        Err(Error::Contract {
            role,
            fmu: fmu.label().to_string(),
            model: d.model_name.clone(),
            breaches,
        })
    }
}
