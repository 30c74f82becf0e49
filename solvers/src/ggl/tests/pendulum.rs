use super::{AngleReference, Pendulum};
use crate::ggl::{GglSolver, Tolerances};
use nalgebra::DVector;

const LENGTH: f64 = 1.0;
const GRAVITY: f64 = 9.81;
const MASS: f64 = 1.0;
/// Released from rest at 1 rad: far from the small-angle regime.
const THETA0: f64 = 1.0;

fn pendulum(analytic: bool) -> Pendulum {
    Pendulum {
        mass: MASS,
        length: LENGTH,
        gravity: GRAVITY,
        analytic,
    }
}

fn start(sys: &mut Pendulum, tol: Tolerances) -> GglSolver {
    let q0 = DVector::from_vec(vec![LENGTH * THETA0.sin(), -LENGTH * THETA0.cos()]);
    GglSolver::new(sys, 0.0, q0, DVector::zeros(2), tol).expect("consistent start")
}

/// Largest deviations over a run in steps of `dt` to `t_end`.
#[derive(Debug, Default)]
struct Deviations {
    position: f64,
    energy: f64,
    constraint: f64,
    velocity_constraint: f64,
    tension: f64,
    lambda2: f64,
}

fn run(sys: &mut Pendulum, tol: Tolerances, dt: f64, t_end: f64) -> (Deviations, GglSolver) {
    let mut s = start(sys, tol);
    let mut reference = AngleReference::new(THETA0, GRAVITY / LENGTH);
    let energy =
        |q: &DVector<f64>, z: &DVector<f64>| 0.5 * MASS * z.norm_squared() + MASS * GRAVITY * q[1];
    let e0 = energy(s.q(), s.z());
    let mut dev = Deviations::default();
    let steps = (t_end / dt).round() as usize;
    for k in 1..=steps {
        let t = k as f64 * dt;
        s.advance_to(sys, t).expect("step");
        assert_eq!(s.t(), t, "lands exactly on the end time");
        let (th, om) = reference.advance_to(t);
        let (q, z) = (s.q(), s.z());
        let exact = [LENGTH * th.sin(), -LENGTH * th.cos()];
        dev.position = dev.position.max((q[0] - exact[0]).hypot(q[1] - exact[1]));
        dev.energy = dev.energy.max((energy(q, z) - e0).abs());
        dev.constraint = dev
            .constraint
            .max((q.norm_squared() - LENGTH * LENGTH).abs());
        dev.velocity_constraint = dev.velocity_constraint.max((2.0 * q.dot(z)).abs());
        // Rod tension m (l ω² + g cos θ); the constraint force Fᵀλ1 has magnitude 2 l λ1.
        let tension = MASS * (LENGTH * om * om + GRAVITY * th.cos());
        dev.tension = dev
            .tension
            .max((2.0 * LENGTH * s.lambda1()[0] - tension).abs());
        dev.lambda2 = dev.lambda2.max(s.lambda2()[0].abs());
    }
    (dev, s)
}

#[test]
fn pendulum_matches_angle_solution_and_keeps_the_constraint() {
    for analytic in [true, false] {
        let mut sys = pendulum(analytic);
        let tol = Tolerances {
            rtol: 1e-8,
            atol: 1e-8,
        };
        let (dev, s) = run(&mut sys, tol, 0.01, 20.0);
        println!("analytic = {analytic}: {dev:?}\n{:?}", s.stats());
        assert!(dev.position < 2e-6, "position error {}", dev.position);
        // Energy ~ 5 J.
        assert!(dev.energy < 1e-5, "energy drift {}", dev.energy);
        assert!(dev.constraint < 1e-12, "f(q) = {}", dev.constraint);
        assert!(
            dev.velocity_constraint < 1e-12,
            "F z = {}",
            dev.velocity_constraint
        );
        // Tension ~ 10..20 N.
        assert!(dev.tension < 1e-4, "tension error {}", dev.tension);
        // λ2 corrects q' by M⁻¹Fᵀλ2 = 2 l λ2 against speeds up to 3 m/s: tolerance-sized.
        assert!(
            2.0 * LENGTH * dev.lambda2 < 2e-5,
            "velocity correction {}",
            dev.lambda2
        );
    }
}

#[test]
fn rejects_inconsistent_or_invalid_input() {
    let mut sys = pendulum(true);
    let tol = Tolerances {
        rtol: 1e-6,
        atol: 1e-6,
    };
    let off = DVector::from_vec(vec![0.0, -1.1]);
    let err = GglSolver::new(&mut sys, 0.0, off, DVector::zeros(2), tol).unwrap_err();
    assert!(err.to_string().contains("not consistent"), "{err}");
    let q0 = DVector::from_vec(vec![0.0, -1.0]);
    let bad = Tolerances {
        rtol: -1.0,
        atol: 1e-6,
    };
    assert!(GglSolver::new(&mut sys, 0.0, q0.clone(), DVector::zeros(2), bad).is_err());
    assert!(GglSolver::new(&mut sys, 0.0, DVector::zeros(3), DVector::zeros(2), tol).is_err());
    let mut s = GglSolver::new(&mut sys, 0.0, q0, DVector::zeros(2), tol).expect("valid");
    s.advance_to(&mut sys, 0.1).expect("step");
    assert!(s.advance_to(&mut sys, 0.05).is_err());
    assert!(s.advance_to(&mut sys, f64::NAN).is_err());
}

#[test]
fn velocity_correction_shrinks_with_the_tolerance() {
    // λ2 vanishes on the exact solution: it must follow the tolerance down. Sampled every
    // 0.1 s so that the tolerance, not the sampling, limits the steps.
    let lambda2 = |tol: f64| {
        let mut sys = pendulum(true);
        run(
            &mut sys,
            Tolerances {
                rtol: tol,
                atol: tol,
            },
            0.1,
            2.0,
        )
        .0
        .lambda2
    };
    let (loose, tight) = (lambda2(1e-5), lambda2(1e-9));
    println!("max |λ2|: {loose:e} at tol 1e-5, {tight:e} at tol 1e-9");
    // Observed ∝ tol^(1/2) (λ2 is an index-2 variable, of stage order 3 in h).
    assert!(tight < loose / 30.0, "λ2 {loose:e} -> {tight:e}");
}

#[test]
fn constrained_response_is_the_tangential_part_of_the_force() {
    // A point mass on a circle: a force g accelerates it by its tangential part / m, the rod
    // (F = 2qᵀ) takes the radial part, Fᵀμ = (g·u) u with u = q / L.
    let mut sys = pendulum(true);
    let tol = Tolerances {
        rtol: 1e-8,
        atol: 1e-8,
    };
    let mut s = start(&mut sys, tol);
    s.advance_to(&mut sys, 0.3).expect("step");
    let g = DVector::from_vec(vec![1.5, -0.7]);
    let (mut acc, mut mult) = (DVector::zeros(2), DVector::zeros(1));
    s.constrained_response(&mut sys, &g, &mut acc, &mut mult)
        .expect("response");
    let u = s.q() / LENGTH;
    let radial = g.dot(&u);
    let tangential = (&g - &u * radial) / MASS;
    assert!((&acc - &tangential).amax() < 1e-12, "{acc} vs {tangential}");
    assert!((mult[0] - radial / (2.0 * LENGTH)).abs() < 1e-12);
    assert!(s
        .constrained_response(&mut sys, &g, &mut DVector::zeros(3), &mut mult)
        .is_err());
}
