"""The FMUs in real importers, each compared with our FMPy master (master.py, Gauss-Seidel with
the admittance ports and the rod force law, as the system files connect them) on the same scenario: valve +1, 0, -1, 0 in 1.5 s phases to 6 s, 1 ms macro
step, starting at rest.

What is compared: base.angle over the whole run and at each phase end, and rod.force as its mean
over the last 0.5 s of each phase (at the end stops the force rings with the stop's stiffness,
so sample by sample it depends on which step the stop is hit; its mean is the force the stop
holds; the schemes below put it within 0.2 %, bound 1 %). Each importer's numbers are printed (pytest -s) and bounded by what its scheme explains:
- same scheme and order (fmucontainer -sequential): within 1e-8 rad;
- Jacobi (libcosim fixed-step, FMPy's SSP runner): the arm sees each force one step later, so
  base.angle lags by about one step at the highest angular rate (~3 rad/s): ~3e-3 rad; bound
  0.01 rad (0.02 rad for FMPy's SSP runner, which also starts every connection at 0); at rest at the phase ends the lag is gone: bound 1e-3 rad;
- variable step (ECCO): only phase ends, bound 1e-3 rad.

The Rust master (cosim/) belongs here too: see test_rust_master_matches_the_fmpy_loop.
"""
import os
import pathlib
import csv
import json
import math
import shutil
import subprocess

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.ssp.simulation import simulate_ssp
from fmpy.ssp.ssd import read_ssd
from fmpy.validation import validate_fmu

import master
from conftest import ROOT, dist_path, fmu_path, ssp_parameter_set, starts
from importers_table import container_description, extract_fmus

PHASE_ENDS = [int(round(master.PHASE * (i + 1) / master.STEP)) for i in range(4)]
WINDOW = int(round(0.5 / master.STEP))
ALL_FMUS = ["PneumaticActuator", "FlexibleArm", "ValveSchedule", "SpringDamperActuator"]


def compare(name, reference, angle, force=None, *, whole=None, ends=1e-3, force_rel=None):
    """Checks an importer's base.angle (and rod.force) sampled at every communication point
    0, h, ..., 6 s (None where not sampled) against the reference; prints the numbers."""
    ref_a, ref_f = reference["arm.base.angle"], reference["actuator.rod.force"]
    angle = np.asarray(angle, dtype=float)
    assert np.all(np.isfinite(angle[~np.isnan(angle)])) and not np.all(np.isnan(angle))
    end_err = max(abs(angle[k] - ref_a[k]) for k in PHASE_ENDS)
    line = f"{name}: phase-end |d base.angle| max {end_err:.2e} rad"
    if whole is not None:
        whole_err = np.nanmax(np.abs(angle - ref_a))
        line += f", whole run {whole_err:.2e} rad"
    if force is not None:
        force = np.asarray(force, dtype=float)
        assert np.all(np.isfinite(force))
        means = [(force[k - WINDOW:k].mean(), ref_f[k - WINDOW:k].mean()) for k in PHASE_ENDS]
        force_err = max(abs(a - b) / max(abs(b), 1.0) for a, b in means)
        line += f", rod.force phase means rel {force_err:.2e}"
    print(line)
    assert end_err < ends
    if whole is not None:
        assert whole_err < whole
    if force is not None:
        assert force_err < force_rel


# ---------------------------------------------------------------- FMPy

@pytest.mark.parametrize("name", ALL_FMUS)
def test_fmpy_validates_each_fmu(name):
    assert validate_fmu(fmu_path(name)) == []


def test_fmpy_ssp_runner(reference):
    """FMPy's simulate_ssp differs from our master: it steps every FMU from t with the others'
    values of the step before (Jacobi), every connection starts at 0 (the first step sees
    rod.force = 0 and piston.* = 0, so the arm sags for 1 ms and the actuator sees the piston at
    0 with no admittance), it applies no .ssd parameter bindings (we pass them as its
    parameter_set), and its rows are stamped with the step's start time while holding the values
    at its end. It must still run without error or NaN."""
    path = dist_path("FlexibleArmSystem.ssp")
    r = simulate_ssp(path, stop_time=master.STOP, step_size=master.STEP,
                     parameter_set=ssp_parameter_set(path), input={"valveCommand": master.command})
    n = len(reference["time"])
    angle = np.concatenate([[reference["arm.base.angle"][0]], r["arm.base.angle"]])[:n]
    force = np.concatenate([[reference["actuator.rod.force"][0]], r["actuator.rod.force"]])[:n]
    assert all(np.all(np.isfinite(r[c])) for c in r.dtype.names)
    compare("FMPy simulate_ssp", reference, angle, force, whole=0.02, force_rel=0.01)


# ---------------------------------------------------------------- libcosim

def libcosim_pair(ssp, algorithm=None):
    """A libcosim execution of the .ssp's two FMUs with its component-to-component connections
    and parameter bindings, for an algorithm the file cannot name (ECCO). Built here from the
    .ssd, as libcosim's own SSP loader refuses a system connector ("No such node
    (<xmlattr>.startElement)"): the system input valveCommand is an override manipulator."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimManipulator import CosimManipulator
    from libcosimpy.CosimObserver import CosimObserver
    from libcosimpy.CosimSlave import CosimLocalSlave

    log_output_level(CosimLogLevel.ERROR)
    ssd = read_ssd(ssp)
    ex = (CosimExecution.from_step_size(step_size=int(round(master.STEP * 1e9))) if algorithm is None
          else CosimExecution.from_algorithm(algorithm))
    observer, override = CosimObserver.create_last_value(), CosimManipulator.create_override()
    ex.add_observer(observer)
    ex.add_manipulator(override)
    index, vr = {}, {}
    for c in ssd.system.elements:
        path = fmu_path(c.source.split("/")[-1][:-4])
        vr[c.name] = {v.name: v.valueReference for v in read_model_description(path).modelVariables}
        index[c.name] = ex.add_local_slave(CosimLocalSlave(fmu_path=path, instance_name=c.name))
        for b in c.parameterBindings:
            for s in b.parameterValues:
                for p in s.parameters:
                    assert ex.real_initial_value(index[c.name], vr[c.name][p.name], float(p.value))
    for c in ssd.system.connections:
        if c.startElement is not None:
            assert ex.connect_real_variables(index[c.startElement], vr[c.startElement][c.startConnector],
                                             index[c.endElement], vr[c.endElement][c.endConnector]) == 0
    return ex, observer, override, index, vr


def test_libcosim_fixed_step(reference):
    """libcosim's own loader on the closed PaperExperiment.ssp, as shipped (its fixed-step
    algorithm at the file's 1 ms): its ValveSchedule's defaults are this scenario's valve, so its
    first 6 s are this scenario."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    schedule = starts(fmu_path("ValveSchedule"))
    assert [(schedule[f"schedule.time[{i + 1}]"], schedule[f"schedule.command[{i + 1}]"]) for i in range(4)] == \
        [(master.PHASE * i, c) for i, c in enumerate(master.SCHEDULE)]
    log_output_level(CosimLogLevel.ERROR)
    ex = CosimExecution.from_ssp_file(dist_path("PaperExperiment.ssp"))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    idx = {name: ex.slave_index_from_instance_name(name) for name in ("actuator", "arm")}
    vr = {name: {v.name.decode(): v.reference for v in ex.slave_variables(i)} for name, i in idx.items()}
    n = len(reference["time"])
    angle, force = np.empty(n), np.empty(n)
    angle[0], force[0] = reference["arm.base.angle"][0], reference["actuator.rod.force"][0]
    for k in range(n - 1):
        assert ex.step()
        angle[k + 1], = obs.last_real_values(idx["arm"], [vr["arm"]["base.angle"]])
        force[k + 1], = obs.last_real_values(idx["actuator"], [vr["actuator"]["rod.force"]])
    compare("libcosim fixed-step", reference, angle, force, whole=0.01, force_rel=0.01)


def test_libcosim_ecco(reference):
    """libcosim's ECCO (energy-conservation-based error control, variable step) can drive this
    pair: the power bond is rod.force x piston.velocity on both sides; the admittance ports are
    ordinary connections. Sampled at the phase ends only (where the valve changes)."""
    from libcosimpy.CosimAlgorithm import CosimAlgorithm, EccoParams

    algorithm = CosimAlgorithm.create_ecco_algorithm(EccoParams(
        step_size=master.STEP, min_step_size=1e-4, max_step_size=1e-2, abs_tolerance=1e-4, rel_tolerance=1e-4))
    ex, obs, override, idx, vr = libcosim_pair(dist_path("FlexibleArmSystem.ssp"), algorithm)
    a, r = vr["actuator"], vr["arm"]
    assert algorithm.add_power_bond(idx["actuator"], a["rod.force"], a["piston.velocity"],
                                    idx["arm"], r["piston.velocity"], r["rod.force"]) == 0
    angle = np.full(len(reference["time"]), np.nan)
    for k, c in zip(PHASE_ENDS, master.SCHEDULE):
        override.slave_real_values(idx["actuator"], [a["valve.command"]], [c])
        assert ex.simulate_until(int(round(k * master.STEP * 1e9)))
        angle[k], = obs.last_real_values(idx["arm"], [r["base.angle"]])
    compare("libcosim ECCO", reference, angle)


# ---------------------------------------------------------------- fmu-manipulation-toolbox

def venv_tool(name):
    return shutil.which(name) or str(ROOT / ".venv" / "bin" / name)


@pytest.mark.parametrize("name", ALL_FMUS)
def test_fmutool_check(name):
    out = subprocess.run([venv_tool("fmutool"), "-input", fmu_path(name), "-check"],
                         capture_output=True, text=True, timeout=300)
    log = out.stdout + out.stderr
    assert out.returncode == 0, log
    assert "compliant with FMI-2.0" in log and "No semantic error" in log, log


def test_fmucontainer_of_the_pair_in_fmpy(reference, tmp_path):
    ssp = dist_path("FlexibleArmSystem.ssp")
    extract_fmus(ssp, tmp_path)
    # The .ssd's order (actuator, arm), sequential: the same Gauss-Seidel as our master.
    desc = container_description(ssp, "Pair", master.STEP, sequential=True)
    (tmp_path / "pair.json").write_text(json.dumps(desc))
    out = subprocess.run([venv_tool("fmucontainer"), "-container", "pair.json"], cwd=tmp_path,
                         capture_output=True, text=True, timeout=600)
    assert out.returncode == 0 and (tmp_path / "Pair.fmu").exists(), out.stdout + out.stderr
    times = reference["time"]
    table = np.array([(t, master.command(t)) for t in times], dtype=[("time", float), ("valveCommand", float)])
    r = simulate_fmu(str(tmp_path / "Pair.fmu"), stop_time=master.STOP, step_size=master.STEP,
                     output_interval=master.STEP, input=table, output=["baseAngle", "rodForce"])
    assert len(r) == len(times)
    # Not bit for bit since the force law: 1.6e-9 rad over the run (the container's exchange in
    # Initialization Mode).
    compare("fmucontainer (sequential) in FMPy", reference, r["baseAngle"], r["rodForce"],
            whole=1e-8, ends=1e-8, force_rel=1e-8)


# ---------------------------------------------------------------- fmi-sim

def fmi_sim():
    tool = pathlib.Path(os.environ.get("FLEXARM_TOOLS", pathlib.Path.home() / ".cache" / "flexarm-tools")) / "bin" / "fmi-sim"
    if not tool.exists():
        pytest.skip(f"{tool} is missing: scripts/setup.sh installs it (cargo install fmi-sim)")
    return str(tool)


def fmi_sim_rows(path, out_csv, stop, *args):
    """fmi-sim's co-simulation of the FMU at `path` alone at 1 ms up to `stop`: its CSV rows."""
    run = subprocess.run([fmi_sim(), "--model", path, "-o", str(out_csv), "co-simulation",
                          "--step", str(master.STEP), "-f", stop, "-n", "0", *args],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stdout + run.stderr
    with open(out_csv, newline="") as f:
        return list(csv.DictReader(f))


# Each FMU alone, held at rest by the force of the system's binding: (FMU, what is set, the output
# that must stay put and its value).
AT_REST = {
    "FlexibleArm": ("rod.force", "base.angle", 0.0),
    "PneumaticActuator": ("initial.force", "rod.force", None),
    "SpringDamperActuator": ("initial.force", "rod.force", None),
}


@pytest.mark.parametrize("name", AT_REST)
def test_fmi_sim_holds_each_fmu_at_rest(name, tmp_path):
    """fmi-sim (the Rust `fmi` crate's simulator) co-simulates one FMU alone, inputs at their
    start values except one set with --init-values: the arm's rod.force to its rod.staticForce
    (it must not move: |base.angle| < 1e-9 rad over 1 s), or an actuator's initial.force to the
    same value (valve closed, piston still: rod.force must stay that force to 1e-9)."""
    static_force = float(next(p.value for p in ssp_parameter_set(dist_path("FlexibleArmSystem.ssp")).parameters
                              if p.name == "actuator.initial.force"))
    setting, watched, value = AT_REST[name]
    value = static_force if value is None else value
    rows = fmi_sim_rows(fmu_path(name), tmp_path / f"{name}.csv", "1.0",
                        "--init-values", f"{setting}={static_force!r}")
    assert len(rows) == 1001
    assert all(math.isfinite(float(x)) for row in rows for x in row.values())
    drift = max(abs(float(row[watched]) - value) for row in rows)
    print(f"fmi-sim {name}: {watched} within {drift:.1e} of {value:.6g} over 1 s")
    assert drift < 1e-9 * max(1.0, abs(value))


def test_fmi_sim_runs_the_valve_schedule(tmp_path):
    """fmi-sim steps the ValveSchedule alone for 10 s at 1 ms on its own clock: every row holds
    the command in force at the row's time, each switch exactly at its time (found on an integer
    clock here)."""
    rows = fmi_sim_rows(fmu_path("ValveSchedule"), tmp_path / "schedule.csv", "10.0")
    assert len(rows) == 10_001
    for k, row in enumerate(rows):
        want = master.SCHEDULE[min(k // 1500, len(master.SCHEDULE) - 1)]
        assert float(row["valve.command"]) == want, row


# ---------------------------------------------------------------- the Rust master

def rust_master(actuator, arm, tmp_path):
    """The Rust master of cosim/ (flexarm-cosim) on the scenario with Gauss-Seidel, the
    admittance ports and the rod force law, for the FMUs at `actuator` and `arm`: base.angle and rod.force at every
    communication point."""
    schedule = [[master.PHASE * i, c] for i, c in enumerate(master.SCHEDULE)]
    scenario = tmp_path / "importers.toml"
    scenario.write_text(f"""description = "the importer comparison scenario"
stop_time = {master.STOP}
macro_step = {master.STEP}
scheme = "gauss-seidel-admittance-law"
[valve]
schedule = {schedule}
[output]
csv = "rust.csv"
plots = "rust"
""")
    subprocess.run(["cargo", "run", "--release", "--locked", "-q", "-p", "cosim", "--bin", "flexarm-cosim", "--",
                    "run", str(scenario), "--actuator", actuator, "--arm", arm,
                    "--out", str(tmp_path), "--no-plots"], check=True, cwd=ROOT, capture_output=True)
    with open(tmp_path / "rust.csv") as f:
        rows = list(csv.DictReader(f))
    angle = [float(r["arm.base.angle"]) for r in rows]
    force = [float(r["actuator.rod.force"]) for r in rows]
    return np.array(angle), np.array(force)


def test_rust_master_matches_the_fmpy_loop(reference, tmp_path):
    """The Rust master of cosim/ (flexarm-cosim) with Gauss-Seidel, the admittance ports and the
    rod force law on this scenario: the same scheme and order as master.py, so base.angle agrees bit for bit.
    rod.force depends directly on the admittance inputs (its friction is solved against them), and
    the two masters sample it at a different point of the exchange (before and after the next
    inputs are set), so its phase means agree to the size of the friction's change over a step."""
    angle, force = rust_master(fmu_path("PneumaticActuator"), fmu_path("FlexibleArm"), tmp_path)
    assert len(angle) == len(reference["arm.base.angle"])
    compare("Rust master", reference, angle, force, whole=1e-12, ends=1e-12, force_rel=1e-3)
