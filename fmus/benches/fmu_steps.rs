//! What one `fmi2DoStep` costs, through the C API of the release libraries (libloading), as a
//! master pays it. `cargo bench -p fmus --bench fmu_steps`; the figures are in
//! docs/performance.md. With `FMU_BASELINE=DIR` (a folder holding `libPneumaticActuator.so` and
//! `libFlexibleArm.so` built from another commit, same interface) each one-step figure is also
//! measured for those libraries in the same run, so the two compare under the same load.

#[path = "../tests/common/mod.rs"]
mod common;

use common::{vr, Fmu, Instance, OK};
use criterion::{criterion_group, criterion_main, Criterion};
use std::f64::consts::PI;
use std::time::{Duration, Instant};

const H: f64 = 1e-3;

/// The actuator's inputs at `t`: the valve extends, holds, retracts, holds (0.5 s each), while
/// the piston follows a prescribed sinusoid over most of the stroke.
fn actuator_inputs(t: f64) -> [f64; 3] {
    let phase = (t / 0.5) as usize % 4;
    let command = [1.0, 0.0, -1.0, 0.0][phase];
    let w = 2.0 * PI / 2.0;
    [
        command,
        0.051 + 0.035 * (w * t).sin(),
        0.035 * w * (w * t).cos(),
    ]
}

/// An initialized instance stepped by 1 ms with inputs that are a function of time.
struct Run<'a, const N: usize> {
    i: Instance<'a>,
    inputs: [u32; N],
    at: Box<dyn Fn(f64) -> [f64; N] + 'a>,
    t: f64,
}

impl<const N: usize> Run<'_, N> {
    fn step(&mut self) {
        assert_eq!(self.i.set_reals(&self.inputs, &(self.at)(self.t)), OK);
        assert_eq!(self.i.do_step(self.t, H), OK, "{}", self.i.log.last());
        self.t += H;
    }
}

/// Simulated time after which a run starts again from its initial state (s).
const RESTART: f64 = 10.0;

/// The libraries of `package`: this build's, and the baseline's when `FMU_BASELINE` names one.
fn libraries(package: &str, guid: &str) -> Vec<(&'static str, Fmu)> {
    let mut all = vec![("", Fmu::load(package, guid))];
    if let Some(dir) = std::env::var_os("FMU_BASELINE") {
        let path = std::path::Path::new(&dir).join(format!("lib{package}.so"));
        all.push((" [baseline]", Fmu::load_from(path, guid)));
    }
    all
}

/// One 1 ms `fmi2DoStep` of the runs `new` makes, restarted every `RESTART` s of simulated time
/// (the restarts are not timed).
fn per_step<'a, const N: usize>(c: &mut Criterion, name: &str, new: impl Fn() -> Run<'a, N>) {
    c.bench_function(name, |b| {
        let mut run = new();
        b.iter_custom(|iters| {
            let mut elapsed = Duration::ZERO;
            let mut left = iters;
            while left > 0 {
                if run.t > RESTART {
                    run = new();
                }
                let chunk = left.min(((RESTART - run.t) / H).ceil().max(1.0) as u64);
                let start = Instant::now();
                for _ in 0..chunk {
                    run.step();
                }
                elapsed += start.elapsed();
                left -= chunk;
            }
            elapsed
        })
    });
}

fn new_actuator(fmu: &Fmu) -> Run<'_, 3> {
    let info = fmus::actuator::info();
    let inputs = ["valve.command", "piston.position", "piston.velocity"].map(|n| vr(info, n));
    let i = fmu.instantiate("bench");
    i.initialize();
    Run {
        i,
        inputs,
        at: Box::new(actuator_inputs),
        t: 0.0,
    }
}

fn actuator(c: &mut Criterion) {
    let info = fmus::actuator::info();
    let all = libraries("PneumaticActuator", info.guid);
    for (tag, fmu) in &all {
        let name = format!("actuator: one 1 ms fmi2DoStep, valve switching{tag}");
        per_step(c, &name, || new_actuator(fmu));
    }
    let fmu = &all[0].1;
    c.bench_function(
        "actuator: 10 s run, prescribed motion (10 000 steps)",
        |b| {
            b.iter(|| {
                let mut a = new_actuator(fmu);
                for _ in 0..10_000 {
                    a.step();
                }
            })
        },
    );
}

/// Amplitude (N) and frequency (Hz) of the rod force about `rod.staticForce` that swings the
/// arm over most of the stroke (X from 10 to 96 mm at 4 modes) without reaching the end stops
/// (40 N, or 20 N at this frequency, near the swing's resonance, hit them).
const SWING_FORCE: f64 = 10.0;
const SWING_HZ: f64 = 1.0;

/// A FlexibleArm with `modes` assumed modes, at rest, driven by the swinging rod force.
fn new_arm(fmu: &Fmu, modes: i32) -> Run<'_, 1> {
    let info = fmus::arm::info();
    let i = fmu.instantiate("bench");
    assert_eq!(i.setup(0.0), OK);
    assert_eq!(i.enter_init(), OK, "{}", i.log.last());
    assert_eq!(i.set_integer(vr(info, "arm.modes"), modes), OK);
    assert_eq!(i.exit_init(), OK, "{}", i.log.last());
    let rest = i.get_real(vr(info, "rod.staticForce"));
    Run {
        i,
        inputs: [vr(info, "rod.force")],
        at: Box::new(move |t| [rest + SWING_FORCE * (2.0 * PI * SWING_HZ * t).sin()]),
        t: 0.0,
    }
}

fn arm(c: &mut Criterion) {
    let info = fmus::arm::info();
    let all = libraries("FlexibleArm", info.guid);
    for modes in [1, 4, 8] {
        for (tag, fmu) in &all {
            let name = format!("arm: one 1 ms fmi2DoStep, {modes} modes, swinging{tag}");
            per_step(c, &name, || new_arm(fmu, modes));
        }
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(Duration::from_secs(5)).sample_size(20);
    targets = actuator, arm
}
criterion_main!(benches);
