//! Strain-gauge identification (paper III-B) on the FlexibleArm's own outputs: a released arm
//! rings, its `strain[*]` with Gaussian noise go in, its `arm.q[*]` and `tip.deflection` must
//! come out.

use cosim::identify::{identify_csv, parse_strain_csv, StrainIdentification};
use physics::arm::model::FlexibleArm;
use physics::arm::outputs::GAUGES;
use physics::arm::types::{InitialState, Outputs, Parameters};
use rand::{RngExt, SeedableRng};
use rand_xorshift::XorShiftRng;
use std::f64::consts::TAU;

/// Strain noise, standard deviation (1e-7: a tenth of a microstrain).
const NOISE: f64 = 1e-7;
/// Macro step and duration of the recorded vibration (s).
const STEP: f64 = 1e-3;
const DURATION: f64 = 1.0;

/// The released arm (`initial.state = undeformed`) held by its static rod force: it rings
/// about the static equilibrium in all its modes.
fn released_arm_vibration() -> Vec<Outputs> {
    let mut config = Parameters::default();
    config.initial.state = InitialState::Undeformed;
    let mut arm = FlexibleArm::new(config).expect("arm");
    let force = arm.static_force();
    let steps = (DURATION / STEP).round() as usize;
    let mut out = vec![arm.outputs(force)];
    for _ in 0..steps {
        arm.step(force, STEP).expect("step");
        out.push(arm.outputs(force));
    }
    out
}

/// Standard normal samples by Box-Muller from a seeded generator.
fn gaussian(rng: &mut XorShiftRng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>();
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (TAU * u2).cos()
}

fn rms(v: impl Iterator<Item = f64>) -> f64 {
    let (sum, n) = v.fold((0.0, 0usize), |(s, n), x| (s + x * x, n + 1));
    (sum / n as f64).sqrt()
}

fn noisy(o: &Outputs, rng: &mut XorShiftRng) -> [f64; GAUGES] {
    std::array::from_fn(|i| o.strain[i] + NOISE * gaussian(rng))
}

/// With noise, the identified q_r match arm.q[r]: the error of each is the propagated noise
/// sigma |row r of G^+| (an analytic prediction, checked to 15 % over 1001 samples), and the
/// rebuilt tip deflection matches `tip.deflection` to a small fraction of its vibration.
#[test]
fn identified_modes_and_tip_match_the_arm() {
    let series = released_arm_vibration();
    let ident =
        StrainIdentification::with_defaults(Parameters::default().arm.mode_count().expect("modes"))
            .expect("G");
    let predicted = ident.noise_gain(NOISE);
    let mut rng = XorShiftRng::seed_from_u64(48);
    let identified: Vec<_> = series
        .iter()
        .map(|o| ident.identify(&noisy(o, &mut rng)))
        .collect();
    println!("condition number of G: {:.1}", ident.condition_number());
    for (r, predicted) in predicted.iter().enumerate() {
        let err = rms(series
            .iter()
            .zip(&identified)
            .map(|(o, id)| id.q[r] - o.arm.q[r]));
        let size = rms(series.iter().map(|o| o.arm.q[r]));
        println!(
            "q[{}]: RMS {size:.3e} m, error {err:.3e} m (relative {:.2e}), predicted {:.3e} m",
            r + 1,
            err / size,
            predicted
        );
        assert!((err / predicted - 1.0).abs() < 0.15, "mode {}", r + 1);
    }
    // The dominant modes are recovered to a small relative error.
    for r in 0..2 {
        let err = rms(series
            .iter()
            .zip(&identified)
            .map(|(o, id)| id.q[r] - o.arm.q[r]));
        assert!(
            err < 1e-3 * rms(series.iter().map(|o| o.arm.q[r])),
            "mode {}",
            r + 1
        );
    }
    let mean_tip = series.iter().map(|o| o.tip.deflection).sum::<f64>() / series.len() as f64;
    let vibration = rms(series.iter().map(|o| o.tip.deflection - mean_tip));
    let tip_err = rms(series
        .iter()
        .zip(&identified)
        .map(|(o, id)| id.tip_deflection - o.tip.deflection));
    println!("tip.deflection: vibration RMS {vibration:.3e} m, error {tip_err:.3e} m");
    assert!(vibration > 1e-3, "the arm rings");
    assert!(tip_err < 1e-3 * vibration);
}

/// Without noise the inversion is exact: eq. 48 is linear in q and the gauges separate the modes.
#[test]
fn noise_free_strains_give_q_to_round_off() {
    let series = released_arm_vibration();
    let ident = StrainIdentification::with_defaults(4).expect("G");
    for o in series.iter().step_by(50) {
        let id = ident.identify(&o.strain);
        for r in 0..4 {
            assert!((id.q[r] - o.arm.q[r]).abs() < 1e-10 * o.arm.q[0].abs().max(1e-6));
        }
        assert!((id.tip_deflection - o.tip.deflection).abs() < 1e-12);
    }
}

/// The CSV path: strains written with extra columns in any order come back as q and tip.
#[test]
fn csv_round_trip() {
    let series = released_arm_vibration();
    let dir = tempfile::tempdir().expect("temp dir");
    let (input, output) = (dir.path().join("strain.csv"), dir.path().join("q.csv"));
    let mut text = String::from("\"base.angle\",time");
    for i in (1..=GAUGES).rev() {
        text.push_str(&format!(",strain[{i}]"));
    }
    text.push('\n');
    for (k, o) in series.iter().enumerate() {
        text.push_str(&format!("{},{}", o.base.angle, k as f64 * STEP));
        for i in (0..GAUGES).rev() {
            text.push_str(&format!(",{}", o.strain[i]));
        }
        text.push('\n');
    }
    std::fs::write(&input, text).expect("write");
    identify_csv(&input, &output, 4).expect("identify");
    let result = std::fs::read_to_string(&output).expect("read");
    let mut lines = result.lines();
    assert_eq!(
        lines.next(),
        Some("time,q[1],q[2],q[3],q[4],tip.deflection")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|c| c.parse().expect("number")).collect())
        .collect();
    assert_eq!(rows.len(), series.len());
    for (row, o) in rows.iter().zip(&series) {
        assert!((row[1] - o.arm.q[0]).abs() < 1e-10 * o.arm.q[0].abs().max(1e-6));
        assert!((row[5] - o.tip.deflection).abs() < 1e-12);
    }
    let err =
        cosim::report(&identify_csv(&dir.path().join("missing.csv"), &output, 4).unwrap_err());
    assert!(err.contains("missing.csv"), "{err}");
}

/// Bad input is named: a missing column, a non-number, too many modes, coincident gauges.
#[test]
fn bad_input_is_named() {
    let header = "time,strain[1],strain[2],strain[3],strain[4],strain[5],strain[6],strain[7]";
    assert!(parse_strain_csv(header)
        .unwrap_err()
        .to_string()
        .contains("strain[8]"));
    let bad = format!("{header},strain[8]\n0,1,2,3,x,5,6,7,8\n");
    assert!(parse_strain_csv(&bad)
        .unwrap_err()
        .to_string()
        .contains("line 2"));
    assert!(StrainIdentification::with_defaults(9)
        .unwrap_err()
        .to_string()
        .contains("arm.modes"));
    let mut config = Parameters::default();
    config.gauge.position = [config.gauge.position[0]; GAUGES];
    let err = StrainIdentification::new(&config).unwrap_err().to_string();
    assert!(err.contains("cannot separate"), "{err}");
}
