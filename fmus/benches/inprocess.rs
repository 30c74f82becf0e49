//! The models' own cost, without the FMI layer: one 1 ms step of the arm at 1, 4 and 8 modes and
//! of the actuator, in-process, and the solver work behind it (printed once per model: internal
//! steps, Newton iterations, Jacobians, factorizations per 1 ms step). `cargo bench --bench
//! inprocess`; compare with `fmu_steps` (the same through the C API) in the same run.

use criterion::{criterion_group, criterion_main, Criterion};
use physics::actuator::types::{Inputs, Parameters as ActuatorParams};
use physics::actuator::Actuator;
use physics::arm::model::FlexibleArm;
use physics::arm::types::Parameters;
use std::f64::consts::PI;

const H: f64 = 1e-3;
/// Steps over which the work per step is counted (10 s of simulated time).
const COUNTED: usize = 10_000;

/// The arm driven by its static force + 10 N · sin(2π · 1 Hz · t), as in `fmu_steps`: X swings
/// over most of the stroke without touching the end stops.
fn arm_run(modes: i32) -> (FlexibleArm, impl FnMut(&mut FlexibleArm)) {
    let mut c = Parameters::default();
    c.arm.modes = modes;
    let arm = FlexibleArm::new(c).expect("default configuration");
    let f0 = arm.static_force();
    let mut k = 0usize;
    let step = move |arm: &mut FlexibleArm| {
        let t = k as f64 * H;
        arm.step(f0 + 10.0 * (2.0 * PI * t).sin(), H)
            .expect("arm step");
        k += 1;
    };
    (arm, step)
}

fn arm(c: &mut Criterion) {
    for modes in [1, 4, 8] {
        let (mut arm, mut step) = arm_run(modes);
        for _ in 0..COUNTED {
            step(&mut arm);
        }
        let s = arm.solver_stats();
        let per = |n: u64| n as f64 / COUNTED as f64;
        println!(
            "arm, {modes} modes, per 1 ms step: {:.2} Radau steps, {:.2} Newton iterations, {:.4} Jacobians, {:.4} factorizations",
            per(s.steps),
            per(s.newton_iterations),
            per(s.jacobian_evaluations),
            per(s.factorizations)
        );
        let (mut arm, mut step) = arm_run(modes);
        c.bench_function(&format!("arm_inprocess_1ms_{modes}_modes"), |b| {
            b.iter(|| step(&mut arm))
        });
    }
}

/// The actuator's inputs at `t`: the valve extends, holds, retracts, holds (0.5 s each) while the
/// piston follows a sinusoid over most of the stroke.
fn actuator_inputs(t: f64) -> Inputs {
    let w = PI;
    let mut inputs = Inputs::at_rest(0.051 + 0.035 * (w * t).sin());
    inputs.valve.command = [1.0, 0.0, -1.0, 0.0][(t / 0.5) as usize % 4];
    inputs.piston.velocity = 0.035 * w * (w * t).cos();
    inputs
}

fn actuator(c: &mut Criterion) {
    let new = || Actuator::new(ActuatorParams::default(), 0.051).expect("default parameters");
    let mut act = new();
    let (mut substeps, mut jacobians) = (0, 0);
    for k in 0..COUNTED {
        act.step(&actuator_inputs(k as f64 * H), H)
            .expect("actuator step");
        let r = act.last_report();
        substeps += r.stats.steps;
        jacobians += r.stats.jacobian_evaluations;
    }
    println!(
        "actuator, per 1 ms step: {:.3} TR-BDF2 substeps, {:.3} Jacobians",
        substeps as f64 / COUNTED as f64,
        jacobians as f64 / COUNTED as f64
    );
    let mut act = new();
    let mut k = 0usize;
    c.bench_function("actuator_inprocess_1ms", |b| {
        b.iter(|| {
            act.step(&actuator_inputs(k as f64 * H), H)
                .expect("actuator step");
            k = (k + 1) % COUNTED;
        })
    });
}

criterion_group!(benches, arm, actuator);
criterion_main!(benches);
