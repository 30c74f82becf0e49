"""The example of exporting your own model (examples/pneumatic-spring, fmi-export/README.md):
the packaged dist/examples/PneumaticSpring.fmu (FMI 2.0) and dist/fmi3/examples/PneumaticSpring.fmu
(FMI 3.0, the same library) validate, and FMPy's own co-simulation master reproduces the analytic
solution of its leak and of its isothermal compression through both; the packager
`fmi-package`, run as fmi-export/README.md says, writes the same two FMUs."""
import os
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import DIST, ROOT

FMUS = [str(DIST / "examples" / "PneumaticSpring.fmu"), str(DIST / "fmi3" / "examples" / "PneumaticSpring.fmu")]
P0, P_AMB, TAU = 3.0e5, 1.01325e5, 0.5
AREA, LENGTH, X0 = 1.0e-3, 0.2, 0.05


@pytest.fixture(params=FMUS, ids=["fmi2", "fmi3"])
def FMU(request):
    return request.param


def test_the_example_validates(FMU):
    assert validate_fmu(FMU) == []


@pytest.mark.parametrize("step", [0.001, 0.05])
def test_the_leak_decays_as_the_exponential(FMU, step):
    """Position held: p(t) = p_amb + (p0 - p_amb) e^(-t/tau) at any step size (the step is exact)."""
    r = simulate_fmu(FMU, stop_time=2.0, step_size=step, output=["chamber.pressure", "piston.force"])
    exact = P_AMB + (P0 - P_AMB) * np.exp(-r["time"] / TAU)
    assert np.max(np.abs(r["chamber.pressure"] - exact)) < 1e-6 * P0
    assert np.allclose(r["piston.force"], -(r["chamber.pressure"] - P_AMB) * AREA, rtol=1e-12)


def test_a_fast_compression_is_isothermal(FMU):
    """Far faster than the leak (tau = 1e9 s): p V stays p0 V0 (Boyle's law)."""
    x1 = 0.15
    signal = np.array([(0.0, X0), (1.0, x1)], dtype=[("time", float), ("piston.position", float)])
    r = simulate_fmu(FMU, stop_time=1.0, step_size=0.01, input=signal,
                     start_values={"leak.timeConstant": 1e9}, output=["chamber.pressure", "chamber.mass"])
    # FMPy sets the input at t_k and records the outputs at t_k+1 = t_k + h.
    x = X0 + (x1 - X0) * np.maximum(r["time"][1:] - 0.01, 0.0)
    pv = r["chamber.pressure"][1:] * (LENGTH - x)
    assert np.max(np.abs(pv / (P0 * (LENGTH - X0)) - 1)) < 1e-6
    assert r["chamber.pressure"][-1] > 2.9 * P0


def test_a_piston_beyond_the_head_is_refused(FMU, capfd):
    with pytest.raises(Exception, match="fmi[23]EnterInitializationMode"):
        simulate_fmu(FMU, stop_time=0.1, step_size=0.01, start_values={"piston.position": 0.2})
    assert "beyond cylinder.length" in capfd.readouterr().out


def test_the_packager_writes_the_example_as_the_readme_says(tmp_path):
    """`fmi-package PneumaticSpring` (step 3) writes both FMUs, each member as in dist/ but the
    reference results, which this project's packaging adds from a run of each."""
    cargo = os.environ.get("CARGO", "cargo")
    command = [cargo, "run", "--release", "--locked", "-q", "-p", "fmi-package", "--"]
    subprocess.run([*command, "--out", str(tmp_path), "PneumaticSpring"], cwd=ROOT, check=True)
    written = [tmp_path / "PneumaticSpring.fmu", tmp_path / "fmi3" / "PneumaticSpring.fmu"]
    for mine, shipped in zip(written, FMUS):
        with zipfile.ZipFile(mine) as a, zipfile.ZipFile(shipped) as b:
            theirs = [n for n in b.namelist() if not n.startswith("extra/org.fmi-standard.fmi-ls-ref/")]
            assert a.namelist() == theirs
            for name in theirs:
                assert a.read(name) == b.read(name), name
