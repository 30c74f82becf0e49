"""The contract lets one actuator be swapped for another: SpringDamperActuator (dist/extra/)
declares the PneumaticActuator contract's inputs and rod.force with the same causality and unit,
and drives the unchanged FlexibleArm, alone in our master and from SpringDamperSystem.ssp."""
import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.ssp.simulation import simulate_ssp
from fmpy.validation import validate_fmu

import master
from conftest import dist_path, fmu_path, starts
from test_importers import ssp_parameter_set

ROLES = {"inputs": "input", "outputs": "output", "parameters": "parameter",
         "calculatedParameters": "calculatedParameter", "optionalOutputs": "output",
         "optionalInputs": "input"}


@pytest.fixture(scope="module")
def swap():
    return fmu_path("SpringDamperActuator")


@pytest.fixture(scope="module")
def swap_run(swap, arm):
    return master.run(swap, arm, record=("arm.base.angle", "actuator.rod.force", "arm.piston.position"))


def test_the_shared_variables_match_the_actuator_contract(swap, contract):
    md = read_model_description(swap)
    mine = {v.name: (v.causality, v.unit) for v in md.modelVariables}
    spec = {name: (ROLES[role], unit) for role, names in contract["PneumaticActuator"].items()
            for name, unit in names.items()}
    shared = set(mine) & set(spec)
    assert {n for n, (c, _) in spec.items() if c == "input"} | {"rod.force"} <= shared
    for name in shared:
        assert mine[name] == spec[name], name


def test_validate_reports_nothing(swap):
    assert validate_fmu(swap) == []


def test_the_arm_follows_the_spring_and_comes_back_to_rest(swap, swap_run):
    """Quasi-static check: at +1 the rest point moves out by about command.gain / k_total, where
    k_total adds the arm's static-force gradient to the spring; back at command 0 the piston
    returns to its start, as the spring holds the static force there (initial.force)."""
    p = starts(swap)
    x, t = swap_run["arm.piston.position"], swap_run["time"]
    x0 = x[0]
    at = lambda s: x[np.searchsorted(t, s)]
    assert at(1.5) - x0 > 0.3 * p["command.gain"] / p["spring.stiffness"]
    assert at(4.5) - x0 < -0.3 * p["command.gain"] / p["spring.stiffness"]
    assert abs(at(3.0) - x0) < 1e-3 and abs(x[-1] - x0) < 1e-3
    assert np.all(np.isfinite(swap_run["actuator.rod.force"]))


def test_the_ssp_runner_drives_the_swapped_system(swap_run):
    """FMPy's SSP runner (Jacobi, connections starting at 0, bindings passed by us) on the swapped
    system: no error, no NaN, and within 0.02 rad of our master at every 1.5 s phase end."""
    path = dist_path("SpringDamperSystem.ssp")
    r = simulate_ssp(path, stop_time=master.STOP, step_size=master.STEP,
                     parameter_set=ssp_parameter_set(path), input={"valveCommand": master.command})
    angle = r["arm.base.angle"]
    assert np.all(np.isfinite(angle)) and np.all(np.isfinite(r["actuator.rod.force"]))
    for k in (1500, 3000, 4500, 6000):
        assert abs(angle[k - 1] - swap_run["arm.base.angle"][k]) < 0.02


def test_a_linear_partner_is_coupled_exactly_by_its_force_law(swap, arm):
    """SpringDamperActuator reports its law exactly (docs/contract.md, extension 1), so our loop's
    Gauss-Seidel at 20 ms is its 0.1 ms run but for the arm's own solver: within 1e-3 of the swing
    (measured 2.5e-8)."""
    fine = master.run(swap, arm, record=("arm.base.angle",), step=1e-4)
    angle = fine["arm.base.angle"]
    swing = angle.max() - angle.min()
    coarse = master.run(swap, arm, record=("arm.base.angle",), step=2e-2)
    deviation = np.abs(coarse["arm.base.angle"] - np.interp(coarse["time"], fine["time"], angle)).max()
    print(f"swap-in pair at 20 ms: {deviation / swing:.1e} of the swing from its 0.1 ms run")
    assert swing > 0.01 and deviation < 1e-3 * swing
