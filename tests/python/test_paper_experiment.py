"""dist/PaperExperiment.ssp as shipped (ValveSchedule -> actuator <-> arm, closed, 10 s) in the
importers' own SSP runners, compared with the Rust master on scenarios/paper.toml (Gauss-Seidel
with the admittance ports, 1 ms, 10 s; base.angle swings over 1.08 rad).

Both runners step Jacobi-style: every FMU steps from t with the others' outputs at t. The
schedule's output at t is the command in force at t, so the actuator sees the valve command the
Rust master gives it; the arm sees each rod.force one step later than under Gauss-Seidel, so
base.angle lags by about one step at the highest angular rate (~3 rad/s: ~3e-3 rad). FMPy's
runner also starts every connection at 0 (the arm's first step sees no rod force, the actuator's
a piston at 0 without admittance), which adds a transient over the first 0.05 s. Measured at
1 ms: libcosim 2.3e-3 rad, FMPy 5.4e-3 rad at most (0.2 % and 0.5 % of the swing); bound 0.01 rad.
At the ends of the rest phases (3, 6, 10 s) the arm is at rest and the lag gone: measured
<= 4e-5 rad, bound 1e-3 rad.
"""
import numpy as np
import pytest
from fmpy.ssp.simulation import simulate_ssp

import importers_table
import thirdparty
from conftest import dist_path, ssp_parameter_set

SSP = "PaperExperiment.ssp"
STEP = 1e-3
N = 10_000  # steps of 10 s
REST_ENDS = [3000, 6000, 10_000]


@pytest.fixture(scope="module")
def rust(tmp_path_factory):
    """base.angle of the Rust master at 0, h, ..., 10 s."""
    angle = importers_table.rust_angle(tmp_path_factory.mktemp("rust"))
    assert len(angle) == N + 1
    return angle


def compare(name, rust, angle):
    """`angle` at h, 2h, ..., 10 s against the Rust master's."""
    angle = np.asarray(angle, dtype=float)
    assert len(angle) == N and np.all(np.isfinite(angle))
    err = np.abs(angle - rust[1:])
    swing = rust.max() - rust.min()
    rest = max(err[k - 1] for k in REST_ENDS)
    print(f"{name}: |d base.angle| max {err.max():.2e} rad ({err.max() / swing:.2%} of the swing) "
          f"at t = {(err.argmax() + 1) * STEP:.3f} s, {rest:.1e} rad at the rest-phase ends")
    assert err.max() < 0.01
    assert rest < 1e-3


def test_fmpy_simulate_ssp(rust):
    """FMPy's runner ignores the DefaultExperiment and the .ssd's parameter bindings: the 10 s at
    1 ms and the bindings (as its parameter_set) are passed. Its rows are stamped with the step's
    start time and hold the values at its end; its clock adds up the step, so it takes one step
    past 10 s (10 001 rows)."""
    path = dist_path(SSP)
    r = simulate_ssp(path, stop_time=10.0, step_size=STEP, parameter_set=ssp_parameter_set(path))
    assert len(r) in (N, N + 1)
    compare("FMPy simulate_ssp", rust, r["arm.base.angle"][:N])


def test_fmpy_simulate_ssp_at_its_defaults(rust):
    """FMPy's runner at its own defaults: 1 s at 10 ms (Jacobi), without the .ssd's parameter
    bindings (the FMUs' defaults hold the same values), every connection starting at 0. It runs
    to its end, the pressures stay between the atmosphere and the supply (within 5 %), and the
    arm comes to rest on the extended stop where the Rust master's does (at 1 ms, 10 s)."""
    r = simulate_ssp(dist_path(SSP))
    assert r["time"][-1] > 0.98 and all(np.all(np.isfinite(r[c])) for c in r.dtype.names)
    for port in ["chamber1", "chamber2"]:
        p = r[f"actuator.{port}.pressure"]
        assert p.min() > 0.95 * 101325 and p.max() < 1.05 * 310000, (port, p.min(), p.max())
    at_rest = abs(r["arm.base.angle"][-1] - rust[int(round(1.0 / STEP))])
    print(f"FMPy simulate_ssp at its defaults: |d base.angle| at 1 s {at_rest:.1e} rad")
    assert at_rest < 0.01


def test_libcosim_from_ssp_file(rust):
    """libcosim loads the file as shipped: components, connections, parameter bindings, and its
    fixed-step algorithm at 1 ms from the DefaultExperiment's annotation (no step size given)."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(dist_path(SSP))
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    arm = ex.slave_index_from_instance_name("arm")
    vr = next(v.reference for v in ex.slave_variables(arm) if v.name.decode() == "base.angle")
    angle = []
    for _ in range(N):
        assert ex.step()
        angle.append(observer.last_real_values(arm, [vr])[0])
    assert ex.status().current_time == 10 * 10**9
    compare("libcosim from_ssp_file", rust, angle)


def test_the_importers_page_is_current(rust, tmp_path):
    """docs/results/importers.md, written by importers_table.py: every tool has its row, and some
    of its cells are what a fresh run gives (libcosim at 1 ms, FMPy's runner at 10 ms, and
    OMSimulator at 1 ms where it is found)."""
    table = importers_table
    rows = {}
    for line in table.PAGE.read_text().splitlines():
        if line.startswith("| ") and not line.startswith("| tool"):
            cells = [c.strip() for c in line.strip().strip("|").split("|")]
            rows[cells[0]] = cells[1:]
    assert list(rows) == [name for name, _ in table.TOOLS]
    assert all(len(cells) == len(table.STEPS_MS) for cells in rows.values())
    checks = [(table.TOOLS[1], 1), (table.TOOLS[0], 10)]
    exe, why = thirdparty.find(thirdparty.OMSIMULATOR)
    if exe:
        checks.append((next(t for t in table.TOOLS if t[1] is table.omsimulator), 1))
    else:
        print(f"OMSimulator's cell not rerun: {why}")
    for (name, tool), ms in checks:
        fresh = table.cell(tool, ms * 1e-3, rust, tmp_path)
        print(f"{name} at {ms} ms: {fresh}")
        assert rows[name][table.STEPS_MS.index(ms)] == fresh, name
