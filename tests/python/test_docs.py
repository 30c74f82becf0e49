"""The handbook's parameter tables say what the FMUs declare: every parameter with its default,
each FMU's table on its own page of docs/; the studies page shows its scripts as they are."""
import re

import pytest
from fmpy import read_model_description

from conftest import ROOT, fmu_path

ROW = re.compile(r"^\| `([^`]+)` \| ([^|]+) \|", re.M)

# The page of docs/ that holds each FMU's parameter table.
PAGES = {
    "PneumaticActuator": "actuator.md",
    "FlexibleArm": "arm.md",
    "SpringDamperActuator": "using-the-fmus.md",
}


def documented_defaults(page):
    return {name: value.strip() for name, value in ROW.findall((ROOT / "docs" / page).read_text())}


def as_number(text):
    return {"true": 1.0, "false": 0.0}.get(text, None) if not re.match(r"^-?[\d.]", text) else float(text)


@pytest.mark.parametrize("name", sorted(PAGES))
def test_every_parameter_is_in_the_docs_with_its_default(name):
    table = documented_defaults(PAGES[name])
    md = read_model_description(fmu_path(name))
    parameters = [v for v in md.modelVariables if v.causality == "parameter"]
    stale = set(table) - {v.name for v in parameters}
    assert not stale, f"docs/{PAGES[name]} lists parameters {name} does not declare: {sorted(stale)}"
    for v in parameters:
        assert v.name in table, f"{v.name} is not documented in docs/{PAGES[name]}"
        if v.type == "Enumeration":
            items = {str(i + 1): item.name for i, item in enumerate(v.declaredType.items)}
            assert table[v.name].strip("`") == items[str(v.start)], v.name
        else:
            expected = {"true": 1.0, "false": 0.0}.get(str(v.start), None)
            expected = float(v.start) if expected is None else expected
            assert as_number(table[v.name]) == pytest.approx(expected, rel=1e-12), v.name


@pytest.mark.parametrize("script", ["swing_study.py", "needle_fit.py"])
def test_the_studies_page_shows_the_whole_script_that_made_its_numbers(script):
    code = (ROOT / "python" / "examples" / script).read_text()
    assert f"```python\n{code}```" in (ROOT / "docs" / "studies.md").read_text(), script
