"""Every packaged FMU shows what it is: an icon (terminalsAndIcons/icon.png and .svg, and FMI
2.0's model.png) and terminalsAndIcons.xml, valid against the FMI 3.0 schema that FMPy ships,
whose terminals group each side's mechanical interface with members that are the FMU's own
variables, and whose rod terminals pair the actuator's outputs with the arm's inputs."""
import pathlib
import struct
import xml.etree.ElementTree as ET
import zipfile

import fmpy
import pytest
from fmpy import read_model_description
from lxml import etree

from conftest import DIST

SCHEMA = pathlib.Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3TerminalsAndIcons.xsd"
FMUS = sorted(DIST.rglob("*.fmu"))


def terminals(path):
    """{terminal name: [(variable name, member name)]} of an FMU."""
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("terminalsAndIcons/terminalsAndIcons.xml"))
    return {
        t.get("name"): [(m.get("variableName"), m.get("memberName")) for m in t.iter("TerminalMemberVariable")]
        for t in root.iter("Terminal")
    }


def test_every_fmu_is_packaged():
    names = {p.name for p in FMUS}
    assert {"PneumaticActuator.fmu", "FlexibleArm.fmu", "ValveSchedule.fmu", "PneumaticSpring.fmu"} <= names
    # That these are all the workspace lists: test_references.py.


@pytest.mark.parametrize("path", FMUS, ids=lambda p: str(p.relative_to(DIST)))
def test_the_terminals_file_is_valid_against_the_standard_schema(path):
    schema = etree.XMLSchema(etree.parse(str(SCHEMA)))
    with zipfile.ZipFile(path) as z:
        doc = etree.fromstring(z.read("terminalsAndIcons/terminalsAndIcons.xml"))
    assert schema.validate(doc), schema.error_log


@pytest.mark.parametrize("path", FMUS, ids=lambda p: str(p.relative_to(DIST)))
def test_the_icon_is_a_png_of_at_least_100_pixels_and_an_svg(path):
    md = read_model_description(str(path))
    with zipfile.ZipFile(path) as z:
        png = z.read("terminalsAndIcons/icon.png")
        svg = ET.fromstring(z.read("terminalsAndIcons/icon.svg"))
        if md.fmiVersion == "2.0":
            assert z.read("model.png") == png, "FMI 2.0 tools look for the icon in model.png"
    assert png[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", png[16:24])
    assert width >= 100 and height >= 100
    assert svg.tag.endswith("svg") and len(list(svg.iter())) > 3, "the SVG draws shapes"


@pytest.mark.parametrize("path", FMUS, ids=lambda p: str(p.relative_to(DIST)))
def test_every_terminal_member_is_a_variable_of_the_fmu_that_is_connected(path):
    md = read_model_description(str(path))
    causality = {v.name: v.causality for v in md.modelVariables}
    groups = terminals(path)
    assert groups
    for name, members in groups.items():
        assert members, name
        for variable, member in members:
            assert causality.get(variable) in ("input", "output"), (name, variable)
            assert member == variable


@pytest.mark.parametrize("version", [".", "fmi3"])
@pytest.mark.parametrize("actuator", ["PneumaticActuator.fmu", "extra/SpringDamperActuator.fmu"])
def test_the_rod_terminals_pair_each_output_with_an_input_of_the_other_side(version, actuator):
    left, right = DIST / version / actuator, DIST / version / "FlexibleArm.fmu"
    sides = [dict(terminals(p)["rod"]) for p in (left, right)]
    assert sides[0].keys() == sides[1].keys(), "the two rod terminals have the same members"
    causality = [{v.name: v.causality for v in read_model_description(str(p)).modelVariables} for p in (left, right)]
    for variable in sides[0]:
        assert {causality[0][variable], causality[1][variable]} == {"input", "output"}, variable
    assert {"rod.force", "piston.position", "piston.velocity"} <= sides[0].keys()
