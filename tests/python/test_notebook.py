"""The notebook python/examples/tour.ipynb runs from top to bottom in a Jupyter kernel of this
venv and shows its figures: the paper's run, a sweep and a fit from bounds only, whose
estimates recover the synthetic measurement's truth. The notebook is kept without outputs, so
that no stale result is ever shown as if it were the code's."""
import json
import sys

import pytest

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")
pytest.importorskip("flexarm")

from conftest import ROOT, fmu_path  # noqa: E402
from test_package_front import declared  # noqa: E402

NOTEBOOK = ROOT / "python" / "examples" / "tour.ipynb"
#: The notebook's own truth, which its synthetic measurement was made at.
TRUTH = {"actuator.needle1.effectiveArea": 2.5e-6, "actuator.needle2.effectiveArea": 3.5e-6}
#: Run after the notebook's cells: what the test checks, as JSON on stdout.
REPORT = """import json
print(json.dumps({"rows": len(run), "end": float(run.index[-1]), "sweep": len(study),
                  "failed": int(study["error"].notna().sum()),
                  "estimates": fit.estimates.to_dict(), "starts": fit.bounds["start"].to_dict()}))"""


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    """The notebook executed in a kernel of this interpreter (a kernel spec of its own, so that
    no other `python3` kernel on the machine is picked), the report cell appended."""
    home = tmp_path_factory.mktemp("jupyter")
    spec = home / "kernels" / "flexarm-venv"
    spec.mkdir(parents=True)
    (spec / "kernel.json").write_text(json.dumps({
        "argv": [sys.executable, "-m", "ipykernel_launcher", "-f", "{connection_file}"],
        "display_name": "flexarm venv", "language": "python"}))
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nb.cells.append(nbformat.v4.new_code_cell(REPORT))
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("JUPYTER_PATH", str(home))
        nbclient.NotebookClient(nb, kernel_name="flexarm-venv", timeout=300,
                                resources={"metadata": {"path": str(home)}}).execute()
    return nb


def test_the_notebook_is_kept_without_outputs():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbformat.validate(nb)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code and all(c.outputs == [] and c.execution_count is None for c in code)


def test_the_notebook_shows_a_figure_of_the_run_the_map_and_the_fit(executed):
    figures = [c.source.splitlines()[0] for c in executed.cells if c.cell_type == "code"
               for o in c.outputs if "image/png" in o.get("data", {})]
    assert len(figures) == 3, figures


def test_the_notebook_runs_the_paper_a_sweep_and_a_fit_from_bounds(executed):
    out = "".join(o.get("text", "") for o in executed.cells[-1].outputs)
    report = json.loads(out)
    assert (report["rows"], report["end"]) == (10001, 10.0)
    assert (report["sweep"], report["failed"]) == (16, 0)
    actuator = fmu_path("PneumaticActuator")
    for name, truth in TRUTH.items():
        assert report["starts"][name] == declared(actuator, name.removeprefix("actuator."))[0]
        assert report["estimates"][name] == pytest.approx(truth, rel=0.01), report
    refused = [c for c in executed.cells if "except ValueError" in c.source][0]
    assert "fit parameter 'actuator.needle1.effectiveArea': bounds" in refused.outputs[0]["text"]
