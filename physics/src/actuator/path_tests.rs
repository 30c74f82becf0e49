//! The piston's path over a step: the pressures follow the piston where the master says it
//! is (the polytrope, a closed form), and the admittance-predicted path keeps a point mass on
//! the pneumatic spring stable at steps where the constant-velocity path diverges.

use super::chambers::Geometry;
use super::tests::moving;
use super::*;
use approx::assert_relative_eq;

/// A step's path ends 2 mm on, the next step starts 3 mm on: the chamber pressures are
/// the polytrope's at the given position, `p0 (V0/V)^n`, as if the piston had gone there (to
/// the integration's tolerance; the 1 mm left out would be 2 %).
#[test]
fn the_pressures_follow_the_piston_where_the_master_says_it_is() {
    let p = Parameters::default();
    let g = Geometry::new(&p);
    let n = p.gas.polytropic_exponent;
    let x0 = 0.5 * p.cylinder.stroke;
    let mut act = Actuator::new(p, x0).unwrap();
    let p0 = act.outputs(&Inputs::default());
    let moving = Inputs {
        piston: inputs::Piston {
            position: x0,
            velocity: 2.0,
            ..Default::default()
        },
        ..Default::default()
    };
    act.step(&moving, 1e-3).unwrap();
    let x1 = x0 + 3e-3;
    let held = Inputs {
        piston: inputs::Piston {
            position: x1,
            ..Default::default()
        },
        ..Default::default()
    };
    act.step(&held, 1e-3).unwrap();
    let after = act.outputs(&held);
    let chamber = |x: f64, k: usize| {
        let (v, _) = g.volumes(x, 0.0);
        v[2 * k] + v[2 * k + 1]
    };
    let polytrope = |p0: f64, k: usize| p0 * (chamber(x0, k) / chamber(x1, k)).powf(n);
    assert_relative_eq!(
        after.chamber1.pressure,
        polytrope(p0.chamber1.pressure, 0),
        max_relative = 1e-5
    );
    assert_relative_eq!(
        after.chamber2.pressure,
        polytrope(p0.chamber2.pressure, 1),
        max_relative = 1e-5
    );
}

/// A master that first gives X = 0 and then the piston's real place (FMPy's SSP runner
/// starts every connection at 0) moved no gas: a step at rest leaves the pressures as
/// they were.
#[test]
fn a_piston_put_elsewhere_by_the_master_moves_no_gas() {
    let p = Parameters::default();
    let mut act = Actuator::new(p, 0.0).unwrap();
    let at_zero = Inputs::default();
    act.step(&at_zero, 1e-3).unwrap();
    let before = act.outputs(&at_zero);
    let placed = Inputs {
        piston: inputs::Piston {
            position: 0.5 * p.cylinder.stroke,
            ..Default::default()
        },
        ..Default::default()
    };
    act.step(&placed, 1e-3).unwrap();
    let after = act.outputs(&placed);
    assert_relative_eq!(
        after.chamber1.pressure,
        before.chamber1.pressure,
        max_relative = 1e-9
    );
    assert_relative_eq!(
        after.chamber2.pressure,
        before.chamber2.pressure,
        max_relative = 1e-9
    );
}

/// The closed cylinder without friction (a conservative pneumatic spring), 50 N off
/// equilibrium, and the 1 kg point mass it drives.
fn spring_on_mass() -> (Parameters, f64) {
    let mut p = Parameters::default();
    let f = &mut p.friction;
    (f.kv, f.kc, f.ks, f.alpha) = (0.0, 0.0, 0.0, 0.0);
    p.initial.force = 50.0;
    (p, 1.0)
}

/// A loop of [`spring_on_mass`] at step `h` for 1 s, Gauss-Seidel (the mass held at the force
/// the step reports) or Jacobi (at the one the step before reported): the largest |rod.force|
/// over the last half second, or `None` if the loop broke down.
fn spring_loop(connected: bool, jacobi: bool, h: f64) -> Option<f64> {
    let (p, m) = spring_on_mass();
    let (mut x, mut v) = (0.5 * p.cylinder.stroke, 0.0);
    let mut act = Actuator::new(p, x).unwrap();
    let mut reported = act.outputs(&Inputs::default()).rod.force;
    let mut late: f64 = 0.0;
    let steps = (1.0 / h).round() as usize;
    for k in 0..steps {
        let inputs = moving(x, v, if connected { m } else { 0.0 });
        act.step(&inputs, h).ok()?;
        let before = std::mem::replace(&mut reported, act.outputs(&inputs).rod.force);
        let f = if jacobi { before } else { reported };
        x += v * h + 0.5 * h * h * f / m;
        v += h * f / m;
        if 2 * k >= steps {
            late = late.max(reported.abs());
        }
    }
    Some(late)
}

#[test]
fn the_predicted_path_keeps_a_mass_on_the_pneumatic_spring_stable_at_any_step() {
    for h in [1e-4, 5e-3, 2e-2, 1e-1] {
        let late = spring_loop(true, false, h).expect("the connected loop completes");
        println!("h = {h}: largest |rod.force| in the last 0.5 s {late:.2} N");
        assert!(late <= 50.0 * 1.02, "h = {h}: {late} N");
    }
    let free = spring_loop(false, false, 2e-2);
    println!("unconnected at 20 ms: {free:?}");
    assert!(free.is_none_or(|f| f > 100.0), "{free:?}");
}

/// Unconnected, the piston moves at the given velocity over the step (the contract's
/// semantics), and a Gauss-Seidel loop of spring K and mass m is the map
/// `[[1 - θ²/2, 1 - θ²/2], [-θ², 1 - θ²]]` on (x, h v) with θ = h √(K/m): stable iff
/// θ <= √2 (its trace must stay within ±(1 + det)). The actuator's loop keeps to that bound.
/// Under Jacobi, which holds the force reported a step earlier, the map on (x, h v, h² F/m)
/// has a spectral radius above 1 at every θ > 0 (1.0006 at θ = 0.05, 1.08 at 0.5): without
/// friction the loop grows at any step.
#[test]
fn unconnected_the_loop_is_stable_up_to_the_explicit_bound_and_not_beyond() {
    let (p, m) = spring_on_mass();
    let omega = (Actuator::new(p, 0.5 * p.cylinder.stroke)
        .unwrap()
        .pneumatic_stiffness(0.5 * p.cylinder.stroke)
        / m)
        .sqrt();
    let bound = 2f64.sqrt() / omega;
    let below = spring_loop(false, false, 0.9 * bound);
    let beyond = spring_loop(false, false, 1.1 * bound);
    println!("ω = {omega:.0} rad/s, √2/ω = {bound:.2e} s: {below:?} below, {beyond:?} beyond");
    assert!(below.is_some_and(|f| f <= 50.0), "{below:?}");
    assert!(beyond.is_none_or(|f| f > 100.0), "{beyond:?}");
    let jacobi = spring_loop(false, true, 0.1 * bound);
    println!("Jacobi at a tenth of it: {jacobi:?}");
    assert!(jacobi.is_none_or(|f| f > 100.0), "{jacobi:?}");
}
