//! The paper's experiment through the master and the packaged FMUs' C API: Gauss-Seidel with
//! admittance at 1 ms, Gauss-Seidel with admittance and the rod force law at 5 ms (the longest
//! step at which it keeps `base.angle` within 0.1 % of the swing, coupling-error page), and the
//! adaptive scheme with the scenario's `[adaptive]` bounds, side by side; wall time per run
//! (the real-time factor is 10 s / that). Beside them,
//! the monolithic reference on the same 10 s (tolerance 1e-8, sampled every 0.1 ms), which the
//! coupling-error table is measured against. Needs dist/*.fmu (`bash scripts/build.sh`).
//!
//! Printed once before the measurements: where each scheme spends its time, as wall time per
//! simulated second in each phase of the experiment (docs/adaptive.md, *Cost*).

use criterion::{criterion_group, criterion_main, Criterion};
use std::path::Path;
use std::time::Instant;

/// The experiment's phases (s): extend and impact, on the stop with the valve open, closed;
/// breakaway, retract and impact; on the stop open, closed; the ring-down over.
const PHASES: [f64; 9] = [0.0, 0.3, 1.5, 3.0, 3.75, 4.5, 6.0, 8.0, 10.0];

/// Wall time (ms) per simulated second in each phase, from one run.
fn phase_costs(s: &cosim::Scenario, fmus: &cosim::Fmus, scheme: cosim::Scheme) -> Vec<f64> {
    let mut wall = [0.0; PHASES.len() - 1];
    let mut last = Instant::now();
    let mut progress = |t: f64| {
        let now = Instant::now();
        let phase = PHASES.iter().rposition(|&p| p < t).unwrap_or(0);
        wall[phase.min(wall.len() - 1)] += (now - last).as_secs_f64();
        last = now;
    };
    let r = cosim::run_with_progress(s, fmus, scheme, &mut progress);
    assert!(r.error.is_none(), "{:?}", r.error);
    let span = |i: usize| PHASES[i + 1] - PHASES[i];
    (0..wall.len()).map(|i| 1e3 * wall[i] / span(i)).collect()
}

fn print_phase_costs(s: &cosim::Scenario, fmus: &cosim::Fmus, schemes: &[cosim::Scheme]) {
    let costs: Vec<_> = schemes.iter().map(|&k| phase_costs(s, fmus, k)).collect();
    println!("wall ms per simulated second, by phase: {schemes:?}");
    for (i, w) in PHASES.windows(2).enumerate() {
        let row: Vec<_> = costs.iter().map(|c| format!("{:.1}", c[i])).collect();
        println!("  {}-{} s: {}", w[0], w[1], row.join(", "));
    }
}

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
        cosim::Scheme::GaussSeidel(cosim::Connected::ADMITTANCE),
        cosim::Scheme::Adaptive,
    ];
    print_phase_costs(&s, &fmus, &schemes);
    let law = cosim::Scheme::GaussSeidel(cosim::Connected::BOTH);
    let long = cosim::Scenario {
        macro_step: 5e-3,
        ..s.clone()
    };
    group.bench_function(format!("paper_10s_5ms_{}", law.name()), |b| {
        b.iter(|| {
            let r = cosim::run(&long, &fmus, law);
            assert!(r.error.is_none(), "{:?}", r.error);
            std::hint::black_box(r.stats.wall_time)
        })
    });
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
