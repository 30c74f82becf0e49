"""The sympy derivation of the arm's equations of motion is what the Rust test compares with:
running derivation/arm_lagrange.py again reproduces physics/tests/fixtures/arm_equations.json."""
import json
import subprocess
import sys

from conftest import ROOT


def test_the_fixture_is_what_the_derivation_gives(tmp_path):
    out = tmp_path / "arm_equations.json"
    subprocess.run([sys.executable, str(ROOT / "derivation" / "arm_lagrange.py"), str(out)], check=True,
                   capture_output=True)
    assert json.loads(out.read_text()) == json.loads((ROOT / "physics" / "tests" / "fixtures" / "arm_equations.json").read_text())
