"""The packaged PneumaticActuator.fmu in FMPy: validation, simulation with an input table, and the
physics checked again from outside, through the FMU's outputs, against closed forms."""
import math

import numpy as np
import pytest
from fmpy import simulate_fmu
from fmpy.validation import validate_fmu

from conftest import starts

OUTPUTS = ["rod.force", "chamber1.pressure", "chamber2.pressure", "cushion1.pressure", "cushion2.pressure",
           "friction.force", "chamber1.massFlow", "chamber2.massFlow", "gas.mass", "supply.mass",
           "exhaust.mass", "rod.work"]


def inputs(times, command, position, velocity):
    """An FMPy input table; each column a function of time or a constant."""
    table = np.zeros(len(times), dtype=[("time", float), ("valve.command", float),
                                        ("piston.position", float), ("piston.velocity", float)])
    table["time"] = times
    for name, f in (("valve.command", command), ("piston.position", position), ("piston.velocity", velocity)):
        table[name] = [f(t) if callable(f) else f for t in times]
    return table


def run(path, table, stop, step=1e-3, **start_values):
    return simulate_fmu(path, stop_time=stop, output_interval=step, input=table, output=OUTPUTS,
                        start_values=start_values, fmi_type="CoSimulation")


def areas(p):
    bore, rod, cushion = p["cylinder.bore"], p["cylinder.rodDiameter"], p["cushion.diameter"]
    return math.pi / 4 * bore**2, math.pi / 4 * rod**2, math.pi / 4 * cushion**2


def choked_flow(p, area, upstream):
    """Eqs. 27-28 in the choked regime: gamma = sqrt(2/(k+1)) (2/(k+1))^(1/(k-1))."""
    k, r, t = p["gas.kappa"], p["gas.R"], p["gas.temperature"]
    gamma = (2 / (k + 1)) ** ((k + 1) / (2 * (k - 1)))
    return area * gamma * math.sqrt(k / (r * t)) * upstream


def friction(p, v):
    """Eq. 45."""
    s = np.sign(v)
    return (p["friction.Kv"] * v + p["friction.Kc"] * s
            + (p["friction.alpha"] * s + p["friction.Ks"] * 2 / math.pi * np.arctan(p["friction.beta"] * v))
            / (1 + p["friction.delta"] * abs(v)))


def test_validate_reports_nothing(actuator):
    assert validate_fmu(actuator) == []


def test_valve_sequence_with_prescribed_motion_keeps_the_mass_balance(actuator):
    times = np.linspace(0, 3, 3001)
    command = lambda t: 1.0 if t < 1 else (0.0 if t < 1.5 else -1.0)
    position = lambda t: 0.051 + 0.03 * math.sin(2 * math.pi * t / 3)
    velocity = lambda t: 0.03 * 2 * math.pi / 3 * math.cos(2 * math.pi * t / 3)
    r = run(actuator, inputs(times, command, position, velocity), 3.0)
    for name in OUTPUTS:
        assert np.all(np.isfinite(r[name])), name
    exchanged = r["supply.mass"] - r["exhaust.mass"]
    drift = r["gas.mass"] - r["gas.mass"][0] - exchanged
    assert np.max(np.abs(drift)) <= 1e-12 * np.max(r["gas.mass"]), "gas changes by what came in minus what went out"
    assert r["supply.mass"][-1] > 0 and r["exhaust.mass"][-1] > 0
    assert r["chamber1.pressure"][999] > r["chamber2.pressure"][999], "extending: chamber 1 fills"
    assert r["chamber2.pressure"][-1] > r["chamber1.pressure"][-1], "retracting: chamber 2 fills"


@pytest.mark.parametrize("n", [1.0, 1.4])
def test_closed_valve_compression_is_polytropic(actuator, n):
    p = starts(actuator)
    a_p, a_r, _ = areas(p)
    delta, stroke = p["cylinder.deadLength"], p["cylinder.stroke"]
    x0, v = 0.03, 0.04  # stays clear of both cushions: 0.03 ... 0.07 m
    times = np.linspace(0, 1, 1001)
    r = run(actuator, inputs(times, 0.0, lambda t: x0 + v * t, v), 1.0, **{"gas.polytropicExponent": n})
    x = x0 + v * r["time"]
    pv1 = r["chamber1.pressure"] * (a_p * (x + delta)) ** n
    pv2 = r["chamber2.pressure"] * ((a_p - a_r) * (stroke - x + delta)) ** n
    for pv in (pv1, pv2):
        assert np.max(np.abs(pv / pv[0] - 1)) < 1e-6
    assert r["chamber1.pressure"][-1] < r["chamber1.pressure"][0], "chamber 1 expands"
    assert np.all(r["chamber1.massFlow"] == 0) and np.all(r["supply.mass"] == 0)


def test_open_valve_with_piston_held_follows_the_flow_equations(actuator):
    p = starts(actuator)
    p2 = 120000.0  # chamber 1 then starts near 1.2 bar: choked from the 3.1 bar supply
    h = 1e-5
    times = np.array([0.0, 1.0])
    r = simulate_fmu(actuator, stop_time=10 * h, output_interval=h, input=inputs(times, 1.0, 0.051, 0.0),
                     output=OUTPUTS, start_values={"initial.pressure2": p2}, fmi_type="CoSimulation")
    inflow = choked_flow(p, p["valve.effectiveArea"], p["supply.pressure"])
    assert r["chamber1.pressure"][-1] / p["supply.pressure"] < 0.528, "still choked"
    assert r["chamber1.massFlow"][-1] == pytest.approx(inflow, rel=1e-9)
    # Chamber 2 vents subsonically through needle and valve in series.
    k, gas_r, temp = p["gas.kappa"], p["gas.R"], p["gas.temperature"]
    series = 1 / math.sqrt(1 / p["valve.effectiveArea"] ** 2 + 1 / p["needle2.effectiveArea"] ** 2)
    up = r["chamber2.pressure"][-1]
    ratio = p["ambient.pressure"] / up
    gamma = math.sqrt(2 / (k - 1) * ratio ** (2 / k) * (1 - ratio ** ((k - 1) / k)))
    assert r["chamber2.massFlow"][-1] == pytest.approx(-series * gamma * math.sqrt(k / (gas_r * temp)) * up, rel=1e-9)


def test_at_rest_the_rod_holds_the_initial_force(actuator):
    times = np.array([0.0, 1.0])
    for x in (0.01, 0.051, 0.095):
        r = run(actuator, inputs(times, 0.0, x, 0.0), 0.2, **{"initial.force": 123.0})
        assert np.allclose(r["rod.force"], 123.0, rtol=1e-12, atol=1e-9)


def test_friction_and_force_balance_at_a_steady_velocity(actuator):
    p = starts(actuator)
    a_p, a_r, a_c = areas(p)
    for v in (-0.1, -0.01, 0.002, 0.05):
        times = np.array([0.0, 1.0])
        r = run(actuator, inputs(times, 0.0, lambda t, v=v: 0.051 + v * t, v), 0.1)
        assert r["friction.force"][-1] == pytest.approx(friction(p, v), rel=1e-12)
        pressure_force = (r["chamber1.pressure"] * a_c + r["cushion1.pressure"] * (a_p - a_c)
                          - r["chamber2.pressure"] * (a_c - a_r) - r["cushion2.pressure"] * (a_p - a_c)
                          - p["ambient.pressure"] * a_r)
        assert r["rod.force"][-1] == pytest.approx(pressure_force[-1] - r["friction.force"][-1], rel=1e-9, abs=1e-6)


def test_rod_work_is_the_integral_of_force_times_velocity(actuator):
    times = np.linspace(0, 2, 2001)
    velocity = lambda t: 0.04 * math.cos(math.pi * t)
    position = lambda t: 0.051 + 0.04 / math.pi * math.sin(math.pi * t)
    r = run(actuator, inputs(times, lambda t: 1.0 if t < 1 else -1.0, position, velocity), 2.0)
    v = np.array([velocity(t) for t in r["time"]])
    # Each step holds the force reported at its start and the velocity input of its start.
    work = np.concatenate([[0.0], np.cumsum(r["rod.force"][:-1] * v[:-1] * np.diff(r["time"]))])
    scale = np.max(np.abs(work))
    assert scale > 1.0
    # The recorded force was computed with the previous velocity input: O(h) friction differences.
    assert np.max(np.abs(r["rod.work"] - work)) < 1e-4 * scale
