"""Shared fixtures: the packaged FMUs in dist/ and their declared start values."""
import pathlib

import pytest
from fmpy import read_model_description

ROOT = pathlib.Path(__file__).resolve().parents[2]
DIST = ROOT / "dist"


def fmu_path(name):
    path = DIST / f"{name}.fmu"
    assert path.exists(), f"{path} is missing: run `cargo run --release -p packaging` first"
    return str(path)


def starts(path):
    """Start values of the parameters by name (the documented defaults)."""
    md = read_model_description(path)
    return {v.name: float(v.start) for v in md.modelVariables if v.start is not None and v.type == "Real"}


@pytest.fixture(scope="session")
def actuator():
    return fmu_path("PneumaticActuator")
