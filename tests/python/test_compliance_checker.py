"""The FMU Compliance Checker (found as thirdparty.py says) on every FMI 2.0 FMU the packaging
writes: `fmuCheck.linux64 -h 1e-3 -s 10 -k cs [-i inputs.csv] F.fmu`, the XML checked and the FMU
simulated for 10 s at 1 ms. Where an FMU has inputs they follow the Rust master's run of the
paper's experiment (the actuator and the swap-in get its valve command and the arm's piston
outputs, the arm its rod.force), so each FMU runs through the motion it is made for; the
example's piston strokes 0.05 -> 0.15 -> 0.05 m. No error and no warning from the checker or the
FMU."""
import csv
import re
import subprocess

import pytest

import importers_table
from conftest import DIST

PISTON = [(f"piston.{p}", f"arm.piston.{p}") for p in ("position", "velocity", "effectiveMass", "freeAcceleration")]
# Each FMU, where the packaging writes it, and its inputs as (input, column of the Rust run).
FMUS = {
    "PneumaticActuator": (DIST, [("valve.command", "valve.command")] + PISTON),
    "FlexibleArm": (DIST, [("rod.force", "actuator.rod.force")]),
    "ValveSchedule": (DIST / "extra", []),
    "SpringDamperActuator": (DIST / "extra", [("valve.command", "valve.command")] + PISTON),
    "PneumaticSpring": (DIST / "examples", None),
}
STROKE = "time,piston.position\n0,0.05\n5,0.15\n10,0.05\n"


@pytest.fixture(scope="module")
def rust_rows(tmp_path_factory):
    return importers_table.rust_rows(tmp_path_factory.mktemp("rust"))


def inputs(path, columns, rows):
    """The checker's input file: a time column and one per input, a row per 1 ms."""
    with open(path, "w", newline="") as f:
        out = csv.writer(f)
        out.writerow(["time"] + [name for name, _ in columns])
        out.writerows([r["time"]] + [r[column] for _, column in columns] for r in rows)


@pytest.mark.parametrize("name", FMUS)
def test_the_compliance_checker_reports_nothing(name, fmucheck, rust_rows, tmp_path):
    folder, columns = FMUS[name]
    options = []
    if columns != []:
        if columns is None:
            (tmp_path / "inputs.csv").write_text(STROKE)
        else:
            inputs(tmp_path / "inputs.csv", columns, rust_rows)
        options = ["-i", "inputs.csv"]
    run = subprocess.run([fmucheck, "-h", "1e-3", "-s", "10", "-k", "cs", *options, "-o", "result.csv",
                          "-e", "check.log", str(folder / f"{name}.fmu")],
                         cwd=tmp_path, capture_output=True, text=True, timeout=600)
    log = run.stdout + run.stderr + (tmp_path / "check.log").read_text()
    assert run.returncode == 0, log
    fmu = re.search(r"FMU reported:\s+(\d+) warning\(s\) and error\(s\)", log)
    checker = re.search(r"Checker reported:\s+(\d+) Warning\(s\)\s+(\d+) Error\(s\)", log)
    assert fmu and checker, log
    print(f"fmuCheck {name}: FMU reported {fmu[1]} warnings and errors, checker {checker[1]} warnings, "
          f"{checker[2]} errors")
    assert (fmu[1], checker[1], checker[2]) == ("0", "0", "0"), log
    assert "Simulation finished successfully at time 10" in log, log
    if options:
        assert "Opening input file inputs.csv" in log, log
