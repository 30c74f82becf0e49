//! Tests of the assembled FlexibleArm against independent truth: energy balance, equilibrium,
//! beam frequencies, finite differences of the arm's own response, convergence with the
//! tolerance, and the statics of a cantilever.

use super::*;
use crate::arm::types::InitialState;
use std::f64::consts::PI;

/// The caller's macro step (s), as an FMI master would use.
const MACRO_STEP: f64 = 1e-3;

fn arm_with(edit: impl FnOnce(&mut Parameters)) -> FlexibleArm {
    let mut c = Parameters::default();
    edit(&mut c);
    FlexibleArm::new(c).expect("valid configuration")
}

/// A varying, piecewise-constant rod force: +-`amplitude` about the static force, switching
/// every 0.2 s, with a ripple that changes every step.
fn drive(arm: &FlexibleArm, k: usize, amplitude: f64) -> f64 {
    let t = k as f64 * MACRO_STEP;
    let square = (2.0 * PI * t / 0.4).sin().signum();
    arm.static_force() + amplitude * square + 0.1 * amplitude * (0.37 * k as f64).sin()
}

fn total_energy(o: &Outputs) -> f64 {
    o.energy.kinetic + o.energy.potential
}

/// Largest |energy balance error| relative to the largest |rod.work|, the energy dissipated,
/// and how far the piston went beyond the stroke (m).
fn energy_balance(damping_ratio: f64, stop_damping: f64, steps: usize) -> (f64, f64, f64) {
    let mut arm = arm_with(|c| {
        c.arm.damping_ratio = damping_ratio;
        c.end_stop.damping = stop_damping;
    });
    let e0 = total_energy(&arm.outputs(arm.static_force()));
    let stroke = Parameters::default().cylinder.stroke;
    let (mut worst, mut exchanged, mut beyond) = (0.0_f64, 0.0_f64, 0.0_f64);
    for k in 0..steps {
        let f = drive(&arm, k, 60.0);
        arm.step(f, MACRO_STEP).expect("step");
        let o = arm.outputs(f);
        let balance = total_energy(&o) - e0 - (o.rod.work - o.energy.dissipated);
        worst = worst.max(balance.abs());
        exchanged = exchanged.max(o.rod.work.abs());
        beyond = beyond
            .max(-o.piston.position)
            .max(o.piston.position - stroke);
    }
    let o = arm.outputs(0.0);
    (worst / exchanged, o.energy.dissipated, beyond)
}

/// (E_kin + E_pot)(t) − (E_kin + E_pot)(0) = rod.work − energy.dissipated, with modal damping,
/// gravity and the end stops hit hard.
#[test]
fn energy_balance_closes_with_damping_and_end_stops() {
    let (error, dissipated, beyond) = energy_balance(0.01, 2000.0, 500);
    println!("damped: balance error {error:.2e} of the work, dissipated {dissipated:.4} J, beyond the stroke {:.3} mm", beyond * 1e3);
    assert!(beyond > 1e-4, "the end stops were not reached");
    assert!(dissipated > 0.0);
    assert!(error < 1e-5, "{error}");
}

/// Without structural damping only the end stops dissipate; with no end-stop damping either,
/// nothing does and the energy changes by the rod's work alone.
#[test]
fn energy_balance_closes_without_damping() {
    let (error, dissipated, beyond) = energy_balance(0.0, 2000.0, 300);
    println!("stops only: balance error {error:.2e}, dissipated {dissipated:.4} J");
    assert!(beyond > 1e-4 && dissipated > 0.0 && error < 1e-5, "{error}");
    let (error, dissipated, _) = energy_balance(0.0, 0.0, 300);
    println!("lossless: balance error {error:.2e}, dissipated {dissipated:e} J");
    assert_eq!(dissipated, 0.0);
    assert!(error < 1e-5, "{error}");
}

/// Started in the static equilibrium and held by rod.staticForce, nothing moves for 10 s.
#[test]
fn static_equilibrium_holds_still() {
    let mut arm = arm_with(|_| {});
    let (f, before) = (arm.static_force(), arm.outputs(arm.static_force()));
    let steps = 1000;
    let h = 10.0 / steps as f64;
    let (mut drift_base, mut drift_q) = (0.0_f64, 0.0_f64);
    for _ in 0..steps {
        arm.step(f, h).expect("step");
        let o = arm.outputs(f);
        drift_base = drift_base.max((o.base.angle - before.base.angle).abs());
        for r in 0..MAX_MODES {
            drift_q = drift_q.max((o.arm.q[r] - before.arm.q[r]).abs());
        }
    }
    println!(
        "10 s at rest: |theta6 - theta6_0| <= {drift_base:.1e} rad, |q - q0| <= {drift_q:.1e} m"
    );
    assert!((arm.time() - 10.0).abs() < 1e-9);
    assert!(drift_base < 1e-12 && drift_q < 1e-12);
    assert!(before.piston.acceleration.abs() < 1e-9);
}

/// Zero crossings of `signal` (linear interpolation) over samples at MACRO_STEP.
fn crossings(signal: &[f64]) -> Vec<f64> {
    signal
        .windows(2)
        .enumerate()
        .filter(|(_, w)| w[0] < 0.0 && w[1] >= 0.0)
        .map(|(k, w)| (k as f64 + w[0] / (w[0] - w[1])) * MACRO_STEP)
        .collect()
}

/// Base locked, released undeformed: the tip oscillates about the static sag at the first
/// natural frequency (from the model's own M and K), and theta6 does not move.
#[test]
fn undeformed_release_with_locked_base_rings_at_the_first_frequency() {
    let sagged = arm_with(|c| c.base.locked = true);
    let v_static = sagged.outputs(sagged.static_force()).tip.deflection;
    let mut arm = arm_with(|c| {
        c.base.locked = true;
        c.initial.state = InitialState::Undeformed;
    });
    let f = arm.static_force();
    let theta6_0 = arm.outputs(f).base.angle;
    let mut samples = Vec::new();
    let mut theta6_drift = 0.0_f64;
    for _ in 0..1300 {
        arm.step(f, MACRO_STEP).expect("step");
        let o = arm.outputs(f);
        samples.push(o.tip.deflection - v_static);
        theta6_drift = theta6_drift.max((o.base.angle - theta6_0).abs());
        assert!(o.piston.velocity.abs() < 1e-15);
        assert_eq!(o.piston.acceleration, 0.0);
        assert_eq!(o.piston.effective_mass, LOCKED_EFFECTIVE_MASS);
    }
    let c = crossings(&samples);
    let period = (c[c.len() - 1] - c[0]) / (c.len() - 1) as f64;
    let expected = arm.natural_frequencies_hz()[0];
    println!(
        "locked base, released: {:.4} Hz from {} crossings, model {expected:.4} Hz; theta6 drift {theta6_drift:.1e}",
        1.0 / period,
        c.len()
    );
    assert!(c.len() >= 3);
    assert!((1.0 / period / expected - 1.0).abs() < 0.01);
    assert!(theta6_drift < 1e-14);
}

/// Runs `steps` macro steps of the drive.
fn swing(arm: &mut FlexibleArm, steps: usize, amplitude: f64) {
    for k in 0..steps {
        arm.step(drive(arm, k, amplitude), MACRO_STEP)
            .expect("step");
    }
}

/// The piston's velocity change over a short step, per newton of extra rod force, is
/// 1 / effectiveMass; with F = 0 the acceleration is freeAcceleration.
#[test]
fn effective_mass_and_free_acceleration_match_the_response() {
    let mut arm = arm_with(|c| c.solver.relative_tolerance = 1e-10);
    swing(&mut arm, 120, 20.0);
    let (f, df, h) = (drive(&arm, 120, 20.0), 10.0, 1e-5);
    let o = arm.outputs(f);
    let mut pushed = arm.clone();
    arm.step(f, h).expect("step");
    pushed.step(f + df, h).expect("step");
    let extra = (pushed.outputs(f + df).piston.velocity - arm.outputs(f).piston.velocity) / h;
    println!(
        "dF/effectiveMass {:.6} m/s2, measured {extra:.6} (effective mass {:.4} kg)",
        df / o.piston.effective_mass,
        o.piston.effective_mass
    );
    assert!(o.piston.velocity.abs() > 1e-3, "the arm should be moving");
    assert!((extra * o.piston.effective_mass / df - 1.0).abs() < 1e-3);

    let mut free = pushed.clone();
    let start = free.outputs(0.0);
    free.step(0.0, h).expect("step");
    let end = free.outputs(0.0);
    let measured = (end.piston.velocity - start.piston.velocity) / h;
    // Trapezoid: the mean of the accelerations at both ends, error O(h^2).
    let expected = 0.5 * (start.piston.free_acceleration + end.piston.acceleration);
    println!("free acceleration {expected:.6} m/s2, measured {measured:.6}");
    assert!((measured - expected).abs() < 1e-4 * expected.abs().max(1.0));
}

/// Rate of d(E_kin + E_pot)/dt over a short step against the rod's power F Xdot minus the
/// dissipated power; and Xdot = (dX/dtheta6) theta6dot with dX/dtheta6 from central
/// differences of piston.position against base.angle.
#[test]
fn rod_power_acts_through_the_linkage() {
    let mut arm = arm_with(|c| c.solver.relative_tolerance = 1e-10);
    swing(&mut arm, 150, 20.0);
    let f = drive(&arm, 150, 20.0);
    let h = 1e-5;
    let mut samples = Vec::new();
    for _ in 0..3 {
        samples.push(arm.outputs(f));
        arm.step(f, h).expect("step");
    }
    let [a, b, c] = [samples[0], samples[1], samples[2]];
    let dx_dtheta6 = (c.piston.position - a.piston.position) / (c.base.angle - a.base.angle);
    let linkage_velocity = dx_dtheta6 * b.base.angular_velocity;
    println!(
        "Xdot {:.8} m/s, X' theta6dot {linkage_velocity:.8}",
        b.piston.velocity
    );
    assert!((b.piston.velocity - linkage_velocity).abs() < 1e-6 * b.piston.velocity.abs());
    let rate = (total_energy(&c) - total_energy(&a)) / (2.0 * h);
    let dissipation = (c.energy.dissipated - a.energy.dissipated) / (2.0 * h);
    let power = f * b.piston.velocity;
    println!(
        "dE/dt {rate:.6} W, F Xdot - P_diss {:.6} W",
        power - dissipation
    );
    assert!((rate - (power - dissipation)).abs() < 1e-4 * power.abs());
}

/// A 60 s run with motion keeps the position constraint at round-off.
#[test]
fn constraint_residual_stays_at_round_off() {
    let mut arm = arm_with(|c| {
        c.arm.modes = 2;
        c.solver.relative_tolerance = 1e-4;
    });
    let base = arm.static_force();
    let h = 0.05;
    let mut worst = 0.0_f64;
    let mut swing_range = (f64::INFINITY, f64::NEG_INFINITY);
    for k in 0..1200 {
        let t = k as f64 * h;
        let f = base + 15.0 * (2.0 * PI * t / 3.0).sin();
        arm.step(f, h).expect("step");
        let o = arm.outputs(f);
        worst = worst.max(o.constraint.residual.abs());
        swing_range = (
            swing_range.0.min(o.base.angle),
            swing_range.1.max(o.base.angle),
        );
    }
    println!(
        "60 s: |f(q)| <= {worst:.1e} rad, theta6 in [{:.3}, {:.3}] rad",
        swing_range.0, swing_range.1
    );
    assert!(swing_range.1 - swing_range.0 > 0.2, "the arm should swing");
    // Round-off: a few ulps of the angles (the projection stops at 8 ε max(1, |q|)).
    assert!(worst < 32.0 * f64::EPSILON, "{worst:e}");
}

/// Tip deflection over a driven 0.3 s at one tolerance, sampled every macro step.
fn tip_trajectory(tolerance: f64) -> Vec<f64> {
    let mut arm = arm_with(|c| c.solver.relative_tolerance = tolerance);
    (0..300)
        .map(|k| {
            let f = drive(&arm, k, 20.0);
            arm.step(f, MACRO_STEP).expect("step");
            arm.outputs(f).tip.deflection
        })
        .collect()
}

/// The global error shrinks with the tolerance: RMS differences from a tight reference fall
/// by a large factor per two decades of tolerance. (Measured: 4.4e-9, 5.5e-10, 1.4e-11 m at
/// 1e-4, 1e-6, 1e-8; adaptive Radau is only roughly tolerance-proportional, a factor 2–4
/// either way at single decades, so the test spans two.)
#[test]
fn tip_trajectory_converges_with_the_tolerance() {
    let reference = tip_trajectory(1e-11);
    let error = |tol: f64| {
        let t = tip_trajectory(tol);
        let sum: f64 = t.iter().zip(&reference).map(|(a, b)| (a - b).powi(2)).sum();
        (sum / t.len() as f64).sqrt()
    };
    let errors: Vec<f64> = [1e-4, 1e-6, 1e-8].into_iter().map(error).collect();
    println!("RMS tip deflection error at tol 1e-4, 1e-6, 1e-8: {errors:?} m");
    for w in errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!((5.0..1e3).contains(&ratio), "ratio {ratio}");
    }
}

/// A horizontal arm at rest: the base holds the root with +mu g L^2 / 2 (ccw), less the
/// sag's shortening of the lever arms (of order (v/L)^2).
#[test]
fn clamp_torque_of_the_horizontal_arm_is_the_weight_moment() {
    let arm = arm_with(|_| {});
    let o = arm.outputs(arm.static_force());
    let p = Parameters::default();
    let weight_moment = p.arm.mass_per_length() * p.gravity * p.arm.length.powi(2) / 2.0;
    println!(
        "clamp torque {:.5} N.m, mu g L^2/2 = {weight_moment:.5}",
        o.clamp.torque
    );
    assert!(o.arm.angle.abs() < 1e-12, "mid-stroke is horizontal");
    assert!((o.clamp.torque / weight_moment - 1.0).abs() < 2e-3);
    // A sagging horizontal arm: tension on the +v side near the root, tip below the tangent.
    assert!(o.strain[0] > 0.0 && o.tip.deflection_from_root < 0.0);
}

/// tip.acceleration against the second central difference of the tip's inertial position,
/// projected on the tip's normal.
#[test]
fn tip_acceleration_is_the_second_derivative_of_the_tip_position() {
    let mut arm = arm_with(|c| c.solver.relative_tolerance = 1e-11);
    swing(&mut arm, 130, 20.0);
    let f = drive(&arm, 130, 20.0);
    let h = 2e-5;
    let mut tips = Vec::new();
    let mut middle = None;
    for i in 0..3 {
        tips.push(arm.probes.tip_position(arm.solver.q().as_slice()));
        if i == 1 {
            middle = Some((
                arm.outputs(f),
                arm.probes.tip_normal_inertial(arm.solver.q().as_slice()),
            ));
        }
        arm.step(f, h).expect("step");
    }
    let (o, normal) = middle.expect("sampled");
    let fd: f64 = (0..2)
        .map(|d| (tips[2][d] - 2.0 * tips[1][d] + tips[0][d]) / (h * h) * normal[d])
        .sum();
    println!(
        "tip acceleration {:.5} m/s2, differences {fd:.5}",
        o.tip.acceleration
    );
    assert!(
        o.tip.acceleration.abs() > 1.0,
        "the arm should be accelerating"
    );
    assert!((o.tip.acceleration - fd).abs() < 1e-3 * o.tip.acceleration.abs());
}

#[test]
fn natural_frequencies_are_zero_above_the_modes() {
    let arm = arm_with(|c| c.arm.modes = 2);
    let f = arm.natural_frequencies_hz();
    // Model notes: 3.170 and 19.87 Hz for the clamped family.
    assert!((f[0] / 3.170 - 1.0).abs() < 1e-3 && (f[1] / 19.87 - 1.0).abs() < 1e-3);
    assert!(f[2..].iter().all(|&x| x == 0.0));
    assert!(arm.outputs(0.0).arm.q[2..].iter().all(|&x| x == 0.0));
}

/// A named change of the default configuration.
type Edit = (&'static str, Box<dyn Fn(&mut Parameters)>);

#[test]
fn bad_parameters_are_named() {
    let cases: Vec<Edit> = vec![
        ("arm.modes", Box::new(|c| c.arm.modes = 0)),
        (
            "arm.innerDiameter",
            Box::new(|c| c.arm.inner_diameter = 0.03),
        ),
        (
            "mechanism.couplerLength",
            Box::new(|c| c.mechanism.coupler_length = -1.0),
        ),
        ("cylinder.stroke", Box::new(|c| c.cylinder.stroke = 0.0)),
        (
            "endStop.stiffness",
            Box::new(|c| c.end_stop.stiffness = -1.0),
        ),
        ("gauge.position[3]", Box::new(|c| c.gauge.position[2] = 2.0)),
        (
            "initial.pistonPosition",
            Box::new(|c| c.initial.piston_position = 0.2),
        ),
        (
            "initial.pistonPosition",
            Box::new(|c| c.initial.piston_position = f64::NAN),
        ),
        ("tolerance", Box::new(|c| c.solver.relative_tolerance = 0.0)),
    ];
    for (name, edit) in cases {
        let mut c = Parameters::default();
        edit(&mut c);
        let err = FlexibleArm::new(c).err().map(|e| e.to_string());
        let err = err.unwrap_or_default();
        assert!(err.contains(name), "{name}: {err}");
    }
}

/// A refused step leaves the state as it was; a serialised arm continues identically.
#[test]
fn bad_inputs_leave_the_state_and_snapshots_continue() {
    let mut arm = arm_with(|_| {});
    swing(&mut arm, 20, 20.0);
    let before = arm.outputs(1.0);
    assert!(arm.step(f64::NAN, MACRO_STEP).is_err());
    assert!(arm.step(1.0, -MACRO_STEP).is_err());
    assert_eq!(arm.outputs(1.0), before);
    let bytes = postcard::to_stdvec(&arm).expect("serialise");
    let mut copy: FlexibleArm = postcard::from_bytes(&bytes).expect("deserialise");
    arm.step(30.0, MACRO_STEP).expect("step");
    copy.step(30.0, MACRO_STEP).expect("step");
    assert_eq!(arm.outputs(30.0), copy.outputs(30.0));
}

/// The contact frequency that weighs the angles' velocity errors on a stop is sqrt(k / m_eff)
/// with the effective mass `piston.effectiveMass` reports (computed from the solver's KKT
/// factors, the frequency by a Cholesky factorization of its own).
#[test]
fn contact_frequency_uses_the_effective_mass_at_the_piston() {
    let arm = arm_with(|_| {});
    let m_eff = arm.outputs(arm.static_force()).piston.effective_mass;
    let k = Parameters::default().end_stop.stiffness;
    let expected = (k / m_eff).sqrt();
    let got = arm.system.contact_frequency();
    println!("contact frequency {got:.2} rad/s, m_eff {m_eff:.4} kg");
    assert!(
        (got - expected).abs() < 1e-9 * expected,
        "{got} vs {expected}"
    );
    let locked = arm_with(|c| c.base.locked = true);
    assert!(
        locked.system.contact_frequency() < 1e-3,
        "nothing rings with the base locked"
    );
}

/// A rod force linear over one step matches the same ramp held piecewise constant (at the
/// midpoints) over many small steps, and differs from the force held at its start.
#[test]
fn a_linear_rod_force_is_the_limit_of_small_constant_steps() {
    let (f0, rate, h, pieces) = (100.0, 4e4, 0.02, 200);
    let mut linear = arm_with(|_| {});
    let mut pieced = linear.clone();
    let mut held = linear.clone();
    let ramp = ForceLaw {
        rate,
        ..ForceLaw::held(f0)
    };
    linear.step_law(ramp, h).expect("step");
    let dt = h / pieces as f64;
    for k in 0..pieces {
        pieced
            .step(f0 + rate * (k as f64 + 0.5) * dt, dt)
            .expect("step");
    }
    held.step(f0, h).expect("step");
    let x = |a: &FlexibleArm| a.outputs(0.0).piston.position;
    let (off, effect) = (
        (x(&linear) - x(&pieced)).abs(),
        (x(&held) - x(&pieced)).abs(),
    );
    println!("linear vs pieced {off:.3e} m, held vs pieced {effect:.3e} m");
    assert!(effect > 1e-5, "the ramp matters: {effect:e}");
    assert!(off < 1e-3 * effect, "{off:e} against {effect:e}");
}

/// A rod force law in the piston's position and velocity (a spring and a damper about a point)
/// matches the same law evaluated afresh at the start of each of many small steps and held over
/// it, and differs from the force held at its start: the law acts within the step.
#[test]
fn a_force_law_is_the_limit_of_small_steps_that_evaluate_it() {
    let (h, pieces) = (0.02, 400);
    let mut lawful = arm_with(|_| {});
    let mut pieced = lawful.clone();
    let mut held = lawful.clone();
    let o = lawful.outputs(0.0);
    let law = ForceLaw {
        force: lawful.static_force() + 150.0,
        rate: 3e3,
        time: 0.0,
        stiffness: 6e4,
        damping: 400.0,
        position: o.piston.position,
        velocity: o.piston.velocity,
        ..ForceLaw::default()
    };
    lawful.step_law(law, h).expect("step");
    let dt = h / pieces as f64;
    for k in 0..pieces {
        let now = ForceLaw {
            time: law.time - k as f64 * dt,
            ..law
        };
        let force = pieced.force_by(&now);
        pieced.step(force, dt).expect("step");
    }
    held.step(law.force, h).expect("step");
    let x = |a: &FlexibleArm| a.outputs(0.0).piston.position;
    let (off, effect) = (
        (x(&lawful) - x(&pieced)).abs(),
        (x(&held) - x(&pieced)).abs(),
    );
    println!("law vs pieced {off:.3e} m, held vs pieced {effect:.3e} m");
    assert!(effect > 1e-4, "the law matters: {effect:e}");
    assert!(off < 2e-2 * effect, "{off:e} against {effect:e}");
}
