//! Regression tests of the hostile importer's findings: every call returns within a bounded
//! time, and what cannot be done is refused with `fmi2Error` and a message that says why.

mod common;

use common::{outputs, vr, within, Fmu, Instance, ERROR, OK};
use fmi_export::{Causality, ModelInfo, VarType, Variable};

fn load(package: &'static str) -> (Fmu, &'static ModelInfo) {
    let f = fmus::all()
        .into_iter()
        .find(|f| f.package == package)
        .expect("a known FMU");
    (Fmu::load(f.package, f.info.guid), f.info)
}

fn initialized(fmu: &Fmu) -> Instance<'_> {
    let i = fmu.instantiate("hardening");
    i.initialize();
    i
}

#[test]
fn flexible_arm_base_center_of_mass_of_minus_1e20_does_not_hang() {
    within(60, || {
        let (fmu, info) = load("FlexibleArm");
        let i = fmu.instantiate("com");
        assert_eq!(i.setup(0.0), OK);
        assert_eq!(i.set_real(vr(info, "base.centerOfMass"), -1e20), ERROR);
        assert!(
            i.log.last().contains("base.centerOfMass"),
            "{}",
            i.log.last()
        );
    })
}

/// Every output reads as a finite number, or the read is refused.
fn assert_finite_outputs(i: &Instance, info: &ModelInfo, when: &str) {
    for vr in outputs(info) {
        let mut v = f64::NAN;
        let status = unsafe { i.fmu.lib.fmi2GetReal(i.c, &vr, 1, &mut v) };
        assert!(
            status != OK || v.is_finite(),
            "{} = {v} {when}",
            info.variables[vr as usize].name
        );
    }
}

fn real_settables(info: &ModelInfo) -> impl Iterator<Item = &'static Variable> {
    info.variables.iter().filter(|v| {
        v.ty == VarType::Real && matches!(v.causality, Causality::Parameter | Causality::Input)
    })
}

#[test]
fn every_real_parameter_and_input_declares_a_range_holding_its_default() {
    for f in fmus::all() {
        for v in real_settables(f.info) {
            let (Some(lo), Some(hi), Some(start)) = (v.min, v.max, v.start) else {
                panic!("{} declares no range", v.name);
            };
            assert!(
                lo <= start && start <= hi,
                "{}: {start} outside [{lo}, {hi}]",
                v.name
            );
            let xml = f.info.model_description;
            let at = xml
                .find(&format!("name=\"{}\"", v.name))
                .expect("in the XML");
            let declaration = &xml[at..at + xml[at..].find("</ScalarVariable>").unwrap()];
            assert!(
                declaration.contains(" min=") && declaration.contains(" max="),
                "{declaration}"
            );
        }
    }
}

#[test]
fn values_outside_the_declared_range_are_refused_naming_variable_and_range() {
    for f in fmus::all() {
        let fmu = Fmu::load(f.package, f.info.guid);
        let i = fmu.instantiate("ranges");
        for v in real_settables(f.info) {
            let (lo, hi) = (v.min.unwrap(), v.max.unwrap());
            for bad in [
                hi + hi.abs().max(1.0),
                lo - lo.abs().max(1.0),
                1e308,
                -1e308,
            ] {
                assert_eq!(i.set_real(v.vr, bad), ERROR, "{} = {bad}", v.name);
                let message = i.log.last();
                assert!(
                    message.contains(v.name) && message.contains("range"),
                    "{message}"
                );
            }
        }
    }
}

/// The values the hostile importer found to give non-finite outputs: all refused now.
#[test]
fn overflowing_values_are_refused_before_they_reach_a_formula() {
    let cases: [(&str, &str, f64); 13] = [
        ("PneumaticActuator", "piston.velocity", 1e308),
        ("PneumaticActuator", "piston.velocity", -1e308),
        ("PneumaticActuator", "cylinder.stroke", 1e308),
        ("PneumaticActuator", "cylinder.deadLength", 1e308),
        ("PneumaticActuator", "gas.temperature", 5e-324),
        ("PneumaticActuator", "gas.R", 5e-324),
        ("PneumaticActuator", "initial.force", 1e308),
        ("FlexibleArm", "rod.force", 1e308),
        ("FlexibleArm", "rod.force", -1e308),
        ("FlexibleArm", "base.inertia", 1e308),
        ("FlexibleArm", "base.centerOfMass", -1e20),
        ("SpringDamperActuator", "piston.velocity", 1e308),
        ("SpringDamperActuator", "spring.stiffness", 1e308),
    ];
    for (package, name, value) in cases {
        let (fmu, info) = load(package);
        let i = fmu.instantiate("overflow");
        assert_eq!(i.set_real(vr(info, name), value), ERROR, "{name} = {value}");
        i.initialize();
        assert_finite_outputs(&i, info, "after the refusal");
    }
}

/// A connected load lighter than 1e-6 kg (the implicit friction divides by it) is refused:
/// at once while stepping, at the next read in Initialization Mode; no output is ever inf.
#[test]
fn a_subnormal_effective_mass_is_refused_and_never_gives_an_infinite_force() {
    let (fmu, info) = load("PneumaticActuator");
    let mass = vr(info, "piston.effectiveMass");
    for m in [5e-324, 2.2e-308, 1e-7] {
        let i = fmu.instantiate("mass");
        assert_eq!(i.setup(0.0), OK);
        assert_eq!(i.set_real(mass, m), OK, "in range [0, 1e15]");
        assert_eq!(i.enter_init(), ERROR);
        assert!(
            i.log.last().contains("piston.effectiveMass"),
            "{}",
            i.log.last()
        );
        assert_finite_outputs(&i, info, "in Initialization Mode");
        let i = initialized(&fmu);
        let force = i.get_real(vr(info, "rod.force"));
        assert_eq!(i.set_real(mass, m), ERROR, "refused at once while stepping");
        assert!(
            i.log.last().contains("at least 0.000001 kg"),
            "{}",
            i.log.last()
        );
        assert_eq!(
            i.get_real(vr(info, "rod.force")),
            force,
            "the last good outputs"
        );
        assert_eq!(i.do_step(0.0, 1e-3), OK, "the refused value was not kept");
    }
}

/// Each input and parameter at either end of its range, the others at their defaults: every
/// output finite in Initialization Mode, after it and after a step (or the call refused).
#[test]
fn outputs_are_finite_at_the_ends_of_every_range() {
    for f in fmus::all() {
        let (package, info) = (f.package, f.info);
        within(600, move || {
            let fmu = Fmu::load(package, info.guid);
            for v in real_settables(info) {
                for value in [v.min.unwrap(), v.max.unwrap()] {
                    let i = fmu.instantiate("ends");
                    let when = format!("with {} = {value}", v.name);
                    assert_eq!(i.set_real(v.vr, value), OK, "{when}");
                    assert_eq!(i.setup(0.0), OK);
                    if i.enter_init() != OK {
                        assert_finite_outputs(&i, info, &when);
                        continue;
                    }
                    assert_finite_outputs(&i, info, &when);
                    if i.exit_init() == OK {
                        assert_finite_outputs(&i, info, &when);
                        i.do_step(0.0, 1e-3);
                        assert_finite_outputs(&i, info, &when);
                    }
                }
            }
        });
    }
}

/// Random call sequences read `piston.acceleration` = inf and `tip.acceleration` = NaN from a
/// running arm after a huge rod force: such a force is refused now, and at the ends of its
/// range every output is finite right after the change and after a step.
#[test]
fn arm_accelerations_stay_finite_for_every_accepted_rod_force() {
    let (fmu, info) = load("FlexibleArm");
    let force = vr(info, "rod.force");
    for value in [-1e6, 1e6] {
        let i = initialized(&fmu);
        assert_eq!(i.set_real(force, -1e300), ERROR);
        assert_eq!(i.set_real(force, value), OK);
        assert_finite_outputs(&i, info, "right after the input change");
        i.do_step(0.0, 1e-3);
        assert_finite_outputs(&i, info, "after a step");
    }
}
