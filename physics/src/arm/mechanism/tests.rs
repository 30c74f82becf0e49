//! Tests of the mechanism against independent truth: loop closure, finite differences, energy.

use super::jet::unit;
use super::*;
use crate::arm::types::{Parameters, Value};
use nalgebra::Vector2;

const STROKE: f64 = 0.102;

fn default_mechanism() -> Mechanism {
    Mechanism::new(parameters::Mechanism::default(), STROKE).expect("default geometry assembles")
}

/// θ6 values over the working range, visited out of order to exercise warm start and fallback.
fn scattered_theta6(m: &Mechanism) -> Vec<f64> {
    let (lo, hi) = m.theta6_range();
    let n = 21;
    (0..n)
        .map(|i| {
            let k = (i * 8) % n; // 8 and 21 are coprime: a permutation of 0..n
            lo + (hi - lo) * k as f64 / (n - 1) as f64
        })
        .collect()
}

#[test]
fn loop_closure_holds_to_round_off() {
    let m = default_mechanism();
    let p = *m.params();
    let o4 = Vector2::new(p.crank_pivot_x, p.crank_pivot_y);
    let mut worst: f64 = 0.0;
    for theta6 in scattered_theta6(&m) {
        let pose = m.pose(theta6).unwrap();
        // The loop written out again from the returned angles.
        let closure = p.base_pin_radius * unit(theta6 + p.base_pin_angle)
            - o4
            - p.crank_radius * unit(pose.theta4.value)
            - p.coupler_length * unit(pose.theta5.value);
        worst = worst.max(closure.norm()).max(pose.loop_residual);
    }
    eprintln!("worst loop-closure residual {worst:e} m");
    assert!(worst < 1e-14, "{worst}");
}

#[test]
fn derivatives_match_central_differences() {
    let m = default_mechanism();
    let h = 1e-4;
    let mut worst = (0.0f64, 0.0f64);
    for theta6 in scattered_theta6(&m) {
        let (minus, here, plus) = (
            m.pose(theta6 - h).unwrap(),
            m.pose(theta6).unwrap(),
            m.pose(theta6 + h).unwrap(),
        );
        let values = |q: &Pose| [q.x, q.theta2.value, q.theta4.value, q.theta5.value];
        let firsts = [
            here.dx_dtheta6,
            here.theta2.d1,
            here.theta4.d1,
            here.theta5.d1,
        ];
        let seconds = [
            here.d2x_dtheta6,
            here.theta2.d2,
            here.theta4.d2,
            here.theta5.d2,
        ];
        let (vm, v0, vp) = (values(&minus), values(&here), values(&plus));
        for k in 0..4 {
            let d1 = (vp[k] - vm[k]) / (2.0 * h);
            let d2 = (vp[k] - 2.0 * v0[k] + vm[k]) / (h * h);
            worst.0 = worst.0.max((firsts[k] - d1).abs());
            worst.1 = worst.1.max((seconds[k] - d2).abs());
        }
    }
    eprintln!(
        "worst |analytic - FD|: first {:e}, second {:e}",
        worst.0, worst.1
    );
    assert!(worst.0 < 1e-8 && worst.1 < 1e-6, "{worst:?}");
}

#[test]
fn theta6_at_inverts_pose() {
    let m = default_mechanism();
    let margin = m.params().stroke_margin;
    for x in [
        -margin,
        0.0,
        0.013,
        STROKE / 2.0,
        0.09,
        STROKE,
        STROKE + margin,
    ] {
        let theta6 = m.theta6_at(x).unwrap();
        let back = m.pose(theta6).unwrap().x;
        assert!((back - x).abs() < 1e-12, "x {x}: {back}");
    }
    assert!(m.theta6_at(f64::NAN).is_err());
}

#[test]
fn warm_start_does_not_change_the_solution() {
    let far = default_mechanism();
    let near = default_mechanism();
    let (lo, hi) = far.theta6_range();
    for theta6 in [lo, 0.1, hi, -0.2, lo] {
        far.pose(-theta6).unwrap(); // leave the warm start on the other side
        near.pose(theta6 - 1e-3).unwrap();
        let (a, b) = (far.pose(theta6).unwrap(), near.pose(theta6).unwrap());
        assert!((a.x - b.x).abs() < 1e-14 && (a.theta4.value - b.theta4.value).abs() < 1e-13);
    }
}

#[test]
fn default_design_meets_the_criteria() {
    let m = default_mechanism();
    let deg = |r: f64| r.to_degrees();
    let (at_zero, at_mid, at_full) = (
        m.theta6_at(0.0).unwrap(),
        m.theta6_at(STROKE / 2.0).unwrap(),
        m.theta6_at(STROKE).unwrap(),
    );
    eprintln!(
        "theta6: retracted {:.2} deg, mid {:.2e} deg, extended {:.2} deg",
        deg(at_zero),
        deg(at_mid),
        deg(at_full)
    );
    assert!((-35.0..-25.0).contains(&deg(at_zero)));
    assert!((25.0..35.0).contains(&deg(at_full)));
    assert!(at_mid.abs() < 1e-9, "horizontal at mid-stroke: {at_mid}");
    let (lo, hi) = m.theta6_range();
    let mut least = [f64::INFINITY; 3];
    let mut min_lever = f64::INFINITY;
    let n = 200;
    for i in 0..=n {
        let pose = m.pose(lo + (hi - lo) * i as f64 / n as f64).unwrap();
        let angles = [
            pose.transmission_rod_crank,
            pose.transmission_coupler_base,
            pose.transmission_coupler_crank,
        ];
        for (l, a) in least.iter_mut().zip(angles) {
            *l = l.min(deg(a));
        }
        min_lever = min_lever.min(pose.dx_dtheta6);
    }
    eprintln!(
        "least transmission angles (rod-crank, coupler-base, coupler-crank) {least:.1?} deg, \
         least dX/dtheta6 {min_lever:.4} m/rad"
    );
    assert!(least.iter().all(|&a| a > 35.0), "{least:?}");
    assert!(min_lever > 0.0, "extending raises the arm, no toggle");
}

#[test]
fn geometries_that_cannot_work_are_rejected() {
    let with = |name: &str, value: f64| {
        let mut p = Parameters::default();
        p.set(name, Value::Real(value)).unwrap();
        Mechanism::new(p.mechanism, STROKE)
    };
    let short = with("mechanism.couplerLength", 0.05)
        .unwrap_err()
        .to_string();
    assert!(short.contains("mechanism.couplerLength"), "{short}");
    let reversed = with("mechanism.crankRodAngle", -std::f64::consts::FRAC_PI_2)
        .unwrap_err()
        .to_string();
    assert!(reversed.contains("mechanism.crankRodAngle"), "{reversed}");
    // Assembles at mid-stroke but a 0.4 m stroke would drive the four-bar through its limits.
    let long = Mechanism::new(parameters::Mechanism::default(), 0.4).unwrap_err();
    assert!(matches!(long, Error::Unreachable { .. }), "{long}");
    let long = long.to_string();
    assert!(long.contains("cylinder.stroke"), "{long}");
    let none = Mechanism::new(parameters::Mechanism::default(), 0.0)
        .unwrap_err()
        .to_string();
    assert!(none.contains("cylinder.stroke"), "{none}");
    assert!(default_mechanism().with_gravity(f64::NAN).is_err());
}

/// Centres of mass and angles of links 2–5, written out from the link geometry and the pose's
/// angles only (not through the jets that `reduce` uses).
fn bodies_by_hand(m: &Mechanism, theta6: f64) -> [(f64, f64, Vector2<f64>, f64); 4] {
    let p = m.params();
    let pose = m.pose(theta6).unwrap();
    let (t2, t4, t5) = (pose.theta2.value, pose.theta4.value, pose.theta5.value);
    let a = Vector2::new(p.barrel_pivot_x, p.barrel_pivot_y);
    let o4 = Vector2::new(p.crank_pivot_x, p.crank_pivot_y);
    let b = o4 + p.crank_rod_radius * unit(t4 + p.crank_rod_angle);
    let c = o4 + p.crank_radius * unit(t4);
    [
        (
            p.barrel_mass,
            p.barrel_inertia,
            a + p.barrel_center_of_mass * unit(t2),
            t2,
        ),
        (
            p.rod_mass,
            p.rod_inertia,
            b - p.rod_center_of_mass * unit(t2),
            t2,
        ),
        (
            p.crank_mass,
            p.crank_inertia,
            o4 + p.crank_center_of_mass_radius * unit(t4 + p.crank_center_of_mass_angle),
            t4,
        ),
        (
            p.coupler_mass,
            p.coupler_inertia,
            c + p.coupler_center_of_mass * unit(t5),
            t5,
        ),
    ]
}

#[test]
fn reduced_inertia_matches_link_velocities_by_finite_differences() {
    let m = default_mechanism().with_gravity(9.81).unwrap();
    let h = 1e-5;
    for theta6 in scattered_theta6(&m) {
        let r = m.reduced_inertia(theta6).unwrap();
        let (minus, here, plus) = (
            bodies_by_hand(&m, theta6 - h),
            bodies_by_hand(&m, theta6),
            bodies_by_hand(&m, theta6 + h),
        );
        let mut j = 0.0;
        let mut v = 0.0;
        for k in 0..4 {
            let (mass, inertia, center, _) = here[k];
            let velocity = (plus[k].2 - minus[k].2) / (2.0 * h);
            let omega = (plus[k].3 - minus[k].3) / (2.0 * h);
            j += mass * velocity.norm_squared() + inertia * omega * omega;
            v += mass * 9.81 * center.y;
        }
        assert!((r.j - j).abs() < 1e-8 * j, "J {} vs {}", r.j, j);
        assert!((r.v - v).abs() < 1e-12, "V {} vs {}", r.v, v);
    }
}

#[test]
fn reduced_derivatives_match_central_differences() {
    let m = default_mechanism();
    let h = 1e-5;
    for theta6 in scattered_theta6(&m) {
        let (minus, here, plus) = (
            m.reduced_inertia(theta6 - h).unwrap(),
            m.reduced_inertia(theta6).unwrap(),
            m.reduced_inertia(theta6 + h).unwrap(),
        );
        let dj = (plus.j - minus.j) / (2.0 * h);
        let dv = (plus.v - minus.v) / (2.0 * h);
        assert!(
            (here.dj_dtheta6 - dj).abs() < 1e-8,
            "{} vs {dj}",
            here.dj_dtheta6
        );
        assert!(
            (here.dv_dtheta6 - dv).abs() < 1e-7,
            "{} vs {dv}",
            here.dv_dtheta6
        );
    }
}

/// The mechanism alone, with a rocker inertia on θ6, under a constant rod force, integrated by
/// RK4: kinetic plus potential energy grows by exactly the work F·ΔX of the rod force.
#[test]
fn energy_changes_by_the_work_of_the_rod_force() {
    const ROCKER_INERTIA: f64 = 0.02; // kg·m², a stand-in for base and arm
    const ROD_FORCE: f64 = 60.0; // N
    const STEP: f64 = 1e-4; // s
    let m = default_mechanism();
    let acceleration = |theta6: f64, rate: f64| {
        let pose = m.pose(theta6).unwrap();
        let r = m.reduce(&pose);
        (ROD_FORCE * pose.dx_dtheta6 + r.generalized_force(rate)) / (r.j + ROCKER_INERTIA)
    };
    let energy = |theta6: f64, rate: f64| {
        let r = m.reduced_inertia(theta6).unwrap();
        r.kinetic_energy(rate) + 0.5 * ROCKER_INERTIA * rate * rate + r.v
    };
    let start = m.theta6_at(0.01).unwrap();
    let (x0, e0) = (m.pose(start).unwrap().x, energy(start, 0.0));
    let (mut theta6, mut rate) = (start, 0.0);
    let mut worst: f64 = 0.0;
    let mut x = x0;
    while x < STROKE - 0.01 {
        let k1 = (rate, acceleration(theta6, rate));
        let k2 = (
            rate + 0.5 * STEP * k1.1,
            acceleration(theta6 + 0.5 * STEP * k1.0, rate + 0.5 * STEP * k1.1),
        );
        let k3 = (
            rate + 0.5 * STEP * k2.1,
            acceleration(theta6 + 0.5 * STEP * k2.0, rate + 0.5 * STEP * k2.1),
        );
        let k4 = (
            rate + STEP * k3.1,
            acceleration(theta6 + STEP * k3.0, rate + STEP * k3.1),
        );
        theta6 += STEP / 6.0 * (k1.0 + 2.0 * k2.0 + 2.0 * k3.0 + k4.0);
        rate += STEP / 6.0 * (k1.1 + 2.0 * k2.1 + 2.0 * k3.1 + k4.1);
        x = m.pose(theta6).unwrap().x;
        let work = ROD_FORCE * (x - x0);
        worst = worst.max((energy(theta6, rate) - e0 - work).abs() / work.max(1e-3));
    }
    eprintln!("relative energy balance error {worst:e}, final rate {rate:.3} rad/s");
    assert!(rate > 1.0, "the mechanism moved");
    assert!(worst < 1e-10, "{worst}");
}

#[test]
fn state_round_trips_through_serde() {
    let m = default_mechanism();
    m.pose(0.3).unwrap();
    let bytes = postcard::to_stdvec(&m).unwrap();
    let back: Mechanism = postcard::from_bytes(&bytes).unwrap();
    assert_eq!(back.pose(0.31).unwrap(), m.pose(0.31).unwrap());
}

/// Unknown pin reactions of the Newton–Euler check, as indices into the unknown vector.
const R_A: usize = 0; // ground on barrel at A (x, y)
const N_AXIS: usize = 2; // barrel on rod, normal to the axis, at A (rod gets minus)
const M_AXIS: usize = 3; // barrel on rod, couple of the prismatic joint (rod gets minus)
const R_B: usize = 4; // crank on rod at B (x, y)
const R_O4: usize = 6; // ground on crank at O4 (x, y)
const R_C: usize = 8; // coupler on crank at C (x, y)
const R_D: usize = 10; // base on coupler at D (x, y)

/// Force (x, y), moment about O, for one link: unknown coefficients and the known right side.
struct Balance {
    rows: [[f64; 12]; 3],
    known: [f64; 3],
}

impl Balance {
    fn new() -> Self {
        Self {
            rows: [[0.0; 12]; 3],
            known: [0.0; 3],
        }
    }
    fn unknown_force(&mut self, index: usize, at: Vector2<f64>, sign: f64) {
        self.rows[0][index] += sign;
        self.rows[1][index + 1] += sign;
        self.rows[2][index] -= sign * at.y;
        self.rows[2][index + 1] += sign * at.x;
    }
    fn unknown_along(&mut self, index: usize, at: Vector2<f64>, dir: Vector2<f64>, sign: f64) {
        self.rows[0][index] += sign * dir.x;
        self.rows[1][index] += sign * dir.y;
        self.rows[2][index] += sign * (at.x * dir.y - at.y * dir.x);
    }
    fn unknown_couple(&mut self, index: usize, sign: f64) {
        self.rows[2][index] += sign;
    }
    fn known_force(&mut self, force: Vector2<f64>, at: Vector2<f64>) {
        self.known[0] -= force.x;
        self.known[1] -= force.y;
        self.known[2] -= at.x * force.y - at.y * force.x;
    }
}

/// Eq. 47 for links 2–5 one by one (d'Alembert form, pin reactions solved for) gives the torque
/// the links exert on the base; it must equal the reduced form F·X' − J θ̈6 − ½ J' θ̇6² − V'.
#[test]
fn newton_euler_per_link_agrees_with_the_reduced_form() {
    use nalgebra::{SMatrix, SVector};
    const GRAVITY: f64 = 9.81;
    const ROD_FORCE: f64 = 80.0;
    let m = default_mechanism().with_gravity(GRAVITY).unwrap();
    let p = *m.params();
    let a = Vector2::new(p.barrel_pivot_x, p.barrel_pivot_y);
    let o4 = Vector2::new(p.crank_pivot_x, p.crank_pivot_y);
    for (theta6, rate, accel) in [(-0.45, 3.0, -20.0), (0.0, -1.5, 40.0), (0.5, 6.0, 5.0)] {
        let pose = m.pose(theta6).unwrap();
        let (b, c) = (pose.b.p, pose.c.p);
        let d = p.base_pin_radius * unit(theta6 + p.base_pin_angle);
        let axis = unit(pose.theta2.value);
        let normal = Vector2::new(-axis.y, axis.x);
        let mut links = [
            Balance::new(),
            Balance::new(),
            Balance::new(),
            Balance::new(),
        ];
        for (balance, body) in links.iter_mut().zip(m.bodies(&pose)) {
            let acc = body.center.d1 * accel + body.center.d2 * rate * rate;
            let alpha = body.angle.d1 * accel + body.angle.d2 * rate * rate;
            let g = body.center.p;
            balance.known_force(
                -body.mass * acc + Vector2::new(0.0, -body.mass * GRAVITY),
                g,
            );
            balance.known[2] += body.inertia * alpha; // inertia couple −I α moved to the right
        }
        let [barrel, rod, crank, coupler] = &mut links;
        barrel.unknown_force(R_A, a, 1.0);
        barrel.unknown_along(N_AXIS, a, normal, 1.0);
        barrel.unknown_couple(M_AXIS, 1.0);
        barrel.known_force(-ROD_FORCE * axis, a);
        rod.unknown_along(N_AXIS, a, normal, -1.0);
        rod.unknown_couple(M_AXIS, -1.0);
        rod.known_force(ROD_FORCE * axis, a);
        rod.unknown_force(R_B, b, 1.0);
        crank.unknown_force(R_O4, o4, 1.0);
        crank.unknown_force(R_B, b, -1.0);
        crank.unknown_force(R_C, c, 1.0);
        coupler.unknown_force(R_C, c, -1.0);
        coupler.unknown_force(R_D, d, 1.0);
        let mut matrix = SMatrix::<f64, 12, 12>::zeros();
        let mut rhs = SVector::<f64, 12>::zeros();
        for (k, balance) in links.iter().enumerate() {
            for row in 0..3 {
                for col in 0..12 {
                    matrix[(3 * k + row, col)] = balance.rows[row][col];
                }
                rhs[3 * k + row] = balance.known[row];
            }
        }
        let reactions = matrix.lu().solve(&rhs).expect("statically determinate");
        let on_base = -(d.x * reactions[R_D + 1] - d.y * reactions[R_D]);
        let r = m.reduce(&pose);
        let reduced = ROD_FORCE * pose.dx_dtheta6 - r.j * accel + r.generalized_force(rate);
        assert!((on_base - reduced).abs() < 1e-10, "{on_base} vs {reduced}");
    }
}

#[test]
fn unreachable_theta6_is_an_error_and_leaves_the_solver_usable() {
    let m = default_mechanism();
    let before = m.pose(0.2).unwrap();
    // The default four-bar lets the base turn all the way round (see geometry.rs), so only a
    // θ6 beyond the search span, or not a number, has no pose.
    for theta6 in [4.0, -4.0, 1e9, f64::INFINITY, f64::NAN] {
        assert!(m.pose(theta6).is_err(), "theta6 = {theta6}");
    }
    assert!(
        m.theta6_at(1.0).is_err(),
        "X = 1 m is far beyond the linkage"
    );
    assert_eq!(m.pose(0.2).unwrap().x, before.x);
}
