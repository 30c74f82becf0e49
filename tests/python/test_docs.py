"""The README's parameter tables say what the FMUs declare: every parameter with its default."""
import re

import pytest
from fmpy import read_model_description

from conftest import ROOT, fmu_path

ROW = re.compile(r"^\| `([^`]+)` \| ([^|]+) \|", re.M)


def readme_defaults():
    return {name: value.strip() for name, value in ROW.findall((ROOT / "README.md").read_text())}


def as_number(text):
    return {"true": 1.0, "false": 0.0}.get(text, None) if not re.match(r"^-?[\d.]", text) else float(text)


@pytest.mark.parametrize("name", ["PneumaticActuator", "FlexibleArm", "SpringDamperActuator"])
def test_every_parameter_is_in_the_readme_with_its_default(name):
    table = readme_defaults()
    md = read_model_description(fmu_path(name))
    for v in md.modelVariables:
        if v.causality != "parameter":
            continue
        assert v.name in table, f"{v.name} is not documented in the README"
        if v.type == "Enumeration":
            items = {str(i + 1): item.name for i, item in enumerate(v.declaredType.items)}
            assert table[v.name].strip("`") == items[str(v.start)], v.name
        else:
            expected = {"true": 1.0, "false": 0.0}.get(str(v.start), None)
            expected = float(v.start) if expected is None else expected
            assert as_number(table[v.name]) == pytest.approx(expected, rel=1e-12), v.name
