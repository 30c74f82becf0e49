//! What one `fmi2DoStep` or `fmi3DoStep` costs, through the C API of the release libraries
//! (libloading), as a master pays it. `cargo bench -p fmus --bench fmu_steps`; the figures are
//! in docs/performance.md. With `FMU_BASELINE=DIR` (a folder holding `libPneumaticActuator.so`
//! and `libFlexibleArm.so`, as cargo names them on Linux, built from another commit, same
//! interface) each one-step figure is also measured for those libraries (FMI 2.0) in the same
//! run, so they compare under the same load.

#[path = "../tests/common/mod.rs"]
mod common;

use common::fmi3::{Fmu3, Instance3};
use common::{vr, Driver, Fmu, Instance, OK};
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

/// A library through one API.
enum Lib {
    V2(Box<Fmu>),
    V3(Box<Fmu3>),
}

/// An instance through one API.
enum Inst<'a> {
    V2(Instance<'a>),
    V3(Instance3<'a>),
}

impl Lib {
    fn instantiate(&self) -> Inst<'_> {
        match self {
            Lib::V2(f) => Inst::V2(f.instantiate("bench")),
            Lib::V3(f) => Inst::V3(f.instantiate("bench")),
        }
    }
}

impl Inst<'_> {
    /// The value reference of the variable `name` in this instance's FMI version (FMI 3.0
    /// numbers its variables apart from FMI 2.0's scalars).
    fn vr(&self, info: &'static fmi_export::ModelInfo, name: &str) -> u32 {
        match self {
            Inst::V2(_) => vr(info, name),
            Inst::V3(i) => i.var(name).vr,
        }
    }

    fn driver(&self) -> &dyn Driver {
        match self {
            Inst::V2(i) => i,
            Inst::V3(i) => i,
        }
    }

    fn set(&self, vrs: &[u32], values: &[f64]) {
        let s = match self {
            Inst::V2(i) => i.set_reals(vrs, values),
            Inst::V3(i) => i.set_f64(vrs, values),
        };
        assert_eq!(s, OK);
    }

    fn step(&self, t: f64) {
        let s = match self {
            Inst::V2(i) => i.do_step(t, H),
            Inst::V3(i) => i.step(t, H).0,
        };
        assert_eq!(s, OK);
    }

    fn get(&self, vr: u32) -> f64 {
        let (s, v) = self.driver().try_get_reals(&[vr]);
        assert_eq!(s, OK);
        v[0]
    }
}

/// An initialized instance stepped by 1 ms with inputs that are a function of time.
struct Run<'a, const N: usize> {
    i: Inst<'a>,
    inputs: [u32; N],
    at: Box<dyn Fn(f64) -> [f64; N] + 'a>,
    t: f64,
}

impl<const N: usize> Run<'_, N> {
    fn step(&mut self) {
        self.i.set(&self.inputs, &(self.at)(self.t));
        self.i.step(self.t);
        self.t += H;
    }
}

/// Simulated time after which a run starts again from its initial state (s).
const RESTART: f64 = 10.0;

/// The libraries of `package`: this build's through FMI 2.0 and FMI 3.0, and the baseline's
/// (FMI 2.0) when `FMU_BASELINE` names one.
fn libraries(package: &str, info: &'static fmi_export::ModelInfo) -> Vec<(&'static str, Lib)> {
    let mut all = vec![
        ("", Lib::V2(Box::new(Fmu::load(package, info.guid)))),
        (" [FMI 3.0]", Lib::V3(Box::new(Fmu3::load(package, info)))),
    ];
    if let Some(dir) = std::env::var_os("FMU_BASELINE") {
        let host = fmi_platform::Platform::host().unwrap();
        let path = std::path::Path::new(&dir).join(host.cdylib(package));
        all.push((
            " [baseline]",
            Lib::V2(Box::new(Fmu::load_from(path, info.guid))),
        ));
    }
    all
}

/// One 1 ms step of the runs `new` makes, restarted every `RESTART` s of simulated time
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

fn new_actuator(fmu: &Lib) -> Run<'_, 3> {
    let info = fmus::actuator::info();
    let i = fmu.instantiate();
    let inputs = ["valve.command", "piston.position", "piston.velocity"].map(|n| i.vr(info, n));
    let d = i.driver();
    assert_eq!(d.setup(0.0), OK);
    assert_eq!(d.enter_init(), OK);
    assert_eq!(d.exit_init(), OK);
    Run {
        i,
        inputs,
        at: Box::new(actuator_inputs),
        t: 0.0,
    }
}

fn actuator(c: &mut Criterion) {
    let info = fmus::actuator::info();
    let all = libraries("PneumaticActuator", info);
    for (tag, fmu) in &all {
        let name = format!("actuator: one 1 ms step, valve switching{tag}");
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
fn new_arm(fmu: &Lib, modes: i32) -> Run<'_, 1> {
    let info = fmus::arm::info();
    let i = fmu.instantiate();
    let d = i.driver();
    assert_eq!(d.setup(0.0), OK);
    assert_eq!(d.enter_init(), OK);
    assert_eq!(d.set_integer(i.vr(info, "arm.modes"), modes), OK);
    assert_eq!(d.exit_init(), OK);
    let rest = i.get(i.vr(info, "rod.staticForce"));
    Run {
        inputs: [i.vr(info, "rod.force")],
        i,
        at: Box::new(move |t| [rest + SWING_FORCE * (2.0 * PI * SWING_HZ * t).sin()]),
        t: 0.0,
    }
}

fn arm(c: &mut Criterion) {
    let info = fmus::arm::info();
    let all = libraries("FlexibleArm", info);
    for modes in [1, 4, 8] {
        for (tag, fmu) in &all {
            let name = format!("arm: one 1 ms step, {modes} modes, swinging{tag}");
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
