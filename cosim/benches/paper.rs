//! The paper's experiment through the master and the packaged FMUs' C API: Gauss-Seidel with
//! admittance at 1 ms and the adaptive scheme with the
//! scenario's `[adaptive]` bounds, side by side; wall time per run (the real-time factor is
//! 10 s / that). Beside them,
//! the monolithic reference on the same 10 s (tolerance 1e-6, sampled every 0.1 ms), which the
//! coupling-error table is measured against. Needs dist/*.fmu (`bash scripts/build.sh`).

use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;

fn paper(c: &mut Criterion) {
    let dist = Path::new(env!("CARGO_MANIFEST_DIR")).join("../dist");
    let fmus = cosim::Fmus::open(
        &dist.join("PneumaticActuator.fmu"),
        &dist.join("FlexibleArm.fmu"),
    )
    .expect("dist/*.fmu: run scripts/build.sh first");
    let s = cosim::Scenario::paper();
    let mut group = c.benchmark_group("cosim");
    group.sample_size(10);
    let schemes = [
        cosim::Scheme::GaussSeidel { admittance: true },
        cosim::Scheme::Adaptive,
    ];
    for scheme in schemes {
        let name = match scheme {
            cosim::Scheme::Adaptive => "paper_10s_adaptive".to_string(),
            _ => format!("paper_10s_1ms_{}", scheme.name()),
        };
        group.bench_function(name, |b| {
            b.iter(|| {
                let r = cosim::run(&s, &fmus, scheme);
                assert!(r.error.is_none(), "{:?}", r.error);
                let rtf = s.stop_time / r.stats.wall_time;
                std::hint::black_box(rtf)
            })
        });
    }
    group.bench_function("paper_10s_reference", |b| {
        b.iter(|| {
            let r = cosim::accuracy::reference_for(&s).expect("reference run");
            std::hint::black_box(r.stats)
        })
    });
    group.finish();
}

criterion_group!(benches, paper);
criterion_main!(benches);
