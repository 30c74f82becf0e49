"""The packaged FlexibleArm.fmu in FMPy: validation, the model structure the contract asks for,
and the physics checked from outside against Euler-Bernoulli beam theory and the energy balance."""
import math

import numpy as np
import pytest
from fmpy import read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

from conftest import fmu_path, starts

CLAMPED_FREE_BETA_L = [1.875104068711961, 4.694091132974175, 7.854757438237613, 10.995540734875467]


@pytest.fixture(scope="session")
def arm():
    return fmu_path("FlexibleArm")


def section(p):
    """Mass per length and bending stiffness of the tube."""
    do, di = p["arm.outerDiameter"], p["arm.innerDiameter"]
    mu = p["arm.density"] * math.pi / 4 * (do**2 - di**2)
    ei = p["arm.youngsModulus"] * math.pi / 64 * (do**4 - di**4)
    return mu, ei


def at_init(path, outputs, **start_values):
    """Values after initialization (FMPy records the first row before any step)."""
    r = simulate_fmu(path, stop_time=1e-3, output_interval=1e-3, output=outputs, start_values=start_values)
    return {name: r[name][0] for name in outputs}


def test_validate_reports_nothing(arm):
    assert validate_fmu(arm) == []


def test_the_piston_outputs_do_not_depend_directly_on_the_input(arm):
    md = read_model_description(arm)
    deps = {u.variable.name: [d.name for d in u.dependencies] for u in md.outputs}
    for name in ("piston.position", "piston.velocity", "piston.effectiveMass", "piston.freeAcceleration"):
        assert deps[name] == [], name
    inputs = {v.name for v in md.modelVariables if v.causality == "input"}
    assert set(deps["piston.acceleration"]) == inputs == {"rod.force"} | {n for n in inputs if n.startswith("forceLaw.")}


def test_clamped_family_frequencies_are_the_clamped_free_beam(arm):
    p = starts(arm)
    mu, ei = section(p)
    length = p["arm.length"]
    names = [f"arm.naturalFrequency[{i}]" for i in range(1, 9)]
    f = at_init(arm, names)
    for i, bl in enumerate(CLAMPED_FREE_BETA_L):
        exact = bl**2 / (2 * math.pi) * math.sqrt(ei / (mu * length**4))
        assert f[names[i]] == pytest.approx(exact, rel=1e-3)
    assert all(f[n] == 0 for n in names[4:]), "0 above arm.modes"


def test_pinned_free_family_converges_from_above(arm):
    p = starts(arm)
    mu, ei = section(p)
    exact = CLAMPED_FREE_BETA_L[0] ** 2 / (2 * math.pi) * math.sqrt(ei / (mu * p["arm.length"] ** 4))
    first = [at_init(arm, ["arm.naturalFrequency[1]"], **{"arm.modeFamily": 2, "arm.modes": n})["arm.naturalFrequency[1]"]
             for n in range(1, 9)]
    assert all(f > exact for f in first)
    assert all(a > b for a, b in zip(first, first[1:])), first
    assert first[0] / exact - 1 == pytest.approx(0.34, abs=0.01)
    assert first[3] / exact - 1 == pytest.approx(0.097, abs=0.005)


def test_static_sag_and_root_strain_match_beam_theory(arm):
    p = starts(arm)
    mu, ei = section(p)
    length, g = p["arm.length"], p["gravity"]
    static = at_init(arm, ["rod.staticForce"], **{"arm.modes": 8})["rod.staticForce"]
    o = at_init(arm, ["tip.deflectionFromRoot", "strain[1]", "clamp.torque", "arm.angle"],
                **{"arm.modes": 8, "rod.force": static})
    assert abs(o["arm.angle"]) < 1e-9, "horizontal at mid-stroke"
    assert o["tip.deflectionFromRoot"] == pytest.approx(-mu * g * length**4 / (8 * ei), rel=2e-3)
    x = p["gauge.position[1]"]
    moment = mu * g * (length - x) ** 2 / 2
    assert o["strain[1]"] == pytest.approx(moment * p["arm.outerDiameter"] / 2 / ei, rel=0.02)
    assert o["clamp.torque"] == pytest.approx(mu * g * length**2 / 2, rel=1e-3)


def test_at_rest_with_the_static_force_nothing_moves(arm):
    static = at_init(arm, ["rod.staticForce"])["rod.staticForce"]
    r = simulate_fmu(arm, stop_time=2.0, output_interval=1e-3, start_values={"rod.force": static},
                     output=["base.angle", "tip.deflection", "energy.kinetic", "constraint.residual"])
    assert np.max(np.abs(r["base.angle"] - r["base.angle"][0])) < 1e-9
    assert np.max(np.abs(r["tip.deflection"] - r["tip.deflection"][0])) < 1e-9
    assert np.max(np.abs(r["constraint.residual"])) < 1e-12


def test_energy_balance_with_a_varying_rod_force(arm):
    static = at_init(arm, ["rod.staticForce"])["rod.staticForce"]
    times = np.linspace(0, 4, 4001)
    u = np.zeros(len(times), dtype=[("time", float), ("rod.force", float)])
    u["time"] = times
    u["rod.force"] = static + 60 * np.sin(2 * math.pi * 0.7 * times) + 25 * np.sign(np.sin(2 * math.pi * 3 * times))
    r = simulate_fmu(arm, stop_time=4.0, output_interval=1e-3, input=u,
                     output=["energy.kinetic", "energy.potential", "energy.dissipated", "rod.work", "base.angle"])
    energy = r["energy.kinetic"] + r["energy.potential"]
    balance = energy - energy[0] - (r["rod.work"] - r["energy.dissipated"])
    exchanged = np.max(np.abs(r["rod.work"]))
    assert exchanged > 1.0 and np.ptp(r["base.angle"]) > 0.2, "it really swings"
    assert r["energy.dissipated"][-1] > 0
    assert np.max(np.abs(balance)) < 1e-5 * exchanged
