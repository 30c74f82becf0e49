"""The handbook's parameter tables say what the FMUs declare: every parameter with its default,
each FMU's table on its own page of docs/; the studies page shows its scripts as they are; the
pages and the declarations name no file or type that is gone, and say what a thing is rather
than which issue or session asked for it."""
import os
import pathlib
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


# What the pages and declarations must not say, with what to say instead: names of what no
# longer exists, and the history of the work rather than the thing (CHANGELOG.md may tell it).
STALE = {
    r"\bgenerator\.rs\b": "the generator is the crate fmi-export-build",
    r"\bcosim::fmu\b|\bcosim/src/fmu\b": "the importer is the crate fmi-import",
    r"\bfmi2::StepError\b": "StepError is fmi_export::StepError",
    r"\bstep_linear\b": "the arm steps by FlexibleArm::step_law",
    r"\bpackaging::(?:archive|licenses|provenance|release)\b|\bpackaging/licenses/": (
        "the packager of any model is the crate fmi-package"
    ),
    r"\b(?:ArmParams|ArmConfig|ArmOutputs)\b": "the arm takes physics::arm::types::Parameters, returns types::Outputs",
    r"\b(?:MechanismParams|mechanism_params)\b": "the linkage takes types::parameters::Mechanism",
    r"\bdefaults::arm\b": "the arm's defaults are types::Parameters::default()",
    r"\b[Ii]ssue\s+\d+|\b[Tt]he issue(?:'s)?\b": "what the thing is, not which issue asked for it",
    r"\b(?:this|last|other) (?:session|round)s?\b|\bpoint \d+ of\b": "what the thing is",
}


def declarations_and_pages():
    """README.md and the crates' READMEs, docs/ (Markdown), every TOML file (the FMUs' and the
    example's declarations, the scenarios, the manifests) and fmi-export-build's sources (whose
    messages and comments speak of the declarations)."""
    found = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
    found += sorted((ROOT / "fmi-export-build" / "src").rglob("*.rs"))
    for folder, dirs, files in os.walk(ROOT):
        dirs[:] = sorted(d for d in dirs if not d.startswith(".") and d not in ("target", "dist"))
        here = pathlib.Path(folder)
        found += [here / f for f in sorted(files) if f.endswith(".toml")]
        found += [here / "README.md"] if here != ROOT and "README.md" in files else []
    return found


def test_no_page_or_declaration_names_what_is_gone_or_how_it_came_about():
    found = []
    for file in declarations_and_pages():
        for number, line in enumerate(file.read_text().splitlines(), 1):
            found += [
                f"{file.relative_to(ROOT)}:{number}: {m.group(0)!r} ({instead})"
                for pattern, instead in STALE.items()
                for m in re.finditer(pattern, line)
            ]
    assert not found, "\n".join(found)


@pytest.mark.parametrize("said", [
    "(see generator.rs)", "`cosim::fmu::Fmu`", "returns `fmi2::StepError`", "`FlexibleArm::step_linear`",
    "`packaging::archive::write_fmu`", "into `packaging/licenses/<crate>-<version>/`",
    "`ArmConfig::default()`", "`MechanismParams`", "`physics::defaults::arm::ARM_LENGTH`",
    "issue 24's targets", "The issue's point", "the issue", "other sessions' builds",
    "this round", "point 3 of",
])
def test_what_is_gone_or_how_it_came_about_is_caught(said):
    assert any(re.search(pattern, said) for pattern in STALE), said


@pytest.mark.parametrize("said", ["an issue of the log", "the sessions of a study", "a point of"])
def test_plain_words_are_not(said):
    assert not any(re.search(pattern, said) for pattern in STALE), said
