"""Measures dist/PaperExperiment.ssp as shipped in the importers at macro steps of 1 to 20 ms and
writes docs/results/importers.md: for each tool and step, the largest |d base.angle| over the 10 s
against the Rust master (scenarios/paper.toml: Gauss-Seidel with the admittance ports, 1 ms), or
where the run failed.

    .venv/bin/python tests/python/importers_table.py    # after scripts/build.sh; a few minutes

The tools: FMPy's `simulate_ssp` (Jacobi, every connection starting at 0; the .ssd's bindings
passed as its parameter_set), libcosim's `CosimExecution.from_ssp_file` (its fixed-step
algorithm, Jacobi; the step given overrides the annotation's), and fmu-manipulation-toolbox's
`fmucontainer` of the three FMUs run in FMPy's `simulate_fmu`, parallel (Jacobi) and sequential
(Gauss-Seidel in the .ssd's order), and OMSimulator's command line (found as thirdparty.py says;
without it the page is not written). test_paper_experiment.py checks the page against a fresh
run.
"""
import csv
import json
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
import zipfile

import numpy as np

HERE = pathlib.Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))
import thirdparty  # noqa: E402
from conftest import ROOT, dist_path, fmu_path, ssp_parameter_set  # noqa: E402

SSP = "PaperExperiment.ssp"
PAGE = ROOT / "docs" / "results" / "importers.md"
STOP = 10.0
REFERENCE_STEP = 1e-3
STEPS_MS = [1, 2, 3, 4, 5, 10, 20]


def rust_rows(out_dir):
    """The Rust master's run of scenarios/paper.toml: its CSV rows at 0, 1 ms, ..., 10 s."""
    pathlib.Path(out_dir).mkdir(parents=True, exist_ok=True)
    subprocess.run(["cargo", "run", "--release", "--locked", "-q", "-p", "cosim", "--bin", "flexarm-cosim", "--",
                    "run", str(ROOT / "scenarios" / "paper.toml"), "--actuator", fmu_path("PneumaticActuator"),
                    "--arm", fmu_path("FlexibleArm"), "--out", str(out_dir), "--no-plots"],
                   check=True, cwd=ROOT, capture_output=True)
    with open(pathlib.Path(out_dir) / "flexarm.csv", newline="") as f:
        return list(csv.DictReader(f))


def rust_angle(out_dir):
    """base.angle of the Rust master at 0, 1 ms, ..., 10 s."""
    return np.array([float(r["arm.base.angle"]) for r in rust_rows(out_dir)])


class Failed(Exception):
    """A run that stopped before 10 s, at `time` (s)."""

    def __init__(self, time):
        super().__init__(time)
        self.time = time


def fmpy_ssp(h, _work):
    """(times, base.angle) of FMPy's runner. Its rows are stamped with the step's start time and
    hold the values at the step's end."""
    import fmpy.ssp.simulation as runner
    step = runner.do_step
    reached = [0.0]

    def recording(component, time, step_size):
        reached[0] = time
        return step(component, time, step_size)

    path = dist_path(SSP)
    runner.do_step = recording
    try:
        r = runner.simulate_ssp(path, stop_time=STOP, step_size=h, parameter_set=ssp_parameter_set(path))
    except Exception:
        raise Failed(reached[0])
    finally:
        runner.do_step = step
    return r["time"] + h, r["arm.base.angle"]


def libcosim(h, _work):
    """(times, base.angle) of libcosim's fixed-step algorithm at h."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.ERROR)
    ns = int(round(h * 1e9))
    ex = CosimExecution.from_ssp_file(dist_path(SSP), step_size=ns)
    observer = CosimObserver.create_last_value()
    ex.add_observer(observer)
    arm = ex.slave_index_from_instance_name("arm")
    vr = next(v.reference for v in ex.slave_variables(arm) if v.name.decode() == "base.angle")
    times, angle = [], []
    for k in range(1, int(round(STOP / h)) + 1):
        if not ex.step():
            raise Failed(ex.status().current_time * 1e-9)
        times.append(k * h)
        angle.append(observer.last_real_values(arm, [vr])[0])
    return np.array(times), np.array(angle)


def container_description(ssp, name, step, sequential):
    """fmucontainer's JSON description of the .ssp's FMUs: the .ssd's connections (a system
    connector as the container's input), its bindings as start values (fmucontainer's own .ssp
    import takes the connections but not the bindings, and exposes no unconnected outputs),
    base.angle and rod.force exposed; the FMUs in the .ssd's order, which `sequential` steps."""
    from fmpy.ssp.ssd import read_ssd

    ssd = read_ssd(ssp)
    files = {c.name: c.source.split("/")[-1] for c in ssd.system.elements}
    desc = {"name": f"{name}.fmu", "step_size": step, "sequential": sequential,
            "auto_link": False, "auto_input": False, "auto_output": False,
            "fmu": list(files.values()), "input": [], "link": [], "start": [],
            "output": [[files["arm"], "base.angle", "baseAngle"], [files["actuator"], "rod.force", "rodForce"]]}
    for c in ssd.system.connections:
        if c.startElement is None:
            desc["input"].append([c.startConnector, files[c.endElement], c.endConnector])
        else:
            desc["link"].append([files[c.startElement], c.startConnector, files[c.endElement], c.endConnector])
    for p in ssp_parameter_set(ssp).parameters:
        element, var = p.name.split(".", 1)
        desc["start"].append([files[element], var, float(p.value)])
    return desc


def extract_fmus(ssp, folder):
    """The .ssp's FMUs into `folder`, by their file names (where a container description finds
    them)."""
    with zipfile.ZipFile(ssp) as z:
        for member in z.namelist():
            if member.endswith(".fmu"):
                (folder / member.split("/")[-1]).write_bytes(z.read(member))


def container(sequential):
    def run(h, work):
        """(times, base.angle) of the three FMUs in one fmucontainer, run in FMPy."""
        from fmpy import simulate_fmu

        path = dist_path(SSP)
        extract_fmus(path, work)
        name = f"Paper{'Sequential' if sequential else 'Parallel'}{int(round(h * 1e3))}"
        desc = container_description(path, name, h, sequential)
        (work / f"{name}.json").write_text(json.dumps(desc))
        tool = shutil.which("fmucontainer") or str(ROOT / ".venv" / "bin" / "fmucontainer")
        out = subprocess.run([tool, "-container", f"{name}.json"], cwd=work, capture_output=True, text=True,
                             timeout=600)
        assert out.returncode == 0, out.stdout + out.stderr
        reached = [0.0]

        def finished(time, _recorder):
            reached[0] = time
            return True

        try:
            r = simulate_fmu(str(work / f"{name}.fmu"), stop_time=STOP, step_size=h, output_interval=h,
                             output=["baseAngle"], step_finished=finished)
        except Exception:
            raise Failed(reached[0])
        return r["time"], r["baseAngle"]
    return run


def with_oms_step(ssp, h, copy):
    """A copy of the .ssp whose OMSimulator annotation (FixedStepMaster) says the step h."""
    with zipfile.ZipFile(ssp) as z, zipfile.ZipFile(copy, "w") as out:
        for member in z.namelist():
            data = z.read(member)
            if member == "SystemStructure.ssd":
                ssd, n = re.subn(r'(<oms:FixedStepMaster [^>]*stepSize=")[^"]*"', rf'\g<1>{h!r}"', data.decode())
                assert n == 1, "no FixedStepMaster annotation"
                data = ssd.encode()
            out.writestr(member, data)
    return copy


def omsimulator(h, work):
    """(times, base.angle) of OMSimulator's command line for 10 s. Its --stepSize does not
    change the step of a system whose annotation gives one, so the step is set in a copy."""
    exe, why = thirdparty.find(thirdparty.OMSIMULATOR)
    assert exe, why
    copy = with_oms_step(dist_path(SSP), h, work / f"Paper{int(round(h * 1e3))}.ssp")
    run = thirdparty.omsimulator(exe, copy, work, f"--stopTime={STOP:g}")
    angle = thirdparty.series(run.rows, "arm.base.angle", h)
    if run.errors:
        raise Failed(max(angle) * h if angle else 0.0)
    steps = np.array(sorted(angle))
    return steps * h, np.array([angle[k] for k in steps])


TOOLS = [
    ("FMPy `simulate_ssp`, Jacobi, connections start at 0", fmpy_ssp),
    ("libcosim `from_ssp_file`, fixed-step (Jacobi)", libcosim),
    ("fmucontainer, parallel (Jacobi), in FMPy", container(False)),
    ("fmucontainer `sequential` (Gauss-Seidel in the .ssd's order: schedule, actuator, arm), in FMPy",
     container(True)),
    ("OMSimulator `--stopTime=10` (`oms-ma`, the annotation's step), its command line", omsimulator),
]


def cell(tool, h, rust, work):
    """The table cell of one run: the largest |d base.angle| in rad and in % of the swing, or
    where it failed."""
    try:
        times, angle = tool(h, work)
    except Failed as failed:
        return f"fails {failed.time:.2f} s"
    keep = times <= STOP + 1e-9
    times, angle = times[keep], np.asarray(angle)[keep]
    if len(times) < int(round(STOP / h)) or not np.all(np.isfinite(angle)):
        return "fails"
    ref = rust[np.rint(times / REFERENCE_STEP).astype(int)]
    err = np.abs(angle - ref).max()
    return f"{err:.1e} ({err / (rust.max() - rust.min()):.2%})".replace("%", " %")


def page(rows):
    head = ["tool, scheme"] + [f"{ms} ms" for ms in STEPS_MS]
    lines = [
        "# The importers on PaperExperiment.ssp",
        "",
        "Written by `tests/python/importers_table.py`; do not edit by hand (see",
        "[../importers.md](../importers.md) for what each tool does with the file).",
        "",
        "`dist/PaperExperiment.ssp` as shipped, 10 s, at each macro step; each cell the largest",
        "|Δ`base.angle`| over the run against the Rust master (`scenarios/paper.toml`: Gauss-Seidel",
        "with the admittance ports, 1 ms) in rad and in % of its swing, or the time at which the",
        "run stopped on an FMU's error or discard.",
        "",
        "| " + " | ".join(head) + " |",
        "|" + "---|" * len(head),
    ]
    lines += ["| " + " | ".join([name] + cells) + " |" for name, cells in rows]
    return "\n".join(lines) + "\n"


def main():
    exe, why = thirdparty.find(thirdparty.OMSIMULATOR)
    if exe is None:
        sys.exit(f"importers_table: {why}; the page has a row for every tool")
    with tempfile.TemporaryDirectory() as tmp:
        work = pathlib.Path(tmp)
        rust = rust_angle(work / "rust")
        rows = []
        for name, tool in TOOLS:
            cells = [cell(tool, ms * 1e-3, rust, work) for ms in STEPS_MS]
            print(name, cells, flush=True)
            rows.append((name, cells))
    PAGE.write_text(page(rows))
    print(f"wrote {PAGE}")


if __name__ == "__main__":
    main()
