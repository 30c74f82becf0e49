//! What one `fmi2DoStep` costs, through the C API of the release libraries (libloading), as a
//! master pays it. `cargo bench --bench fmu_steps`; the figures go to the README.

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

struct Actuator<'a> {
    i: Instance<'a>,
    inputs: [u32; 3],
    t: f64,
}

impl<'a> Actuator<'a> {
    fn new(fmu: &'a Fmu) -> Self {
        let info = flexarm::actuator::fmu::info();
        let inputs = ["valve.command", "piston.position", "piston.velocity"].map(|n| vr(info, n));
        let i = fmu.instantiate("bench");
        i.initialize();
        Actuator { i, inputs, t: 0.0 }
    }

    fn step(&mut self) {
        assert_eq!(self.i.set_reals(&self.inputs, &actuator_inputs(self.t)), OK);
        assert_eq!(self.i.do_step(self.t, H), OK, "{}", self.i.log.last());
        self.t += H;
    }
}

fn actuator(c: &mut Criterion) {
    let info = flexarm::actuator::fmu::info();
    let fmu = Fmu::load("PneumaticActuator", info.guid);
    c.bench_function("actuator: one 1 ms fmi2DoStep, valve switching", |b| {
        let mut a = Actuator::new(&fmu);
        b.iter_custom(|iters| {
            let start = Instant::now();
            for _ in 0..iters {
                if a.t > 10.0 {
                    a = Actuator::new(&fmu);
                }
                a.step();
            }
            start.elapsed()
        })
    });
    c.bench_function(
        "actuator: 10 s run, prescribed motion (10 000 steps)",
        |b| {
            b.iter(|| {
                let mut a = Actuator::new(&fmu);
                for _ in 0..10_000 {
                    a.step();
                }
            })
        },
    );
}

criterion_group! {
    name = benches;
    config = Criterion::default().measurement_time(Duration::from_secs(5)).sample_size(20);
    targets = actuator
}
criterion_main!(benches);
