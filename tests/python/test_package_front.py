"""What the Python front of `flexarm` says. `fit` refuses, before anything runs, a form other
than (lower, upper) and (start, lower, upper), a name the FMUs do not declare as a real
parameter and bounds outside the declared range, each with a ValueError naming the parameter
and the accepted forms; (lower, upper) starts at the declared default, or at the middle where
that lies outside. The declared values are checked against FMPy's reading of the packaged FMUs,
FMI 2.0 and 3.0. `sweep` and `fit` show a progress bar on a terminal, and not when asked not to
or when standard error is no terminal."""
import io
import sys

import pandas as pd
import pytest
from fmpy import read_model_description

flexarm = pytest.importorskip("flexarm")
distributed = pytest.importorskip("distributed")

from conftest import DIST, ROOT, fmu_path  # noqa: E402

NEEDLE = "actuator.needle1.effectiveArea"
SIGNALS = ["arm.base.angle", "actuator.chamber1.pressure"]
#: Short runs: what is checked here is what the front does, not what the model computes.
STOP = 0.05
PAIRS = {"fmi2": (fmu_path("PneumaticActuator"), fmu_path("FlexibleArm")),
         "fmi3": (str(DIST / "fmi3" / "PneumaticActuator.fmu"), str(DIST / "fmi3" / "FlexibleArm.fmu"))}


@pytest.fixture(scope="module")
def client():
    """Threads in this process: quick to start, and the runs release the GIL."""
    with distributed.Client(processes=False, n_workers=1, threads_per_worker=2,
                            dashboard_address=None) as c:
        yield c


@pytest.fixture(scope="module", params=sorted(PAIRS))
def pair(request):
    return PAIRS[request.param]


def declared(path, name):
    """start, min, max of a variable as FMPy reads the packaged modelDescription.xml (an FMI
    3.0 array element `name[i]` from its array)."""
    base, _, index = name.partition("[")
    v = next(v for v in read_model_description(path).modelVariables if v.name in (name, base))
    start = str(v.start).split()[int(index.rstrip("]")) - 1] if index and v.dimensions else v.start
    return float(start), float(v.min), float(v.max)


def measured(fmus):
    """A short run at the defaults, as a measurement."""
    return flexarm.simulate(stop_time=STOP, fmus=fmus)[SIGNALS].reset_index()


def refusal(parameters, fmus=PAIRS["fmi2"]):
    """The message of the ValueError fit raises for `parameters`; a client is never used."""
    with pytest.raises(ValueError) as e:
        flexarm.fit(measured(fmus), parameters, SIGNALS, client=object(), progress=False,
                    fmus=fmus)
    return str(e.value)


def assert_names_the_parameter_and_the_forms(message, name):
    assert f"fit parameter {name!r}: " in message, message
    assert "(lower, upper)" in message and "(start, lower, upper)" in message, message


@pytest.mark.parametrize("form", [
    1e-6,                       # a bare number
    (1e-6,),                    # one number
    (3e-6, 1e-6, 6e-6, 1e-5),   # four
    {"lower": 1e-6, "upper": 6e-6},
    ("1e-6", "6e-6"),           # strings
    (1e-6, float("nan")),
    (True, 1e-5),
])
def test_any_other_form_is_refused(form):
    assert_names_the_parameter_and_the_forms(refusal({NEEDLE: form}), NEEDLE)


@pytest.mark.parametrize("form, why", [
    ((6e-6, 1e-6), "lower 6e-06 is not below upper 1e-06"),
    ((1e-6, 1e-6), "lower 1e-06 is not below upper 1e-06"),
    ((1e-5, 1e-6, 6e-6), "start 1e-05 is not a finite number inside [1e-06, 6e-06]"),
])
def test_bounds_out_of_order_or_a_start_outside_them_are_refused(form, why):
    message = refusal({NEEDLE: form})
    assert_names_the_parameter_and_the_forms(message, NEEDLE)
    assert why in message, message


@pytest.mark.parametrize("name, side", [
    ("actuator.needle1.effectiveArea", "min"),
    ("actuator.supply.pressure", "max"),
    ("arm.arm.length", "min"),
    ("arm.gauge.position[3]", "max"),
])
def test_a_bound_outside_the_declared_range_is_refused_quoting_the_range(pair, name, side):
    fmu = pair[0] if name.startswith("actuator.") else pair[1]
    _, low, high = declared(fmu, name.split(".", 1)[1])
    form = (low - abs(low) - 1.0, high) if side == "min" else (low, high * 2 + 1.0)
    message = refusal({name: form}, pair)
    assert_names_the_parameter_and_the_forms(message, name)
    assert f"declared [min, max] = [{low:g}, {high:g}]" in message, message
    # The declared bounds themselves pass: the next parameter is the first refused.
    assert refusal({name: (low, high), "actuator.no.such": (0.0, 1.0)}, pair).startswith(
        "fit parameter 'actuator.no.such'")


@pytest.mark.parametrize("name, why", [
    ("actuator.needle9.effectiveArea",
     "the actuator FMU declares no such variable (did you mean 'actuator.needle2.effectiveArea', "
     "'actuator.needle1.effectiveArea'"),
    ("arm.no.such.thing", "the arm FMU declares no such variable"),
    ("needle1.effectiveArea", "names start with actuator. or arm."),
    ("actuator.rod.force", "declared with causality output and type Real;"),
    ("actuator.valve.command", "declared with causality input and type Real;"),
    ("arm.arm.modes", "declared with causality parameter and type Integer;"),
    ("arm.base.locked", "declared with causality parameter and type Boolean;"),
])
def test_an_unknown_name_or_a_variable_that_is_no_real_parameter_is_refused(name, why):
    message = refusal({name: (0.0, 1.0)})
    assert_names_the_parameter_and_the_forms(message, name)
    assert why in message, message


def test_the_whole_message_of_a_bare_number():
    assert refusal({NEEDLE: 3e-6}) == (
        "fit parameter 'actuator.needle1.effectiveArea': 3e-06 is neither (lower, upper) nor "
        "(start, lower, upper); accepted forms: (lower, upper), starting at the declared default "
        "(at the middle where that lies outside them), or (start, lower, upper); numbers with "
        "lower < upper inside the declared [min, max]")


def test_the_handbook_shows_the_message_fit_gives():
    page = (ROOT / "docs" / "python.md").read_text()
    shown = page.split("```text\n  ValueError: ")[1].split("\n  ```")[0]
    assert " ".join(shown.split()) == refusal({NEEDLE: (-1e-6, 6e-6)})


def test_lower_upper_starts_at_the_declared_default_or_the_middle(client, pair, capsys):
    """needle1's and the arm length's defaults lie inside the bounds, needle2's above them;
    supply.pressure is given a start."""
    parameters = {"actuator.needle1.effectiveArea": (1e-6, 6e-6),
                  "actuator.needle2.effectiveArea": (1e-6, 2e-6),
                  "arm.arm.length": (1.25, 2.0),   # the gauges stay on the arm
                  "actuator.supply.pressure": (2.9e5, 2.5e5, 4e5)}
    fit = flexarm.fit(measured(pair), parameters, SIGNALS, client=client, progress=False,
                      stop_time=STOP, fmus=pair)
    default = {n: declared(pair[n.startswith("arm.")], n.split(".", 1)[1])[0] for n in parameters}
    assert default["actuator.needle2.effectiveArea"] > 2e-6
    expected = pd.DataFrame({"start": [default[NEEDLE], 1.5e-6, default["arm.arm.length"], 2.9e5],
                             "lower": [1e-6, 1e-6, 1.25, 2.5e5], "upper": [6e-6, 2e-6, 2.0, 4e5]},
                            index=list(parameters))
    pd.testing.assert_frame_equal(fit.bounds, expected, check_exact=True)
    assert list(fit.estimates.index) == list(parameters)
    assert capsys.readouterr().err == ""


class Terminal(io.StringIO):
    """Standard error on a terminal."""

    def isatty(self):
        return True


GRID = {"actuator.supply.pressure": [2.5e5, 3.1e5, 4.0e5]}


@pytest.mark.parametrize("progress, shown", [(None, True), (True, True), (False, False)])
def test_a_sweep_shows_its_progress_on_a_terminal_unless_asked_not_to(client, monkeypatch, progress, shown):
    terminal = Terminal()
    monkeypatch.setattr(sys, "stderr", terminal)
    swept = flexarm.sweep(GRID, ["tip_peak"], client=client, stop_time=STOP, progress=progress)
    assert swept["error"].isna().all(), swept["error"]
    assert ("sweep: 100%" in terminal.getvalue() and "3/3" in terminal.getvalue()) == shown, terminal.getvalue()


def test_no_progress_bar_when_standard_error_is_no_terminal(client, capsys):
    flexarm.sweep(GRID, ["tip_peak"], client=client, stop_time=STOP)
    fit = flexarm.fit(measured(None), {NEEDLE: (1e-6, 6e-6)}, SIGNALS, client=client, stop_time=STOP)
    assert fit.optimizer.success
    assert capsys.readouterr().err == ""


def test_a_fit_shows_the_runs_it_made(client, capsys):
    fit = flexarm.fit(measured(None), {NEEDLE: (1e-6, 6e-6)}, SIGNALS, client=client, progress=True,
                      stop_time=STOP)
    shown = capsys.readouterr().err
    assert "fit: " in shown and " runs [" in shown and "cost=" in shown, shown
    # At least one run per evaluation of the residual and per column of each Jacobian, and the last.
    last = shown.replace("\r", "\n").strip().splitlines()[-1]
    runs = int(last.split("fit: ")[1].split(" runs")[0])
    assert runs >= fit.optimizer.nfev + fit.optimizer.njev + 1, last
