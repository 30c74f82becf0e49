"""The reference results inside every FMU (extra/org.fmi-standard.fmi-ls-ref/: the LS-Ref draft's
manifest naming an MA-HS-Experiments file, whose experiments name their stimuli and references):
every file named is there, the stimuli are every input of the FMU and the references every real
output, and FMPy's simulate_fmu, run as each experiment says, reproduces every reference bit for
bit without missing an input."""
import pathlib
import tomllib
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

from conftest import DIST, ROOT

FOLDER = "extra/org.fmi-standard.fmi-ls-ref"
LS = "{http://fmi-standard.org/fmi-ls-manifest}"
HS = "{http://modelica.org/HSExperiments1/HSExperiments}"
#: Every FMU in dist/, FMI 2.0 and (under fmi3/) FMI 3.0.
FMUS = sorted(str(p.relative_to(DIST)) for p in DIST.rglob("*.fmu"))


def experiments(name):
    """(experiment element, stimuli table, references table) of each experiment of the FMU."""
    with zipfile.ZipFile(DIST / name) as z:
        read = lambda file: z.read(f"{FOLDER}/{file}")
        table = lambda file: np.genfromtxt(z.open(f"{FOLDER}/{file}"), delimiter=",", names=True,
                                           deletechars="")
        root = ET.fromstring(read("experiments.xml"))
        return [(e, table(e.find(f"{HS}Stimuli").get("source")),
                 table(e.find(f"{HS}References").get("source")))
                for e in root.iter(f"{HS}TransientExperiment")]


def scalars(md, causality, types):
    """The scalar names of the variables, an FMI 3.0 array `x` of n as `x[1]` ... `x[n]` (the FMI
    2.0 naming the references use)."""
    for v in md.modelVariables:
        if v.causality == causality and v.type in types:
            yield from ([v.name] if not v.shape else
                        [f"{v.name}[{i + 1}]" for i in range(int(np.prod(v.shape)))])


def column(result, name):
    """FMPy's column of a scalar, `x[i]` being element i of its array `x`."""
    if name in result.dtype.names:
        return result[name]
    array, index = name[:-1].split("[")
    return result[array][:, int(index) - 1]


def test_dist_holds_each_fmu_the_workspace_lists_and_no_other():
    listed = tomllib.loads((ROOT / "Cargo.toml").read_text())["workspace"]["metadata"]["fmus"]
    fmi2 = [pathlib.PurePath(f).stem for f in FMUS if not f.startswith("fmi3/")]
    assert sorted(fmi2) == sorted(f["package"] for f in listed)
    assert len(FMUS) > len(fmi2), "and FMI 3.0 ones"


@pytest.mark.parametrize("name", FMUS)
def test_the_manifest_names_the_experiments_whose_files_are_there(name):
    with zipfile.ZipFile(DIST / name) as z:
        manifest = ET.fromstring(z.read(f"{FOLDER}/fmi-ls-manifest.xml"))
        assert manifest.tag == "fmiReferences"
        assert manifest.get(f"{LS}fmi-ls-name") == "org.fmi-standard.fmi-ls-ref"
        assert manifest.get(f"{LS}fmi-ls-version") == "1.0.0-alpha.1"
        [related] = manifest.findall("Related")
        assert (related.get("type"), related.get("role")) == (
            "application/x-ma-hs-experiments", "experiment/validation")
        root = ET.fromstring(z.read(f"{FOLDER}/{related.get('source')}"))
        named = {f"{FOLDER}/{e.get('source')}" for tag in ("Stimuli", "References")
                 for e in root.iter(f"{HS}{tag}")}
        assert named and named <= set(z.namelist())
        cases = [e.get("name") for e in root.iter(f"{HS}TransientExperiment")]
        assert cases[0] == name.split("/")[-1].removesuffix(".fmu")


@pytest.mark.parametrize("name", FMUS)
def test_the_stimuli_are_every_input_and_the_references_every_real_output(name):
    md = read_model_description(str(DIST / name))
    inputs = list(scalars(md, "input", ("Real", "Float64")))
    outputs = list(scalars(md, "output", ("Real", "Float64")))
    for e, given, expected in experiments(name):
        h, stop = float(e.get("stepSize")), float(e.get("stopTime"))
        assert list(given.dtype.names) == ["time"] + inputs
        assert list(expected.dtype.names) == ["time"] + outputs
        steps = round(stop / h)
        assert np.array_equal(given["time"], np.arange(steps + 1) * h)
        assert np.array_equal(expected["time"], given["time"])
        assert np.all(np.isfinite(expected.view((float, len(expected.dtype.names)))))


@pytest.mark.parametrize("name", FMUS)
def test_fmpy_reproduces_every_reference_bit_for_bit(name, capfd):
    md = read_model_description(str(DIST / name))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    for e, given, expected in experiments(name):
        h = float(e.get("stepSize"))
        inputs = given if len(given.dtype.names) > 1 else None
        names = expected.dtype.names[1:]
        got = simulate_fmu(str(DIST / name), stop_time=float(e.get("stopTime")), step_size=h,
                           output_interval=h, input=inputs,
                           output=outputs)
        assert "missing input" not in capfd.readouterr().out
        assert np.array_equal(got["time"], expected["time"]), e.get("name")
        worst = {c: float(np.max(np.abs(column(got, c) - expected[c]))) for c in names}
        assert all(d == 0.0 for d in worst.values()), (e.get("name"), worst)
