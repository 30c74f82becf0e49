"""The FMI 3.0 FMUs in dist/fmi3/: FMPy validates each and simulates each alone, fmi-sim runs
each, the FMI 3.0 layout and token, arrays where FMI 2.0 has `name[i]` scalars, the system file
of the FMI 3.0 pair, and the scenario through the FMI 3.0 pair equal to the FMI 2.0 pair's (the same
model code underneath)."""
import subprocess
import zipfile

import numpy as np
import pytest
from lxml import etree
from fmpy import read_model_description, simulate_fmu
from fmpy.ssp.ssd import read_ssd
from fmpy.validation import validate_fmu

import master
from conftest import DIST, binary_entry, fmu_path, ssp_parameter_set
from test_importers import fmi_sim_rows, rust_master

FMI3 = DIST / "fmi3"
MODELS = {"PneumaticActuator": FMI3, "FlexibleArm": FMI3, "SpringDamperActuator": FMI3 / "extra"}
# The declaration's arrays: FMI 3.0 variables with a <Dimension>, FMI 2.0 scalars name[1..8].
ARRAYS = {"FlexibleArm": {"arm.q": 8, "strain": 8, "gauge.position": 8, "arm.naturalFrequency": 8}}


def fmi3_path(name):
    path = MODELS[name] / f"{name}.fmu"
    assert path.exists(), f"{path} is missing: run `cargo run --release -p packaging` first"
    return str(path)


@pytest.mark.parametrize("name", MODELS)
def test_fmpy_validates_each_fmu(name):
    assert validate_fmu(fmi3_path(name)) == []


@pytest.mark.parametrize("name", MODELS)
def test_the_layout_and_token_are_fmi3_and_the_fmi2_guid(name):
    """binaries/x86_64-linux/ (on x86-64 Linux) with the binary of the FMI 2.0 FMU
    (binaries/linux64/), fmiVersion 3.0, instantiationToken = the FMI 2.0 GUID (one interface
    hash), the same documentation (the licences: test_provenance; extra/: the reference results,
    test_references)."""
    with zipfile.ZipFile(fmi3_path(name)) as z, zipfile.ZipFile(fmu_path(name)) as z2:
        names = {n for n in z.namelist() if not n.startswith(("documentation/licenses/", "extra/"))}
        assert z.read(binary_entry(name, "3.0")) == z2.read(binary_entry(name, "2.0"))
    icons = {f"terminalsAndIcons/{f}" for f in ("terminalsAndIcons.xml", "icon.png", "icon.svg")}
    assert names == {"modelDescription.xml", "documentation/index.html", "documentation/version.txt",
                     binary_entry(name, "3.0")} | icons
    md3, md2 = read_model_description(fmi3_path(name)), read_model_description(fmu_path(name))
    assert md3.fmiVersion == "3.0"
    assert md3.instantiationToken == md2.guid
    with zipfile.ZipFile(fmi3_path(name)) as z:
        cs = etree.fromstring(z.read("modelDescription.xml")).find("CoSimulation").attrib
    assert cs["canGetAndSetFMUState"] == cs["canSerializeFMUState"] == "true"
    assert cs["hasEventMode"] == cs["providesIntermediateUpdate"] == "false"
    fmi2 = md2.coSimulation.providesDirectionalDerivative
    assert cs["providesDirectionalDerivatives"] == str(fmi2).lower()


@pytest.mark.parametrize("name", MODELS)
def test_arrays_stand_for_the_fmi2_scalars(name):
    """Each FMI 2.0 variable is an FMI 3.0 one or an element of an FMI 3.0 array, with the same
    causality and unit; the arrays are the declaration's."""
    md3, md2 = read_model_description(fmi3_path(name)), read_model_description(fmu_path(name))
    v3 = {v.name: v for v in md3.modelVariables}
    arrays = {v.name: int(v.dimensions[0].start) for v in md3.modelVariables if v.dimensions}
    assert arrays == ARRAYS.get(name, {})
    for v in md2.modelVariables:
        base = v.name.split("[")[0]
        w = v3[base]
        unit = w.unit or (w.declaredType.unit if w.declaredType else None)
        assert (w.causality, unit) == (v.causality, v.unit), v.name
        assert (base in arrays) == ("[" in v.name), v.name
    assert v3["time"].causality == "independent"


@pytest.mark.parametrize("name", MODELS)
def test_fmpy_simulates_each_fmu(name):
    """FMPy's FMI 3.0 co-simulation of one FMU alone for 0.1 s at its defaults: every output
    finite, an array output recorded whole."""
    result = simulate_fmu(fmi3_path(name), fmi_type="CoSimulation", stop_time=0.1, output_interval=1e-3)
    assert len(result) == 101
    for field in result.dtype.names:
        assert np.all(np.isfinite(result[field])), field
    if name == "FlexibleArm":
        assert result["arm.q"].shape == (101, 8)
        assert result["strain"][:, 0].any(), "the gauges see the arm bend"


# fmi-sim 0.7 reads no FMI 3.0 array (it asks for one value per value reference, which the arm
# refuses: nValues must count every element) and no kelvin (its schema spells BaseUnit's "K"
# as "k"): strict xfails, so that a fixed fmi-sim shows up here.
FMI_SIM = [
    pytest.param("FlexibleArm", marks=pytest.mark.xfail(strict=True, reason="fmi-sim reads no FMI 3.0 arrays")),
    pytest.param("PneumaticActuator", marks=pytest.mark.xfail(strict=True, reason="fmi-sim's schema rejects BaseUnit K")),
    "SpringDamperActuator",
]


@pytest.mark.parametrize("name", FMI_SIM)
def test_fmi_sim_holds_each_fmu_at_rest(name, tmp_path):
    """fmi-sim through FMI 3.0, as through FMI 2.0 (test_importers): the arm at its static
    force does not move, an actuator at rest holds its initial force, over 1 s at 1 ms."""
    static_force = float(next(p.value for p in ssp_parameter_set(str(FMI3 / "FlexibleArmSystem.ssp")).parameters
                              if p.name == "actuator.initial.force"))
    setting, watched = {"FlexibleArm": ("rod.force", "base.angle")}.get(name, ("initial.force", "rod.force"))
    value = 0.0 if name == "FlexibleArm" else static_force
    rows = fmi_sim_rows(fmi3_path(name), tmp_path / f"{name}.csv", "1.0",
                        "--init-values", f"{setting}={static_force!r}")
    assert len(rows) == 1001
    drift = max(abs(float(row[watched]) - value) for row in rows)
    print(f"fmi-sim FMI 3.0 {name}: {watched} within {drift:.1e} of {value:.6g} over 1 s")
    assert drift < 1e-9 * max(1.0, abs(value))


@pytest.fixture(scope="module")
def fmi3_run():
    return master.run(fmi3_path("PneumaticActuator"), fmi3_path("FlexibleArm"), slave=master.Slave3)


def test_the_fmi3_pair_equals_the_fmi2_pair(reference, fmi3_run):
    """The scenario (6 s at 1 ms, valve +1, 0, -1, 0) through FMPy's FMI 3.0 and FMI 2.0 slaves
    with the same master: the same model code under both APIs, so base.angle and rod.force agree
    to 1e-12 relative at every one of the 6001 points."""
    for name in ("arm.base.angle", "actuator.rod.force"):
        a, b = reference[name], fmi3_run[name]
        scale = np.max(np.abs(a))
        worst = np.max(np.abs(a - b)) / scale
        print(f"{name}: largest difference {worst:.1e} of its largest value {scale:.4g}")
        assert worst <= 1e-12, name
    assert np.ptp(reference["arm.base.angle"]) > 0.1, "the arm swings"


def test_the_fmi3_system_file_is_the_fmi2_ones_without_arrays():
    """dist/fmi3/FlexibleArmSystem.ssp validates against the SSP schema, holds the FMI 3.0 FMUs
    as packaged, the same connections and bindings as the FMI 2.0 file, and no connector that
    FMI 3.0 does not name (no `arm.q[1]`)."""
    path3, path2 = str(FMI3 / "FlexibleArmSystem.ssp"), str(DIST / "FlexibleArmSystem.ssp")
    ssd3, ssd2 = read_ssd(path3, validate=True), read_ssd(path2)
    with zipfile.ZipFile(path3) as z:
        for m in ("PneumaticActuator", "FlexibleArm"):
            assert z.read(f"resources/{m}.fmu") == open(fmi3_path(m), "rb").read()
    key = lambda c: tuple(map(str, (c.startElement, c.startConnector, c.endElement, c.endConnector)))
    assert sorted(map(key, ssd3.system.connections)) == sorted(map(key, ssd2.system.connections))
    assert str(ssp_parameter_set(path3).parameters) == str(ssp_parameter_set(path2).parameters)
    names = {c.name: {v.name for v in read_model_description(fmi3_path(m)).modelVariables}
             for c, m in zip(ssd3.system.elements, ("PneumaticActuator", "FlexibleArm"))}
    for c in ssd3.system.elements:
        for k in c.connectors:
            assert k.name in names[c.name], k.name


def test_the_contract_check_passes_the_fmi3_fmus():
    """The contract check reads FMI 3.0 (arrays as their elements) and finds no breach."""
    paths = [fmi3_path("PneumaticActuator"), fmi3_path("FlexibleArm")]
    run = subprocess.run(["cargo", "run", "--release", "-q", "-p", "packaging", "--bin", "check-contract", "--", *paths],
                         capture_output=True, text=True, timeout=1200, cwd=DIST.parent)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "contract: 0 problem(s) in 2 FMU(s)" in run.stdout


@pytest.fixture(scope="module")
def rust_fmi2(tmp_path_factory):
    return rust_master(fmu_path("PneumaticActuator"), fmu_path("FlexibleArm"), tmp_path_factory.mktemp("fmi2"))


@pytest.mark.parametrize("actuator", ["fmi3", "fmi2"])
def test_the_rust_master_drives_fmi3_and_mixed_pairs_as_the_fmi2_pair(rust_fmi2, actuator, tmp_path):
    """flexarm-cosim on the scenario with the FMI 3.0 arm and the FMI 3.0 or the FMI 2.0
    actuator: base.angle and rod.force as with the FMI 2.0 pair to 1e-12 relative at every point."""
    act = fmi3_path("PneumaticActuator") if actuator == "fmi3" else fmu_path("PneumaticActuator")
    angle, force = rust_master(act, fmi3_path("FlexibleArm"), tmp_path)
    for got, want, name in ((angle, rust_fmi2[0], "base.angle"), (force, rust_fmi2[1], "rod.force")):
        assert got.shape == want.shape == (6001,)
        worst = np.max(np.abs(got - want)) / np.max(np.abs(want))
        print(f"Rust master, {actuator} actuator + fmi3 arm, {name}: largest difference {worst:.1e} of its largest value")
        assert worst <= 1e-12, name
