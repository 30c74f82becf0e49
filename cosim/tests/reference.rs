//! The monolithic reference against independent truths: rest, mass and energy balances,
//! tolerance convergence, the direction of motion, independence of the sampling.

use cosim::accuracy::REFERENCE_TOLERANCE;
use cosim::reference::{run_reference, run_reference_at, ReferenceResults, ReferenceSample};
use physics::actuator::chambers::{Geometry, STATES};
use physics::actuator::types::Parameters as ActuatorParams;
use physics::arm::model::FlexibleArm;
use physics::arm::types::Parameters;

/// Extend, hold, retract, hold: a short version of the paper's motion (Figs. 6-9).
const CYCLE: [(f64, f64); 4] = [(0.0, 1.0), (0.1, 0.0), (0.2, -1.0), (0.3, 0.0)];

fn run_with(
    schedule: &[(f64, f64)],
    stop: f64,
    tol: f64,
    actuator: ActuatorParams,
) -> ReferenceResults {
    let r = run_reference(schedule, stop, 0.01, actuator, Parameters::default(), tol)
        .expect("reference run");
    println!("{:?}", r.stats);
    r
}

fn run(schedule: &[(f64, f64)], stop: f64, tol: f64) -> ReferenceResults {
    run_with(schedule, stop, tol, ActuatorParams::default())
}

fn rms(a: &[f64]) -> f64 {
    (a.iter().map(|x| x * x).sum::<f64>() / a.len() as f64).sqrt()
}

/// The paper's start: static equilibrium, pressures holding it, valve closed: nothing moves.
#[test]
fn at_rest_with_the_valve_closed_nothing_moves() {
    let r = run(&[], 1.0, 1e-6);
    let s0 = r.samples[0];
    let static_force = FlexibleArm::new(Parameters::default())
        .expect("arm")
        .static_force();
    assert!((s0.rod_force - static_force).abs() < 1e-9 * static_force.abs());
    for s in &r.samples {
        assert!((s.base_angle - s0.base_angle).abs() < 1e-10, "{s:?}");
        assert!(s.piston_velocity.abs() < 1e-10, "{s:?}");
        assert!((s.tip_deflection - s0.tip_deflection).abs() < 1e-10);
        assert!((s.chamber1_pressure - s0.chamber1_pressure).abs() < 1e-4);
        assert!((s.chamber2_pressure - s0.chamber2_pressure).abs() < 1e-4);
        assert!(s.rod_work.abs() < 1e-12 && s.supply_mass == 0.0);
    }
    // The arm does sag: it holds a non-trivial equilibrium, not a trivial zero state.
    assert!(s0.tip_deflection < -1e-3);
}

/// Valve open (+1): chamber 1 fills, chamber 2 vents, the rod extends and the arm rises.
#[test]
fn with_the_valve_open_the_arm_rises() {
    let r = run(&[(0.0, 1.0)], 0.1, 1e-6);
    let (s0, s1) = (r.samples[0], *r.samples.last().expect("samples"));
    println!(
        "after 0.1 s: base.angle {:.4} rad, X {:.4} m, p1 {:.0} Pa, p2 {:.0} Pa",
        s1.base_angle, s1.piston_position, s1.chamber1_pressure, s1.chamber2_pressure
    );
    assert!(s1.piston_position > s0.piston_position + 0.005);
    assert!(s1.base_angle > s0.base_angle + 0.05);
    assert!(s1.chamber1_pressure > s0.chamber1_pressure);
    assert!(s1.supply_mass > 0.0 && s1.exhaust_mass > 0.0);
    for w in r.samples.windows(2).skip(1) {
        assert!(w[1].base_angle > w[0].base_angle, "rises monotonically");
    }
}

/// Gas mass: what is in the cylinder changes by exactly what came from the supply minus
/// what went to the exhaust (the Radau weights keep this linear balance to round-off).
/// Isothermal (n = 1), every volume also holds m = p V / (R T) (the first law's integral),
/// which the integrated masses match to the solver's tolerance.
#[test]
fn gas_mass_balances() {
    let mut params = ActuatorParams::default();
    params.gas.polytropic_exponent = 1.0;
    let r = run_with(&CYCLE, 0.4, 1e-7, params);
    let geom = Geometry::new(&params);
    let rt = params.gas.r * params.gas.temperature;
    let m0 = r.samples[0].gas_mass;
    let (mut worst_balance, mut worst_state) = (0.0f64, 0.0f64);
    for s in &r.samples {
        let balance = s.gas_mass - m0 - (s.supply_mass - s.exhaust_mass);
        worst_balance = worst_balance.max(balance.abs() / m0);
        let (vol, _) = geom.volumes(s.piston_position, 0.0);
        let p = [
            s.chamber1_pressure,
            s.cushion1_pressure,
            s.chamber2_pressure,
            s.cushion2_pressure,
        ];
        let state: f64 = (0..STATES).map(|i| p[i] * vol[i] / rt).sum();
        worst_state = worst_state.max((s.gas_mass - state).abs() / m0);
    }
    let last = r.samples.last().expect("samples");
    println!(
        "supply {:.3e} kg, exhaust {:.3e} kg; balance error {worst_balance:.1e}, m - pV/RT {worst_state:.1e} (relative to {m0:.3e} kg)",
        last.supply_mass, last.exhaust_mass
    );
    assert!(last.supply_mass > 0.2 * m0, "gas moved");
    assert!(worst_balance < 1e-12, "{worst_balance}");
    assert!(worst_state < 1e-5, "{worst_state}");
}

/// Energy: the arm's kinetic plus potential energy changes by the work of the rod force
/// along X minus the dissipation (structural damping, end stops); the seals only take energy.
#[test]
fn arm_energy_changes_by_the_rod_work_minus_dissipation() {
    let r = run(&CYCLE, 0.4, 1e-7);
    let e = |s: &ReferenceSample| s.energy_kinetic + s.energy_potential;
    let e0 = e(&r.samples[0]);
    let scale = r
        .samples
        .iter()
        .map(|s| s.rod_work.abs())
        .fold(0.0, f64::max);
    let mut worst = 0.0f64;
    for s in &r.samples {
        let residual = e(s) - e0 - (s.rod_work - s.energy_dissipated);
        worst = worst.max(residual.abs());
        assert!(s.friction_work >= -1e-12, "friction only dissipates");
    }
    let last = r.samples.last().expect("samples");
    println!(
        "max |rod work| {scale:.3} J, dissipated {:.4} J, friction {:.3} J, worst residual {worst:.2e} J",
        last.energy_dissipated, last.friction_work
    );
    assert!(scale > 1.0 && last.friction_work > 0.1);
    assert!(worst < 1e-6 * scale, "{worst}");
}

/// Tightening the tolerance converges: RMS base.angle differences from a tight run fall
/// by a clear factor per decade of tolerance.
#[test]
fn base_angle_converges_with_the_tolerance() {
    let angles = |tol: f64| -> Vec<f64> {
        let t0 = std::time::Instant::now();
        let r = run(&[(0.0, 1.0), (0.1, 0.0)], 0.2, tol);
        println!("tolerance {tol:e}: {:?}", t0.elapsed());
        r.samples.iter().map(|s| s.base_angle).collect()
    };
    let reference = angles(1e-9);
    let errors: Vec<f64> = [1e-5, 1e-6, 1e-7]
        .iter()
        .map(|&tol| {
            let d: Vec<f64> = angles(tol)
                .iter()
                .zip(&reference)
                .map(|(a, b)| a - b)
                .collect();
            rms(&d)
        })
        .collect();
    println!("RMS base.angle error at 1e-5, 1e-6, 1e-7: {errors:?} rad");
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!((2.0..100.0).contains(&ratio), "ratio {ratio}");
    }
    assert!(errors[0] / errors[2] > 10.0);
}

/// Bad input is reported by name, not panicked on.
#[test]
fn bad_input_is_named() {
    let a = ActuatorParams::default();
    let c = Parameters::default();
    let err = |r: Result<ReferenceResults, cosim::Error>| cosim::report(&r.expect_err("must fail"));
    assert!(err(run_reference(&[(0.0, 2.0)], 1.0, 0.1, a, c, 1e-6)).contains("valve.command"));
    assert!(err(run_reference(
        &[(0.5, 1.0), (0.2, 0.0)],
        1.0,
        0.1,
        a,
        c,
        1e-6
    ))
    .contains("schedule entry 1"));
    assert!(err(run_reference(&[], -1.0, 0.1, a, c, 1e-6)).contains("stop"));
    assert!(err(run_reference(&[], 1.0, 0.0, a, c, 1e-6)).contains("output interval"));
    assert!(err(run_reference(&[], 1.0, 0.1, a, c, 0.0)).contains("tolerance"));
    let mut bad_bore = a;
    bad_bore.cylinder.bore = -1.0;
    assert!(err(run_reference(&[], 1.0, 0.1, bad_bore, c, 1e-6)).contains("cylinder.bore"));
}

/// The reference is a truth only if its samples do not depend on the times it is asked for
/// (the coupling-error page samples it on its 0.1 ms grid for the fixed steps and at the
/// adaptive scheme's own communication points): on a short extend-hold-retract-hold cycle with
/// both end-stop impacts, sampled every 1 ms and every 7.3 ms, it agrees with its 0.1 ms grid.
/// (At the former tolerance 1e-6 it did not: 0.088° and 64 N off at the extended impact.)
#[test]
fn the_reference_does_not_depend_on_where_it_is_sampled() {
    let schedule = [(0.0, 1.0), (0.5, 0.0), (0.6, -1.0), (1.6, 0.0)];
    let stop = 1.6;
    let sampled = |dt: f64| {
        let times: Vec<f64> = (1..=(stop / dt).floor() as usize)
            .map(|k| k as f64 * dt)
            .collect();
        let (a, c) = (ActuatorParams::default(), Parameters::default());
        run_reference_at(&schedule, &times, a, c, REFERENCE_TOLERANCE).expect("reference run")
    };
    let fine = sampled(1e-4);
    let stroke = fine.samples.iter().map(|s| s.piston_position);
    let (lo, hi) = stroke.fold((f64::MAX, f64::MIN), |(l, h), x| (l.min(x), h.max(x)));
    assert!(
        lo < 1e-4 && hi > Parameters::default().cylinder.stroke - 1e-4,
        "both stops: {lo} {hi}"
    );
    for dt in [1e-3, 7.3e-3] {
        let coarse = sampled(dt);
        let (mut angle, mut force) = (0.0f64, 0.0f64);
        for s in &coarse.samples[1..] {
            let f = &fine.samples[(s.time / 1e-4).round() as usize];
            assert!((f.time - s.time).abs() < 1e-9, "{} {}", f.time, s.time);
            angle = angle.max((s.base_angle - f.base_angle).abs());
            force = force.max((s.rod_force - f.rod_force).abs());
        }
        println!("sampled every {dt} s: {angle:.2e} rad, {force:.3} N from the 0.1 ms grid");
        assert!(angle < 1e-6 && force < 0.1, "{dt}: {angle} rad, {force} N");
    }
}
