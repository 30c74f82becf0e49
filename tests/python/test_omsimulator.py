"""OMSimulator (v3.0.0, found as thirdparty.py says) on the packaged files: each FMI 2.0 FMU alone,
PaperExperiment.ssp for the paper's 10 s, FlexibleArmSystem.ssp and the swap-in's
SpringDamperSystem.ssp, and the FMI 3.0 files. OMSimulator exits 0 even after an FMU's error, so
every run is judged by its log: no line that starts with `error:`.

Its command line takes an .ssp's stop time from its own --stopTime (default 1 s), never from the
file (OMSimulator.cpp, oms_RunFile), so the runs pass the DefaultExperiment's; its library
(oms_importFile, oms_simulate) takes the file's. Measured at 1 ms against the Rust master:
|d base.angle| at most 2.0e-3 rad (0.18 % of the swing, in the start transient), <= 7.5e-6 rad at
the rest-phase ends.
"""
import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu

import master
import thirdparty
from conftest import DIST, dist_path, fmu_path
from test_paper_experiment import N, STEP, compare, rust  # noqa: F401 (rust: a fixture)

FMI3 = DIST / "fmi3"
# Every FMI 2.0 FMU the packaging writes, where it writes it.
FMI2 = {"PneumaticActuator": DIST, "FlexibleArm": DIST, "ValveSchedule": DIST / "extra",
        "SpringDamperActuator": DIST / "extra", "PneumaticSpring": DIST / "examples"}
# The FMI 3.0 FMUs without arrays; the arm's arrays are OMSimulator's limit (below).
FMI3_SCALARS = {"PneumaticActuator": FMI3, "SpringDamperActuator": FMI3 / "extra",
                "PneumaticSpring": FMI3 / "examples"}
ARM_ARRAYS = {"arm.q", "strain", "arm.naturalFrequency", "gauge.position"}


def steps_of(series, n):
    """The values at 0, h, ..., n·h, every one of them present."""
    assert sorted(series) == list(range(n + 1)), f"{len(series)} points, {n + 1} expected"
    return np.array([series[k] for k in range(n + 1)])


@pytest.mark.parametrize("name", FMI2)
def test_each_fmi2_fmu_alone_as_fmpy_steps_it(name, omsimulator, tmp_path):
    """`OMSimulator --mode=cs F.fmu`: the FMU's DefaultExperiment (10 s or 6 s at 1 ms, the
    example 2 s at 10 ms), inputs at their start values; a clean log, and every output as FMPy's
    simulate_fmu gives it at the same step, to 1e-8 of the output's range plus 1e-12 (measured:
    8e-10 in the arm, whose accelerations differ most late in its run; 0 to 3e-12 in the
    others)."""
    path = FMI2[name] / f"{name}.fmu"
    md = read_model_description(path)
    stop, h = md.defaultExperiment.stopTime, md.defaultExperiment.stepSize
    run = thirdparty.omsimulator(omsimulator, path, tmp_path, "--mode=cs")
    assert run.errors == [], run.log
    n = int(round(float(stop) / float(h)))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    fmpy = simulate_fmu(str(path), stop_time=float(stop), step_size=float(h), output_interval=float(h),
                        output=outputs)
    worst = 0.0
    for output in outputs:
        values = steps_of(thirdparty.series(run.rows, output, float(h)), n)
        assert np.all(np.isfinite(values)), output
        scale = np.max(np.abs(fmpy[output])) + 1e-4
        worst = max(worst, np.max(np.abs(values - fmpy[output])) / scale)
    print(f"OMSimulator {name} alone, {stop} s: outputs within {worst:.1e} of their range of FMPy's")
    assert worst < 1e-8


@pytest.fixture(scope="module")
def paper_run(omsimulator, tmp_path_factory):
    """`OMSimulator --stopTime=10 dist/PaperExperiment.ssp`."""
    return thirdparty.omsimulator(omsimulator, dist_path("PaperExperiment.ssp"), tmp_path_factory.mktemp("paper"),
                                  "--stopTime=10")


def test_the_paper_experiment_runs_its_10_s(paper_run, rust):
    """The annotation makes it a weakly coupled fixed-step system (oms-ma, 1 ms), the
    InitialUnknowns' dependencies leave no algebraic loop, the log is clean, and base.angle is
    the Rust master's within the bounds of a Jacobi-style importer (test_paper_experiment.py)."""
    assert paper_run.errors == [], paper_run.log
    assert "Alg. loop" not in paper_run.log, paper_run.log
    angle = steps_of(thirdparty.series(paper_run.rows, "arm.base.angle", STEP), N)
    compare("OMSimulator --stopTime=10", rust, angle[1:])


def test_its_command_line_stops_at_its_own_1_s(omsimulator, paper_run, tmp_path):
    """`OMSimulator dist/PaperExperiment.ssp` as shipped runs to its --stopTime default, 1 s,
    whatever the file's DefaultExperiment says (docs/importers.md gives the command for 10 s):
    the 10 s run's first second, to the digit."""
    run = thirdparty.omsimulator(omsimulator, dist_path("PaperExperiment.ssp"), tmp_path)
    assert run.errors == [], run.log
    first = steps_of(thirdparty.series(run.rows, "arm.base.angle", STEP), 1000)
    ten = steps_of(thirdparty.series(paper_run.rows, "arm.base.angle", STEP), N)
    assert np.array_equal(first, ten[:1001])


def test_its_library_runs_the_file_as_shipped(omsimulator, paper_run, tmp_path):
    """oms_importFile and oms_simulate with nothing set: the file's 10 s, and the FMUs' tolerance
    from the annotation's relativeTolerance (without it OMSimulator passed them 0, which they
    refused); the command line's run to the digit."""
    run = thirdparty.omsimulator_library(omsimulator, dist_path("PaperExperiment.ssp"), tmp_path)
    if run is None:
        pytest.skip(f"no libOMSimulator.so in the installation of {omsimulator}")
    assert run.errors == [], run.log
    library = steps_of(thirdparty.series(run.rows, "arm.base.angle", STEP), N)
    cli = steps_of(thirdparty.series(paper_run.rows, "arm.base.angle", STEP), N)
    assert np.array_equal(library, cli)


@pytest.mark.parametrize("ssp, actuator", [("FlexibleArmSystem.ssp", "PneumaticActuator"),
                                           ("SpringDamperSystem.ssp", "SpringDamperActuator")])
def test_an_open_system_holds_the_pair_at_rest(ssp, actuator, omsimulator, tmp_path):
    """The system input valveCommand, which the command line leaves at 0, closes the valve: the
    pair, bound to start at rest, stays there for the DefaultExperiment's 6 s, as in our master
    (master.py; the Rust master's scheme, to the bit) with the valve closed. Without the bindings
    the arm would sag by 1e-2 rad."""
    run = thirdparty.omsimulator(omsimulator, dist_path(ssp), tmp_path, "--stopTime=6")
    assert run.errors == [], run.log
    n = int(round(master.STOP / STEP))
    angle = steps_of(thirdparty.series(run.rows, "arm.base.angle", STEP), n)
    closed = master.run(fmu_path(actuator), fmu_path("FlexibleArm"), valve=lambda t: 0.0)["arm.base.angle"]
    err = np.max(np.abs(angle - closed))
    print(f"OMSimulator {ssp}, valve closed: |d base.angle| {err:.1e} rad over 6 s")
    assert err < 1e-9


@pytest.mark.parametrize("name", FMI3_SCALARS)
def test_each_fmi3_fmu_without_arrays_runs_as_its_fmi2_twin(name, omsimulator, tmp_path):
    """The FMI 3.0 FMUs load (their value references are their positions, which OMSimulator
    reads dependencies as) and give, alone, the FMI 2.0 FMU's run to the digit."""
    runs = []
    for version, folder in (("2", FMI2[name]), ("3", FMI3_SCALARS[name])):
        work = tmp_path / version
        work.mkdir()
        runs.append(thirdparty.omsimulator(omsimulator, folder / f"{name}.fmu", work, "--mode=cs"))
    assert [r.errors for r in runs] == [[], []], runs[1].log
    fmi2, fmi3 = (r.rows for r in runs)
    assert len(fmi2) == len(fmi3) > 1
    for a, b in zip(fmi2, fmi3):
        assert {k: float(v) for k, v in a.items()} == {k: float(b[k]) for k in a}


@pytest.mark.parametrize("path", [FMI3 / "FlexibleArm.fmu", FMI3 / "FlexibleArmSystem.ssp",
                                  FMI3 / "extra" / "SpringDamperSystem.ssp"])
def test_omsimulator_reads_no_fmi3_array(path, omsimulator, tmp_path):
    """OMSimulator 3.0.0 reads an FMI 3.0 Float64 with nValues = 1 (ComponentFMU3CS::getReal);
    the arm refuses that for its arrays, as FMI 3.0 says, and OMSimulator drops every row of its
    result file at the first array it cannot fetch. Each file loads and steps to its end (a
    refused read at each of the 1000 communication points of 1 s), and those reads are its only
    errors: when an OMSimulator reads arrays whole this fails, and the FMI 3.0 arm joins the
    clean runs above."""
    mode = ["--mode=cs"] if path.suffix == ".fmu" else []
    run = thirdparty.omsimulator(omsimulator, path, tmp_path, *mode, "--stopTime=1")
    refused = "fmi3GetFloat64: nValues = 1, but the value references have 8 values"
    fetched = [line.split("failed to fetch variable ")[-1] for line in run.errors if refused not in line]
    assert set(fetched) <= ARM_ARRAYS, set(fetched) - ARM_ARRAYS
    assert len(fetched) >= 1000, "a clean log: OMSimulator reads FMI 3.0 arrays now (update docs/importers.md)"
    assert run.rows == [], "no row written"


def diagram(path):
    """{component: ElementGeometry corners, (component, connector): ConnectorGeometry} of an .ssp."""
    import xml.etree.ElementTree as ET
    import zipfile
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription"}
    root = ET.fromstring(zipfile.ZipFile(path).read("SystemStructure.ssd"))
    places = {}
    for c in root.iter(f"{{{ns['ssd']}}}Component"):
        g = c.find("ssd:ElementGeometry", ns)
        places[c.get("name")] = g is not None and tuple(float(g.get(a)) for a in ("x1", "y1", "x2", "y2"))
        for k in c.iterfind("ssd:Connectors/ssd:Connector", ns):
            cg = k.find("ssd:ConnectorGeometry", ns)
            places[(c.get("name"), k.get("name"))] = cg is not None and (float(cg.get("x")), float(cg.get("y")))
    return places


@pytest.mark.parametrize("ssp", ["PaperExperiment.ssp", "FlexibleArmSystem.ssp", "extra/SpringDamperSystem.ssp"])
def test_omsimulator_writes_the_diagram_back_as_it_read_it(ssp, omsimulator, tmp_path):
    """oms_importFile, then oms_export: every element's and connector's geometry as shipped."""
    out = tmp_path / "exported.ssp"
    if not thirdparty.omsimulator_export(omsimulator, dist_path(ssp), out, tmp_path):
        pytest.skip(f"no libOMSimulator.so in the installation of {omsimulator}")
    shipped = diagram(dist_path(ssp))
    assert all(shipped.values()), "every element and connector placed"
    assert diagram(out) == shipped
