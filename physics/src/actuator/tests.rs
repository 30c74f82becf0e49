//! Whole-actuator tests against independent truth (closed forms, conservation laws,
//! finite differences).

use super::chambers::{Geometry, CUSHION_TRANSITION};
use super::valve::series_area;
use super::*;
use approx::assert_relative_eq;

const H: f64 = 1e-3;

/// The inputs of a piston at `position` moving at `velocity` against a load of
/// `effective_mass` (0: none), the valve closed.
pub(super) fn moving(position: f64, velocity: f64, effective_mass: f64) -> Inputs {
    let mut inputs = Inputs::at_rest(position);
    (inputs.piston.velocity, inputs.piston.effective_mass) = (velocity, effective_mass);
    inputs
}

fn rt(p: &Parameters) -> f64 {
    p.gas.r * p.gas.temperature
}

/// Steps `act` along the prescribed motion `x(t)` (linear between 1 ms samples) with the
/// command `u(t)`, calling `observe(t_end, outputs)` after every step.
fn run(
    act: &mut Actuator,
    steps: usize,
    x: impl Fn(f64) -> f64,
    u: impl Fn(f64) -> f64,
    mut observe: impl FnMut(f64, &Outputs),
) {
    for k in 0..steps {
        let t = k as f64 * H;
        let inputs = Inputs {
            valve: inputs::Valve { command: u(t) },
            piston: inputs::Piston {
                position: x(t),
                velocity: (x(t + H) - x(t)) / H,
                ..Default::default()
            },
        };
        act.step(&inputs, H).unwrap();
        let next = Inputs {
            valve: inputs.valve,
            piston: inputs::Piston {
                position: x(t + H),
                ..inputs.piston
            },
        };
        observe(t + H, &act.outputs(&next));
    }
}

#[test]
fn force_at_rest_is_the_initial_force_at_any_position() {
    for force in [0.0, 250.0, -400.0] {
        let mut p = Parameters::default();
        p.initial.force = force;
        for x in [
            -p.cylinder.dead_length,
            0.0,
            0.005,
            0.0205,
            0.051,
            0.09,
            p.cylinder.stroke,
            p.cylinder.stroke + p.cylinder.dead_length,
        ] {
            let act = Actuator::new(p, x).unwrap();
            let out = act.outputs(&Inputs {
                piston: inputs::Piston {
                    position: x,
                    ..Default::default()
                },
                ..Default::default()
            });
            assert!(
                (out.rod.force - force).abs() < 1e-9,
                "x = {x}: {}",
                out.rod.force
            );
            assert_eq!(out.friction.force, 0.0);
            assert_eq!(out.cushion1.pressure, out.chamber1.pressure);
        }
    }
}

/// Valve closed, cushions open, piston moved sinusoidally inside the open zone: each
/// chamber's gas obeys p V^n = const (n = 1 and n = 1.4).
#[test]
fn closed_valve_gas_is_polytropic() {
    for n in [1.0, 1.4] {
        let mut p = Parameters::default();
        p.gas.polytropic_exponent = n;
        let g = Geometry::new(&p);
        let (mid, amp) = (
            0.5 * p.cylinder.stroke,
            0.5 * p.cylinder.stroke - p.cushion.length - 2.0 * CUSHION_TRANSITION,
        );
        let x = |t: f64| mid + amp * (2.0 * std::f64::consts::PI * 2.0 * t).sin();
        let mut act = Actuator::new(p, x(0.0)).unwrap();
        let invariant = |x: f64, o: &Outputs| {
            let (v, _) = g.volumes(x, 0.0);
            [
                o.chamber1.pressure * (v[0] + v[1]).powf(n),
                o.chamber2.pressure * (v[2] + v[3]).powf(n),
            ]
        };
        let c0 = invariant(x(0.0), &act.outputs(&Inputs::default()));
        let mut worst: f64 = 0.0;
        run(
            &mut act,
            500,
            x,
            |_| 0.0,
            |t, o| {
                let c = invariant(x(t), o);
                for i in 0..2 {
                    worst = worst.max((c[i] / c0[i] - 1.0).abs());
                }
            },
        );
        println!("n = {n}: max |pV^n / (pV^n)_0 - 1| = {worst:.3e}");
        assert!(worst < 1e-4, "n = {n}: {worst}");
    }
}

/// Valve fully open, piston held: the initial port flows are eqs. 27-28 by hand (both
/// choked: supply into chamber 1 at ambient pressure, chamber 2 at 0.2 MPa to ambient).
#[test]
fn open_valve_initial_flow_by_hand() {
    let mut p = Parameters::default();
    let g = Geometry::new(&p);
    // Chamber 1 at ambient: F0 = (p_amb - p2)(A_p - A_r).
    p.initial.force = (p.ambient.pressure - p.initial.pressure2) * (g.a_p - g.a_r);
    let act = Actuator::new(p, 0.05).unwrap();
    let o0 = act.outputs(&Inputs::default());
    assert_relative_eq!(
        o0.chamber1.pressure,
        p.ambient.pressure,
        max_relative = 1e-12
    );
    let choked = 0.578_704 * (1.4 / rt(&p)).sqrt();
    let o = act.outputs(&Inputs {
        valve: inputs::Valve { command: 1.0 },
        piston: inputs::Piston {
            position: 0.05,
            ..Default::default()
        },
    });
    assert_relative_eq!(
        o.chamber1.mass_flow,
        1e-5 * choked * 310_000.0,
        max_relative = 1e-5
    );
    let out_area = series_area(1e-5, 3e-6);
    assert_relative_eq!(
        o.chamber2.mass_flow,
        -out_area * choked * 200_000.0,
        max_relative = 1e-5
    );
    // Half open: half the inflow (still choked).
    let half = act.outputs(&Inputs {
        valve: inputs::Valve { command: 0.5 },
        piston: inputs::Piston {
            position: 0.05,
            ..Default::default()
        },
    });
    assert_relative_eq!(
        half.chamber1.mass_flow,
        0.5 * o.chamber1.mass_flow,
        max_relative = 1e-12
    );
}

/// Mass balance over a run with valve switching and piston motion through both cushions.
#[test]
fn mass_balance_is_exact() {
    let p = Parameters::default();
    let x = |t: f64| 0.051 + 0.05 * (2.0 * std::f64::consts::PI * 0.7 * t).sin();
    let u = |t: f64| match (t / 0.25) as usize % 4 {
        0 => 1.0,
        2 => -0.6,
        _ => 0.0,
    };
    let mut act = Actuator::new(p, x(0.0)).unwrap();
    let m0 = act.outputs(&Inputs::default()).gas.mass;
    let mut worst: f64 = 0.0;
    let mut last = act.outputs(&Inputs::default());
    run(&mut act, 2000, x, u, |_, o| {
        let imbalance = (o.gas.mass - m0) - (o.supply.mass - o.exhaust.mass);
        worst = worst.max(imbalance.abs() / o.gas.mass);
        last = *o;
    });
    println!(
        "mass balance: worst relative {worst:.3e}, supply {:.4e} kg, exhaust {:.4e} kg",
        last.supply.mass, last.exhaust.mass
    );
    assert!(last.supply.mass > 1e-4 && last.exhaust.mass > 1e-4);
    assert!(worst < 1e-12, "{worst}");
}

/// Isothermal (n = 1) with the valve switching and the piston moving through the cushions:
/// the first law reduces to d(pV)/dt = R T0 mdot, so every volume keeps p V = m R T0 (the
/// masses are the integrator's quadratures, the pressures its states). Also: with a
/// cushion open the two pressures of its chamber stay within a few pascal. The masses are
/// quadratures outside the error control, so the bound is their integration error (7e-5
/// measured over this violent 1.5 s run).
#[test]
fn isothermal_volumes_keep_pv_equal_mrt() {
    let mut p = Parameters::default();
    p.gas.polytropic_exponent = 1.0;
    let g = Geometry::new(&p);
    let x = |t: f64| 0.051 + 0.05 * (2.0 * std::f64::consts::PI * 0.7 * t).sin();
    let u = |t: f64| {
        if ((t / 0.25) as usize).is_multiple_of(2) {
            1.0
        } else {
            -1.0
        }
    };
    let mut act = Actuator::new(p, x(0.0)).unwrap();
    let (mut worst, mut gap_drop): (f64, f64) = (0.0, 0.0);
    for k in 0..1500 {
        let t = k as f64 * H;
        let inputs = Inputs {
            valve: inputs::Valve { command: u(t) },
            piston: inputs::Piston {
                position: x(t),
                velocity: (x(t + H) - x(t)) / H,
                ..Default::default()
            },
        };
        act.step(&inputs, H).unwrap();
        let (vol, _) = g.volumes(x(t + H), 0.0);
        for ((pi, vi), mi) in act.pressures.iter().zip(vol).zip(act.masses) {
            worst = worst.max((pi * vi / (mi * rt(&p)) - 1.0).abs());
        }
        if x(t + H) > p.cushion.length + CUSHION_TRANSITION {
            gap_drop = gap_drop.max((act.pressures[0] - act.pressures[1]).abs());
        }
    }
    println!(
        "max |pV/(mRT) - 1| = {worst:.3e}; max |p1 - p1c| with the cushion open = {gap_drop:.2} Pa"
    );
    assert!(worst < 2e-4, "{worst}");
    assert!(gap_drop < 10.0, "{gap_drop}");
}

#[test]
fn rod_force_partials_match_central_differences() {
    let mut p = Parameters::default();
    p.initial.force = 150.0;
    let act = Actuator::new(p, 0.05).unwrap();
    let cases = [
        Inputs {
            valve: inputs::Valve { command: 0.3 },
            piston: inputs::Piston {
                position: 0.05,
                velocity: 0.02,
                effective_mass: 3.0,
                free_acceleration: 1.0,
            },
        },
        Inputs {
            valve: inputs::Valve { command: 0.0 },
            piston: inputs::Piston {
                position: 0.05,
                velocity: 0.0,
                effective_mass: 3.0,
                free_acceleration: -49.5,
            },
        },
        Inputs {
            valve: inputs::Valve { command: -0.2 },
            piston: inputs::Piston {
                position: 0.05,
                velocity: -0.1,
                effective_mass: 0.0,
                free_acceleration: 0.0,
            },
        },
    ];
    let steps = [1e-6, 1e-7, 1e-7, 1e-6, 1e-4];
    for inputs in cases {
        let partials = act.rod_force_partials(&inputs);
        for (i, d) in steps.iter().enumerate() {
            if i == 3 && inputs.piston.effective_mass == 0.0 {
                continue; // the model switches at mass 0: no derivative there (reported as 0)
            }
            let shifted = |s: f64| {
                let mut v = [
                    inputs.valve.command,
                    inputs.piston.position,
                    inputs.piston.velocity,
                    inputs.piston.effective_mass,
                    inputs.piston.free_acceleration,
                ];
                v[i] += s;
                let inp = Inputs {
                    valve: inputs::Valve { command: v[0] },
                    piston: inputs::Piston {
                        position: v[1],
                        velocity: v[2],
                        effective_mass: v[3],
                        free_acceleration: v[4],
                    },
                };
                act.outputs(&inp).rod.force
            };
            let fd = (shifted(*d) - shifted(-*d)) / (2.0 * d);
            assert!(
                (partials[i] - fd).abs() <= 1e-5 * fd.abs().max(1.0),
                "{inputs:?} input {i}: {} vs {fd}",
                partials[i]
            );
        }
    }
}

/// A point mass on the rod, valve closed, started slowly moving near rest, 1 ms loop.
/// Returns the number of friction sign changes and the final |velocity|.
fn point_mass_loop(connected: bool) -> (usize, f64) {
    let m = 3.0;
    let p = Parameters::default();
    let mut x = 0.05;
    let mut v = 0.01;
    let mut act = Actuator::new(p, x).unwrap();
    let mut changes = 0;
    let mut last_sign = 0.0;
    for _ in 0..2000 {
        let inputs = moving(x, v, if connected { m } else { 0.0 });
        let out = act.outputs(&inputs);
        act.step(&inputs, H).unwrap();
        let sign = out.friction.force.signum();
        if out.friction.force != 0.0 && sign != last_sign && last_sign != 0.0 {
            changes += 1;
        }
        if out.friction.force != 0.0 {
            last_sign = sign;
        }
        x += v * H;
        v += H * out.rod.force / m;
    }
    (changes, v.abs())
}

#[test]
fn explicit_coupling_chatters_implicit_comes_to_rest() {
    let (chatter, v_free) = point_mass_loop(false);
    let (calm, v_rest) = point_mass_loop(true);
    println!("unconnected: {chatter} sign changes, |v| = {v_free:.3e}; connected: {calm}, |v| = {v_rest:.3e}");
    assert!(chatter > 1000, "{chatter}");
    assert!(v_rest < 1e-9, "{v_rest}");
}

/// The piston runs into the cap-end cushion and out again; no pressure jumps at
/// engagement or release (each step's change is no spike against its neighbours), and
/// the cushion pressure tracks the chamber's while the cushion is open.
#[test]
fn pressures_continuous_through_cushion() {
    let p = Parameters::default();
    // Down from 0.04 m to 0.008 m and back at 0.05 m/s, valve closed.
    let x = |t: f64| 0.024 + (0.016 - 0.05 * t).abs();
    let mut act = Actuator::new(p, x(0.0)).unwrap();
    let mut series = Vec::new();
    let mut open_gap: f64 = 0.0;
    run(
        &mut act,
        640,
        x,
        |_| 0.0,
        |t, o| {
            series.push((o.chamber1.pressure, o.cushion1.pressure));
            if x(t) > p.cushion.length + CUSHION_TRANSITION {
                open_gap = open_gap.max((o.chamber1.pressure - o.cushion1.pressure).abs());
            }
        },
    );
    let peak = series.iter().map(|s| s.1).fold(0.0, f64::max);
    println!("cushion peak {peak:.0} Pa, max |p1 - p1c| while open {open_gap:.3e} Pa");
    assert!(
        peak > 1.5 * series[0].1,
        "cushion must compress the trapped gas"
    );
    for which in 0..2 {
        let d: Vec<f64> = series
            .windows(2)
            .map(|w| {
                if which == 0 {
                    w[1].0 - w[0].0
                } else {
                    w[1].1 - w[0].1
                }
            })
            .collect();
        for k in 1..d.len() - 1 {
            let neighbours = d[k - 1].abs().max(d[k + 1].abs());
            assert!(
                d[k].abs() <= 2.0 * neighbours + 1.0,
                "jump at step {k}: {} vs {neighbours}",
                d[k]
            );
        }
    }
    assert!(open_gap < 50.0, "{open_gap}");
}

#[test]
fn bad_inputs_are_rejected_by_name() {
    let act = Actuator::new(Parameters::default(), 0.05).unwrap();
    let ok = Inputs {
        piston: inputs::Piston {
            position: 0.05,
            ..Default::default()
        },
        ..Default::default()
    };
    assert!(act.check_inputs(&ok).is_ok());
    let bad = [
        (
            Inputs {
                valve: inputs::Valve { command: 1.5 },
                piston: ok.piston,
            },
            "valve.command",
        ),
        (
            Inputs {
                valve: ok.valve,
                piston: inputs::Piston {
                    velocity: f64::NAN,
                    ..ok.piston
                },
            },
            "piston.velocity",
        ),
        (
            Inputs {
                valve: ok.valve,
                piston: inputs::Piston {
                    position: 0.2,
                    ..ok.piston
                },
            },
            "piston.position",
        ),
        (
            Inputs {
                valve: ok.valve,
                piston: inputs::Piston {
                    effective_mass: -1.0,
                    ..ok.piston
                },
            },
            "piston.effectiveMass",
        ),
    ];
    for (inputs, name) in bad {
        let err = act.check_inputs(&inputs).unwrap_err();
        assert!(matches!(err, Error::InvalidInput { name: n, .. } if n == name));
        assert!(err.to_string().starts_with(name), "{err}");
        let o = act.outputs(&inputs);
        assert!([o.rod.force, o.friction.force, o.chamber1.mass_flow]
            .iter()
            .all(|v| v.is_finite()));
    }
    assert!(Actuator::new(Parameters::default(), 0.5).is_err());
    let mut p = Parameters::default();
    p.initial.force = -1e4;
    assert!(Actuator::new(p, 0.05)
        .unwrap_err()
        .to_string()
        .starts_with("initial.force = -10000 N needs a chamber 1 pressure"));
}

#[test]
fn snapshot_restores_identical_continuation() {
    let mut a = Actuator::new(Parameters::default(), 0.05).unwrap();
    let inputs = Inputs {
        valve: inputs::Valve { command: 0.8 },
        piston: inputs::Piston {
            position: 0.05,
            velocity: 0.05,
            ..Default::default()
        },
    };
    a.step(&inputs, H).unwrap();
    let bytes = postcard::to_stdvec(&a).unwrap();
    let mut b: Actuator = postcard::from_bytes(&bytes).unwrap();
    let next = Inputs {
        valve: inputs.valve,
        piston: inputs::Piston {
            position: 0.05 + 0.05 * H,
            ..inputs.piston
        },
    };
    a.step(&next, H).unwrap();
    b.step(&next, H).unwrap();
    assert_eq!(a.outputs(&next), b.outputs(&next));
}

/// Rod work: at constant pressures and velocity it is the force times the distance.
#[test]
fn rod_work_accumulates_force_times_velocity() {
    let mut p = Parameters::default();
    p.initial.force = 200.0;
    let mut act = Actuator::new(p, 0.05).unwrap();
    let inputs = Inputs {
        piston: inputs::Piston {
            position: 0.05,
            velocity: 0.0,
            ..Default::default()
        },
        ..Default::default()
    };
    act.step(&inputs, H).unwrap();
    assert_eq!(act.outputs(&inputs).rod.work, 0.0);
    let moving = Inputs {
        valve: inputs.valve,
        piston: inputs::Piston {
            velocity: 0.1,
            ..inputs.piston
        },
    };
    let f = act.outputs(&moving).rod.force;
    act.step(&moving, H).unwrap();
    assert_relative_eq!(
        act.outputs(&moving).rod.work,
        f * 0.1 * H,
        max_relative = 1e-14
    );
}

/// A piston driven far faster than the gas can follow (100 m/s, the top of piston.velocity's
/// range, valve open either way) once returned with negative gas masses and pressures of
/// 1e9 Pa, a state the actuator then refused to restore. Such a step now either fails and
/// leaves the actuator as it was, or reaches a state the actuator restores.
#[test]
fn a_step_the_gas_cannot_follow_fails_and_leaves_the_state_as_it_was() {
    let p = Parameters::default();
    for command in [-1.0, 1.0] {
        for velocity in [-100.0, 100.0] {
            let mut act = Actuator::new(p, 0.5 * p.cylinder.stroke).unwrap();
            let inputs = Inputs {
                valve: inputs::Valve { command },
                piston: inputs::Piston {
                    position: 0.5 * p.cylinder.stroke,
                    velocity,
                    ..Default::default()
                },
            };
            let before = act.clone();
            match act.step(&inputs, 1e-3) {
                Ok(()) => {
                    let fresh = Actuator::new(p, 0.5 * p.cylinder.stroke).unwrap();
                    act.check_against(&fresh)
                        .expect("a state it reached is sound");
                }
                Err(e) => {
                    assert!(matches!(e, Error::GasOverdrawn { .. }), "{e}");
                    assert!(e.to_string().contains("cannot follow"), "{e}");
                    assert_eq!(act.pressures, before.pressures);
                    assert_eq!(act.masses, before.masses);
                }
            }
        }
    }
}

/// The force law's coefficients against finite differences of the actuator itself: the
/// stiffness is the pressure force's fall as the volumes move along their polytropes, the rate
/// the force's change over a short step with the piston held, and the law's point the
/// position the volumes are at.
#[test]
fn the_force_law_is_the_actuators_own_linearization() {
    let p = Parameters::default();
    for (x, command) in [(0.05, 1.0), (0.0205, -1.0), (0.09, 0.4)] {
        let mut act = Actuator::new(p, x).unwrap();
        let inputs = Inputs {
            valve: inputs::Valve { command },
            piston: inputs::Piston {
                position: x,
                ..Default::default()
            },
        };
        act.step(&inputs, 2e-3).unwrap();
        let law = act.force_law(&inputs);
        assert_eq!(law.position, x);
        assert_eq!(law.force, act.outputs(&inputs).rod.force);
        let moved = |dx: f64| {
            let mut a = act.clone();
            a.move_volumes(x, x + dx);
            a.pressure_force()
        };
        let d = 1e-6;
        let stiffness = (moved(-d) - moved(d)) / (2.0 * d);
        assert_relative_eq!(law.stiffness, stiffness, max_relative = 1e-6);
        let h = 1e-7;
        let mut later = act.clone();
        later.step(&inputs, h).unwrap();
        let rate = (later.pressure_force() - act.pressure_force()) / h;
        assert_relative_eq!(law.rate, rate, max_relative = 1e-3);
    }
}

/// The banded damping: eq. 45's slope at the law's velocity, and over the fitted span the law's
/// friction change within a few percent of eq. 45's, where a linear law would be many times off.
#[test]
fn the_banded_damping_follows_eq_45_over_the_span() {
    let p = Parameters::default();
    let f = p.friction;
    let act = Actuator::new(p, 0.05).unwrap();
    let law = act.force_law(&Inputs {
        piston: inputs::Piston {
            position: 0.05,
            ..Default::default()
        },
        ..Default::default()
    });
    assert_relative_eq!(law.damping, f.slope(0.0), max_relative = 1e-12);
    assert!(law.damping_band > 0.0 && law.far_damping < 0.1 * law.damping);
    let v = LAW_BAND_FIT;
    let friction = f.force(v) - f.force(0.0);
    let by_law = law.at(0.0, 0.05, 0.0) - law.at(0.0, 0.05, v);
    assert!(
        (by_law - friction).abs() < 0.05 * friction,
        "{by_law} vs {friction}"
    );
    assert!(law.damping * v > 5.0 * friction);
}

/// The law's spring is reported only where the volumes are where the master put the piston:
/// not before the first step, not after a leap the volumes followed only in part, and again
/// once the path starts where the master says.
#[test]
fn the_law_leaves_the_spring_out_where_the_volumes_are_not_at_the_masters_piston() {
    let p = Parameters::default();
    let mut act = Actuator::new(p, 0.05).unwrap();
    let at = |position: f64| Inputs {
        piston: inputs::Piston {
            position,
            ..Default::default()
        },
        ..Default::default()
    };
    assert_eq!(
        act.force_law(&at(0.05)).stiffness,
        0.0,
        "before the first step"
    );
    act.step(&at(0.05), 1e-3).unwrap();
    assert!(act.force_law(&at(0.05)).stiffness > 1e4);
    act.step(&at(0.0), 1e-3).unwrap();
    assert_eq!(act.force_law(&at(0.0)).stiffness, 0.0, "after a leap");
    act.step(&at(0.0), 1e-3).unwrap();
    assert!(
        act.force_law(&at(0.0)).stiffness > 1e4,
        "the path starts there now"
    );
}

/// d rod.force/dt against the force's own change over a short step: the valve opened on a
/// piston at rest (unconnected: the friction at rest is 0, the rod force the pressure force).
#[test]
fn rod_force_rate_matches_a_finite_difference() {
    let p = Parameters::default();
    for command in [0.6, -0.4] {
        let mut act = Actuator::new(p, 0.05).unwrap();
        let inputs = Inputs {
            valve: inputs::Valve { command },
            piston: inputs::Piston {
                position: 0.05,
                ..Default::default()
            },
        };
        let rate = act.rod_force_rate(&inputs);
        let f0 = act.outputs(&inputs).rod.force;
        let dt = 1e-7;
        act.step(&inputs, dt).unwrap();
        let fd = (act.outputs(&inputs).rod.force - f0) / dt;
        assert!(rate.abs() > 1e3, "the valve moves the force: {rate} N/s");
        assert_relative_eq!(rate, fd, max_relative = 1e-3);
    }
}

/// A piston accelerating over one step matches the same parabola followed by many short
/// steps at constant velocity (each at the parabola's position and mean velocity there).
#[test]
fn an_accelerating_piston_is_the_limit_of_short_linear_steps() {
    let p = Parameters::default();
    let (x0, v0, a, h, pieces) = (0.03, 0.2, 30.0, 0.01, 400);
    let inputs = Inputs {
        valve: inputs::Valve { command: 0.5 },
        piston: inputs::Piston {
            position: x0,
            velocity: v0,
            ..Default::default()
        },
    };
    let mut curved = Actuator::new(p, x0).unwrap();
    let mut pieced = curved.clone();
    let mut straight = curved.clone();
    curved.step_accelerating(&inputs, a, h).unwrap();
    straight.step(&inputs, h).unwrap();
    let dt = h / pieces as f64;
    for k in 0..pieces {
        let s = k as f64 * dt;
        let piece = Inputs {
            valve: inputs.valve,
            piston: inputs::Piston {
                position: x0 + v0 * s + 0.5 * a * s * s,
                velocity: v0 + a * (s + 0.5 * dt),
                ..inputs.piston
            },
        };
        pieced.step(&piece, dt).unwrap();
    }
    let p2 = |act: &Actuator| act.outputs(&inputs).chamber2.pressure;
    let (off, effect) = (
        (p2(&curved) - p2(&pieced)).abs(),
        (p2(&straight) - p2(&pieced)).abs(),
    );
    println!("curved vs pieced {off:.3e} Pa, straight vs pieced {effect:.3e} Pa");
    assert!(effect > 100.0, "the acceleration matters: {effect} Pa");
    assert!(off < 1e-2 * effect, "{off} against {effect}");
}
