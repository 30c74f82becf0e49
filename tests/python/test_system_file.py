"""The system files: FlexibleArmSystem.ssp and extra/SpringDamperSystem.ssp validate against the
SSP 1.0 schema that FMPy ships, hold the contract's connections, declare every connector's unit as
the FMU does, and bind the shared parameters consistently."""
import zipfile

import pytest
from lxml import etree
from fmpy import read_model_description
from fmpy.ssp.ssd import read_ssd

import master
from conftest import dist_path, fmu_path

SYSTEMS = {"FlexibleArmSystem.ssp": "PneumaticActuator", "SpringDamperSystem.ssp": "SpringDamperActuator"}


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
    assert [c.source for c in ssd.system.elements] == [f"resources/{SYSTEMS[ssp]}.fmu", "resources/FlexibleArm.fmu"]


def test_the_connections_are_the_contracts(contract):
    """Derived here from contract.json alone: every arm output that is an actuator input goes to
    the actuator, the actuator's rod.force to the arm, valve.command from the system input."""
    ssd = read_ssd(dist_path("FlexibleArmSystem.ssp"))
    got = {(c.startElement, c.startConnector, c.endElement, c.endConnector) for c in ssd.system.connections}
    act, arm = contract["PneumaticActuator"], contract["FlexibleArm"]
    want = {("arm", n, "actuator", n) for n in arm["outputs"] if n in act["inputs"]}
    want |= {("actuator", n, "arm", n) for n in act["outputs"] if n in arm["inputs"]}
    want.add((None, "valveCommand", "actuator", "valve.command"))
    assert got == want
    assert [(c.name, c.kind) for c in ssd.system.connectors] == [("valveCommand", "input")]


@pytest.mark.parametrize("ssp", SYSTEMS)
def test_every_connector_has_the_fmus_unit(ssp):
    path = dist_path(ssp)
    ssd = read_ssd(path)
    declared = {u.name for u in ssd.units}
    with zipfile.ZipFile(path) as z:
        root = etree.fromstring(z.read("SystemStructure.ssd"))
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon"}
    for comp in root.iterfind(".//ssd:Component", ns):
        md = read_model_description(fmu_path(comp.get("source").split("/")[-1][:-4]))
        units = {v.name: v.unit for v in md.modelVariables}
        for conn in comp.iterfind("ssd:Connectors/ssd:Connector", ns):
            real = conn.find("ssc:Real", ns)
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
    actuator = {v.name for v in read_model_description(fmu_path(SYSTEMS[ssp])).modelVariables}
    if "cylinder.stroke" in actuator:
        assert b[("actuator", "cylinder.stroke")] == b[("arm", "cylinder.stroke")]
