//! `flexarm-cosim identify` run as a process: strains of the FlexibleArm's own ringing in, its
//! `arm.q[*]` and `tip.deflection` out; a missing file is named and exits non-zero.

use physics::arm::model::FlexibleArm;
use physics::arm::outputs::GAUGES;
use physics::arm::types::{InitialState, Outputs, Parameters};
use std::path::Path;
use std::process::{Command, Output};

/// Macro step and duration of the recorded vibration (s).
const STEP: f64 = 1e-3;
const DURATION: f64 = 0.2;
/// Modes identified (the FlexibleArm's default count, so every arm.q[r] is compared).
const MODES: usize = 4;

/// The released arm held by its static rod force rings about its equilibrium in all modes.
fn released_arm_vibration() -> Vec<Outputs> {
    let mut config = Parameters::default();
    config.initial.state = InitialState::Undeformed;
    assert_eq!(config.arm.mode_count(), Ok(MODES));
    let mut arm = FlexibleArm::new(config).expect("arm");
    let force = arm.static_force();
    let mut out = vec![arm.outputs(force)];
    for _ in 0..(DURATION / STEP).round() as usize {
        arm.step(force, STEP).expect("step");
        out.push(arm.outputs(force));
    }
    out
}

fn write_strain_csv(path: &Path, series: &[Outputs]) {
    let mut text = String::from("time");
    for i in 1..=GAUGES {
        text.push_str(&format!(",strain[{i}]"));
    }
    text.push('\n');
    for (k, o) in series.iter().enumerate() {
        text.push_str(&format!("{}", k as f64 * STEP));
        for s in &o.strain {
            text.push_str(&format!(",{s:e}"));
        }
        text.push('\n');
    }
    std::fs::write(path, text).expect("write strains");
}

fn identify(input: &Path, output: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_flexarm-cosim"))
        .arg("identify")
        .arg(input)
        .arg("--out")
        .arg(output)
        .args(["--modes", &MODES.to_string()])
        .output()
        .expect("run flexarm-cosim")
}

#[test]
fn the_cli_recovers_q_and_the_tip_from_the_arms_strains() {
    let series = released_arm_vibration();
    let dir = tempfile::tempdir().expect("temp dir");
    let (input, output) = (dir.path().join("strain.csv"), dir.path().join("q.csv"));
    write_strain_csv(&input, &series);
    let run = identify(&input, &output);
    assert!(
        run.status.success(),
        "{}",
        String::from_utf8_lossy(&run.stderr)
    );
    let text = std::fs::read_to_string(&output).expect("read output");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("time,q[1],q[2],q[3],q[4],tip.deflection")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().expect("number")).collect())
        .collect();
    assert_eq!(rows.len(), series.len());
    let vibration = series
        .iter()
        .map(|o| (o.tip.deflection - series[0].tip.deflection).abs())
        .fold(0.0, f64::max);
    assert!(vibration > 1e-3, "the arm rings: {vibration} m");
    for (k, (row, o)) in rows.iter().zip(&series).enumerate() {
        assert!((row[0] - k as f64 * STEP).abs() < 1e-12, "time");
        for r in 0..MODES {
            // Exact inversion: the only error is the CSV's rounding of the strains.
            assert!(
                (row[1 + r] - o.arm.q[r]).abs() < 1e-9 * o.arm.q[0].abs().max(1e-6),
                "q[{}] at row {k}: {} vs {}",
                r + 1,
                row[1 + r],
                o.arm.q[r]
            );
        }
        assert!((row[1 + MODES] - o.tip.deflection).abs() < 1e-9);
    }
}

#[test]
fn a_missing_input_is_named_and_fails() {
    let dir = tempfile::tempdir().expect("temp dir");
    let missing = dir.path().join("no-such-strains.csv");
    let run = identify(&missing, &dir.path().join("q.csv"));
    let stderr = String::from_utf8_lossy(&run.stderr);
    assert!(!run.status.success());
    assert!(stderr.contains("no-such-strains.csv"), "{stderr}");
    assert!(!dir.path().join("q.csv").exists());
}
