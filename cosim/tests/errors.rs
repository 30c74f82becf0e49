//! Clear errors: a contract breach names the FMU, the variable and what was expected; an FMU
//! error shows the FMU's log message and keeps the results computed before it.

mod common;

use cosim::{run, Error, Fmus};
use fmi_import::Error::Call;
use std::process::Command;

/// `xml` with the `<Real unit=...>` of variable `name` changed to `unit`.
fn with_unit(xml: &str, name: &str, unit: &str) -> String {
    let start = xml.find(&format!("name=\"{name}\"")).unwrap();
    let at = start + xml[start..].find("unit=\"").unwrap();
    let end = at + 6 + xml[at + 6..].find('"').unwrap();
    format!("{}unit=\"{unit}{}", &xml[..at], &xml[end..])
}

#[test]
fn a_missing_variable_is_named_with_what_was_expected() {
    let dir = tempfile::tempdir().unwrap();
    let arm = common::edited(&common::arm(), dir.path(), |x| {
        x.replace("name=\"piston.effectiveMass\"", "name=\"piston.mass\"")
    });
    let e = Fmus::open(&common::actuator(), &arm).err().unwrap();
    let m = e.to_string();
    println!("{m}");
    assert!(matches!(e, Error::Contract { .. }));
    assert!(
        m.contains("arm FMU") && m.contains(&arm.display().to_string()),
        "{m}"
    );
    assert!(
        m.contains("no variable `piston.effectiveMass` (expected: output Real in kg)"),
        "{m}"
    );
}

#[test]
fn a_wrong_unit_is_named_with_what_was_expected() {
    let dir = tempfile::tempdir().unwrap();
    let act = common::edited(&common::actuator(), dir.path(), |x| {
        with_unit(x, "rod.force", "kN")
    });
    let m = Fmus::open(&act, &common::arm()).err().unwrap().to_string();
    println!("{m}");
    assert!(
        m.contains("actuator FMU") && m.contains(&act.display().to_string()),
        "{m}"
    );
    assert!(
        m.contains("`rod.force` is declared output Real in kN, expected output Real in N"),
        "{m}"
    );
}

#[test]
fn a_failed_initialization_reports_the_fmu_log_message() {
    let mut s = cosim::Scenario::paper();
    s.arm
        .parameters
        .insert("arm.length".into(), toml::Value::Float(-1.0));
    let r = run(
        &s,
        &Fmus::open(&common::actuator(), &common::arm()).unwrap(),
        s.scheme,
    );
    let Some(Error::Import(Call { instance, log, .. })) = &r.error else {
        panic!("{:?}", r.error)
    };
    println!("{}", r.error.as_ref().unwrap());
    assert_eq!(instance, "arm");
    assert!(log.contains("arm.length"), "{log}");
    assert!(r.is_empty() && r.columns.contains(&"arm.base.angle".to_string()));
}

/// The actuator's stroke made shorter than the arm's: the arm pushes the piston past it, the
/// actuator refuses the position (fmi2Error with a log line) and the run stops there.
#[test]
fn an_fmu_error_mid_run_keeps_the_results_so_far() {
    let mut s = cosim::Scenario::paper();
    let short = 0.06;
    s.actuator
        .parameters
        .insert("cylinder.stroke".into(), toml::Value::Float(short));
    let r = run(
        &s,
        &Fmus::open(&common::actuator(), &common::arm()).unwrap(),
        s.scheme,
    );
    let Some(Error::Import(Call { instance, log, .. })) = &r.error else {
        panic!("{:?}", r.error)
    };
    println!("{} after {} samples", r.error.as_ref().unwrap(), r.len());
    assert_eq!(instance, "actuator");
    assert!(log.contains("piston.position"), "{log}");
    assert!(r.len() > 10 && r.len() == r.stats.steps + 1);
    let x = r.column("arm.piston.position").unwrap();
    assert!(
        x.iter().all(|&x| x <= short + 0.011),
        "kept samples are before the breach"
    );
}

fn cli(args: &[&str]) -> (bool, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_flexarm-cosim"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn the_cli_names_a_missing_file() {
    let (ok, err) = cli(&[
        "run",
        "--actuator",
        "/no/such.fmu",
        "--arm",
        "/no/arm.fmu",
        "--out",
        "/tmp",
    ]);
    assert!(!ok);
    assert!(err.contains("actuator FMU /no/such.fmu not found"), "{err}");
}

#[test]
fn the_cli_writes_partial_results_and_shows_the_log_message() {
    let dir = tempfile::tempdir().unwrap();
    let scenario = dir.path().join("short.toml");
    let text = cosim::scenario::PAPER.replace(
        "[actuator.parameters]",
        "[actuator.parameters]\n\"cylinder.stroke\" = 0.06",
    );
    std::fs::write(&scenario, text).unwrap();
    let (act, arm) = (common::actuator(), common::arm());
    let out = dir.path().join("out");
    let (ok, err) = cli(&[
        "run",
        scenario.to_str().unwrap(),
        "--actuator",
        act.to_str().unwrap(),
        "--arm",
        arm.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    println!("{err}");
    assert!(!ok);
    assert!(
        err.contains("FMU `actuator`") && err.contains("outside"),
        "{err}"
    );
    assert!(err.contains("(partial)"), "{err}");
    let csv = std::fs::read_to_string(out.join("flexarm.csv")).unwrap();
    assert!(csv.lines().count() > 10);
    assert!(out.join("flexarm_fig6_base_position.png").is_file());
}
