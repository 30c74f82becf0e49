"""Shared fixtures: the packaged FMUs and system files in dist/, their declared start values, the
interface contract (docs/contract.json), the reference run of our FMPy master (master.py), and
the third-party importers found outside the package registries (thirdparty.py)."""
import json
import pathlib

import fmpy
import pytest
from fmpy import read_model_description
from fmpy.ssp.ssd import Parameter, ParameterSet, read_ssd

import master
import thirdparty

ROOT = pathlib.Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"


def dist_path(name):
    """A packaged file: dist/NAME, the swap-ins in dist/extra/NAME."""
    for path in (DIST / name, DIST / "extra" / name):
        if path.exists():
            return str(path)
    raise AssertionError(f"{name} is missing from {DIST}: run `cargo run --release -p packaging` first")


def fmu_path(name):
    return dist_path(f"{name}.fmu")


def binary_entry(name, fmi_version):
    """The archive entry of model NAME's binary for this machine, where FMPy looks for it (its
    platform names, as the packaging derives them from the host's Rust target): on x86-64 Linux
    binaries/linux64/NAME.so for FMI_VERSION "2.0", binaries/x86_64-linux/NAME.so for "3.0"."""
    folder = {"2.0": fmpy.platform, "3.0": fmpy.platform_tuple}[fmi_version]
    return f"binaries/{folder}/{name}{fmpy.sharedLibraryExtension}"


def ssp_parameter_set(path):
    """The .ssd's component bindings as one ParameterSet with hierarchical names
    ("actuator.initial.force"), the form FMPy's simulate_ssp applies: it ignores the bindings
    in the .ssd itself."""
    out = ParameterSet(name="bindings")
    for c in read_ssd(path).system.elements:
        for b in c.parameterBindings:
            for s in b.parameterValues:
                for p in s.parameters:
                    q = Parameter(name=f"{c.name}.{p.name}")
                    q.type, q.value = p.type, p.value
                    out.parameters.append(q)
    return out


def starts(path):
    """Start values of the parameters by name (the documented defaults)."""
    md = read_model_description(path)
    return {v.name: float(v.start) for v in md.modelVariables if v.start is not None and v.type == "Real"}


@pytest.fixture(scope="session")
def actuator():
    return fmu_path("PneumaticActuator")


@pytest.fixture(scope="session")
def arm():
    return fmu_path("FlexibleArm")


@pytest.fixture(scope="session")
def contract():
    return json.loads((ROOT / "docs" / "contract.json").read_text())


@pytest.fixture(scope="session")
def reference(actuator, arm):
    """Our Gauss-Seidel FMPy master on the scenario: the trajectories every importer is compared to."""
    return master.run(actuator, arm)


def tool_or_skip(tool):
    """The executable of a third-party tool (thirdparty.py), or the test skips with the reason."""
    exe, why = thirdparty.find(tool)
    if exe is None:
        pytest.skip(why)
    return exe


@pytest.fixture(scope="session")
def omsimulator():
    return tool_or_skip(thirdparty.OMSIMULATOR)


@pytest.fixture(scope="session")
def fmucheck():
    return tool_or_skip(thirdparty.FMUCHECK)
