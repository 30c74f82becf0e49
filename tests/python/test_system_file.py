"""The system files: FlexibleArmSystem.ssp, PaperExperiment.ssp and extra/SpringDamperSystem.ssp
validate against the SSP 1.0 schema that FMPy ships, carry OMSimulator's annotation, hold the
contract's connections, declare every connector's unit as the FMU does, bind the shared parameters
consistently, give OMSimulator no algebraic loop to solve, and are pictured in docs/diagrams as
they draw themselves."""
import subprocess
import xml.etree.ElementTree as ET
import zipfile

import pytest
from lxml import etree
from fmpy import read_model_description
from fmpy.ssp.ssd import read_ssd

import master
from conftest import ROOT, dist_path, fmu_path

# Each system file and its FMUs, in the .ssd's order.
SYSTEMS = {"FlexibleArmSystem.ssp": ["PneumaticActuator", "FlexibleArm"],
           "PaperExperiment.ssp": ["ValveSchedule", "PneumaticActuator", "FlexibleArm"],
           "SpringDamperSystem.ssp": ["SpringDamperActuator", "FlexibleArm"]}
NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon"}


def bindings(ssd):
    """{(component, parameter): value} of the components' inline parameter bindings."""
    out = {}
    for c in ssd.system.elements:
        for b in c.parameterBindings:
            for s in b.parameterValues:
                out.update({(c.name, p.name): float(p.value) for p in s.parameters})
    return out


@pytest.mark.parametrize("ssp", SYSTEMS)
def test_the_ssd_validates_against_the_ssp_schema(ssp):
    ssd = read_ssd(dist_path(ssp), validate=True)
    assert ssd.version == "1.0"
    assert [c.source for c in ssd.system.elements] == [f"resources/{m}.fmu" for m in SYSTEMS[ssp]]


def ssd_root(ssp):
    with zipfile.ZipFile(dist_path(ssp)) as z:
        return etree.fromstring(z.read("SystemStructure.ssd"))


@pytest.mark.parametrize("ssp", SYSTEMS)
def test_the_system_ends_with_omsimulators_annotation(ssp):
    """OMSimulator cannot add a system without its type: a fixed-step weakly coupled master."""
    system = ssd_root(ssp).find("ssd:System", NS)
    last = system[-1]
    assert last.tag == f"{{{NS['ssd']}}}Annotations"
    annotation = last.find("ssc:Annotation", NS)
    assert annotation.get("type") == "org.openmodelica"
    master, = annotation.iter("{*}FixedStepMaster")
    assert (master.get("description"), float(master.get("stepSize"))) == ("oms-ma", 1e-3)


def test_the_paper_experiment_is_closed_and_runs_10_s():
    """Every connection joins two elements (libcosim refuses system connectors), the schedule
    drives the valve, and the DefaultExperiment is the paper's 10 s."""
    ssd = read_ssd(dist_path("PaperExperiment.ssp"))
    assert ssd.system.connectors == []
    assert all(c.startElement is not None for c in ssd.system.connections)
    assert ("schedule", "valve.command", "actuator", "valve.command") in {
        (c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    experiment = ssd_root("PaperExperiment.ssp").find("ssd:DefaultExperiment", NS)
    assert (float(experiment.get("startTime")), float(experiment.get("stopTime"))) == (0.0, 10.0)


def test_the_connections_are_the_contracts(contract):
    """Derived here from contract.json alone: every arm output that is an actuator input goes to
    the actuator, the actuator's rod.force and its force law to the arm, valve.command from the
    system input."""
    ssd = read_ssd(dist_path("FlexibleArmSystem.ssp"))
    got = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    act, arm = contract["PneumaticActuator"], contract["FlexibleArm"]
    act_out, arm_in = {**act["outputs"], **act["optionalOutputs"]}, {**arm["inputs"], **arm["optionalInputs"]}
    want = {("arm", n, "actuator", n) for n in arm["outputs"] if n in act["inputs"]}
    want |= {("actuator", n, "arm", n) for n in act_out if n in arm_in}
    want.add((None, "valveCommand", "actuator", "valve.command"))
    assert got == want
    assert [(c.name, c.kind) for c in ssd.system.connectors] == [("valveCommand", "input")]


@pytest.mark.parametrize("ssp", SYSTEMS)
def test_every_connector_has_the_fmus_unit(ssp):
    declared = {u.name for u in read_ssd(dist_path(ssp)).units}
    for comp in ssd_root(ssp).iterfind(".//ssd:Component", NS):
        md = read_model_description(fmu_path(comp.get("source").split("/")[-1][:-4]))
        units = {v.name: v.unit for v in md.modelVariables}
        for conn in comp.iterfind("ssd:Connectors/ssd:Connector", NS):
            real = conn.find("ssc:Real", NS)
            if real is not None:
                assert real.get("unit") == units[conn.get("name")], conn.get("name")
                assert real.get("unit") in declared


@pytest.mark.parametrize("ssp", SYSTEMS)
def test_the_bindings_start_the_pair_at_rest(ssp, arm):
    """The actuator's initial.force is the arm FMU's rod.staticForce as the FMU itself reports it
    in Initialization Mode, and a parameter both FMUs have (cylinder.stroke) is bound equal."""
    b = bindings(read_ssd(dist_path(ssp)))
    slave = master.Slave(arm, "arm")
    try:
        static_force, = slave.get("rod.staticForce")
        slave.fmu.exitInitializationMode()
    finally:
        slave.free()
    assert b[("actuator", "initial.force")] == pytest.approx(static_force, rel=1e-12)
    actuator = {v.name for v in read_model_description(fmu_path(SYSTEMS[ssp][-2])).modelVariables}
    if "cylinder.stroke" in actuator:
        assert b[("actuator", "cylinder.stroke")] == b[("arm", "cylinder.stroke")]


# ---------------------------------------------------------------- OMSimulator's dependency graphs

def oms_graph(ssp, section, drop_dependencies=False):
    """The graph OMSimulator sorts a system by (ComponentFMUCS::initializeDependencyGraph_*):
    within each FMU an edge from every input an unknown of `section` ("initialUnknowns" or
    "outputs") depends on, to the unknown (no `dependencies` attribute: from every input), and
    an edge along every connection of the .ssd. Nodes are (component, variable)."""
    ssd = read_ssd(dist_path(ssp))
    edges = {}
    for c in ssd.system.elements:
        md = read_model_description(fmu_path(c.source.split("/")[-1][:-4]))
        inputs = [v.name for v in md.modelVariables if v.causality == "input"]
        for u in getattr(md, section):
            deps = None if drop_dependencies else u.dependencies
            sources = inputs if deps is None else [d.name for d in deps if d.causality == "input"]
            for s in sources:
                edges.setdefault((c.name, s), set()).add((c.name, u.variable.name))
    for c in ssd.system.connections:
        edges.setdefault((c.startElement, c.startConnector), set()).add((c.endElement, c.endConnector))
    return edges


def a_cycle(edges):
    """A cycle of the directed graph `edges` as a list of nodes, or None."""
    state, path = {}, []

    def visit(node):
        state[node] = "open"
        path.append(node)
        for nxt in edges.get(node, ()):
            if state.get(nxt) == "open":
                return path[path.index(nxt):]
            if nxt not in state and (found := visit(nxt)):
                return found
        state[node] = "done"
        path.pop()
        return None

    for node in list(edges):
        if node not in state and (found := visit(node)):
            return found
    return None


@pytest.mark.parametrize("ssp", ["FlexibleArmSystem.ssp", "PaperExperiment.ssp"])
@pytest.mark.parametrize("section", ["initialUnknowns", "outputs"])
def test_omsimulator_finds_no_algebraic_loop(ssp, section):
    """Neither in Initialization Mode nor in stepping does an output of one FMU depend, through
    the other, on itself: OMSimulator has no loop to solve. Read as OMSimulator reads a
    ModelStructure without `dependencies` attributes, the same files have one through every
    connection (arm piston.* -> actuator rod.force -> arm rod.force -> arm piston.*), which is
    what OMSimulator reported and solved with KINSOL before the InitialUnknowns listed them."""
    assert a_cycle(oms_graph(ssp, section)) is None
    loop = a_cycle(oms_graph(ssp, section, drop_dependencies=True))
    assert loop is not None and {c for c, _ in loop} == {"actuator", "arm"}


DIAGRAMS = ["FlexibleArmSystem.ssp", "PaperExperiment.ssp", "SpringDamperSystem.ssp"]


def test_the_docs_diagrams_are_drawn_from_the_shipped_geometry(tmp_path):
    """docs/diagrams/*.svg are what the `diagram` command draws from the shipped system files'
    own geometry and icons, so the pictures cannot drift from the files."""
    ssps = [dist_path(name) for name in DIAGRAMS]
    subprocess.run(["cargo", "run", "--release", "--locked", "-q", "-p", "packaging", "--bin", "diagram", "--",
                    str(tmp_path), *ssps], check=True, cwd=ROOT)
    for name in DIAGRAMS:
        svg = name.replace(".ssp", ".svg")
        drawn = (tmp_path / svg).read_text()
        assert drawn == (ROOT / "docs" / "diagrams" / svg).read_text(), f"docs/diagrams/{svg} is stale: rerun the command"
        root = ET.fromstring(drawn)
        texts = {t.text for t in root.iter("{http://www.w3.org/2000/svg}text")}
        assert {"actuator", "arm", "rod.force", "piston.position"} <= texts, texts
