"""The Python package `flexarm` (python/): single runs against the CLI, sweeps on a Dask
LocalCluster against the same samples run serially, failed samples and lost workers."""
import os
import subprocess

import numpy as np
import pandas as pd
import pytest

flexarm = pytest.importorskip("flexarm")
distributed = pytest.importorskip("distributed")

from conftest import ROOT, fmu_path  # noqa: E402

STOP = 2.0
GRID = {
    "actuator.supply.pressure": [2.5e5, 3.1e5, 4.0e5],
    "actuator.needle1.effectiveArea": [2.0e-6, 3.0e-6, 4.5e-6],
}
#: The grid point the CLI runs: the paper's scenario at this supply pressure.
CLI_PRESSURE = 2.5e5


def series(run):
    """The whole run as bytes: equal only if every value of every column is."""
    return run.reset_index().to_numpy().tobytes()


METRICS = {**{name: name for name in flexarm.METRICS}, "series": series}


@pytest.fixture(scope="module")
def fmus():
    return fmu_path("PneumaticActuator"), fmu_path("FlexibleArm")


@pytest.fixture(scope="module")
def client():
    cluster = distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                       dashboard_address=None)
    with distributed.Client(cluster) as c:
        yield c
    cluster.close()


@pytest.fixture(scope="module")
def cli(fmus, tmp_path_factory):
    """flexarm-cosim's CSV of the paper's scenario, shortened, at CLI_PRESSURE."""
    out = tmp_path_factory.mktemp("cli")
    text = (ROOT / "scenarios" / "paper.toml").read_text()
    text = text.replace("stop_time = 10.0", f"stop_time = {STOP}").replace("310000.0", f"{CLI_PRESSURE}")
    assert f"stop_time = {STOP}" in text and f"{CLI_PRESSURE}" in text
    (out / "short.toml").write_text(text)
    subprocess.run(["cargo", "run", "--release", "--locked", "-q", "-p", "cosim", "--bin", "flexarm-cosim", "--",
                    "run", str(out / "short.toml"), "--actuator", fmus[0], "--arm", fmus[1], "--out", str(out),
                    "--no-plots"], check=True, cwd=ROOT, capture_output=True)
    return pd.read_csv(out / "flexarm.csv").set_index("time")


def serial(grid, fmus):
    """The samples of `grid` run one after the other in this process, through `simulate`."""
    rows = []
    for sample in flexarm.samples(grid).to_dict("records"):
        actuator = {k.removeprefix("actuator."): v for k, v in sample.items()}
        run = flexarm.simulate(actuator=actuator, stop_time=STOP, fmus=fmus)
        metrics = {n: f(run) for n, f in flexarm.METRICS.items()}
        rows.append({**sample, **metrics, "series": series(run), "error": None})
    return pd.DataFrame(rows)


def test_simulate_equals_the_cli_run_of_the_same_scenario(fmus, cli):
    run = flexarm.simulate(actuator={"supply.pressure": CLI_PRESSURE}, stop_time=STOP, fmus=fmus)
    assert run.index.name == "time" and list(run.columns) == list(cli.columns)
    assert series(run) == series(cli)
    assert run.attrs["steps"] == round(STOP / 1e-3) == len(run) - 1


def test_a_failed_run_names_the_fmu_the_call_and_the_message(fmus):
    with pytest.raises(flexarm.SimulationError) as e:
        flexarm.simulate(actuator={"supply.pressure": -1.0}, stop_time=STOP, fmus=fmus)
    assert e.value.fmu == "actuator" and "fmi2" in e.value.call and e.value.log, str(e.value)
    assert e.value.log in str(e.value)
    with pytest.raises(flexarm.SimulationError, match="no.such"):
        flexarm.simulate(arm={"no.such": 1.0}, stop_time=STOP, fmus=fmus)


def test_a_sweep_on_two_workers_equals_the_samples_run_serially(client, fmus):
    swept = flexarm.sweep(GRID, METRICS, client=client, stop_time=STOP, fmus=fmus)
    assert len(swept) == 9 and swept["error"].isna().all(), swept["error"]
    pd.testing.assert_frame_equal(swept, serial(GRID, fmus), check_exact=True, check_dtype=False)
    # The parameters reach the FMUs: more supply pressure, a faster stroke.
    stroke = swept.groupby("actuator.supply.pressure")["stroke_time"].mean()
    assert stroke.is_monotonic_decreasing, stroke


def test_one_sweep_sample_equals_the_cli_run(client, fmus, cli):
    swept = flexarm.sweep(GRID, {"series": series}, client=client, stop_time=STOP, fmus=fmus)
    at = swept[(swept["actuator.supply.pressure"] == CLI_PRESSURE)
               & (swept["actuator.needle1.effectiveArea"] == 3.0e-6)]
    assert len(at) == 1 and at["series"].iloc[0] == series(cli)


def test_a_diverging_sample_is_a_row_with_its_error_and_the_others_run(client, fmus, tmp_path):
    """At a supply of 100 bar, the top of its declared range, the rod drives the piston through
    the arm's end stop within 0.2 s, beyond the stroke by more than the dead length, which the
    actuator refuses (fmi2Error naming the input and its range)."""
    grid = {"actuator.supply.pressure": [2.5e5, 1e7, 4.0e5]}
    parquet = tmp_path / "sweep.parquet"
    swept = flexarm.sweep(grid, ["stroke_time"], client=client, stop_time=STOP, fmus=fmus, parquet=parquet)
    pd.testing.assert_frame_equal(pd.read_parquet(parquet), swept, check_dtype=False)
    assert list(swept["actuator.supply.pressure"]) == grid["actuator.supply.pressure"]
    failed = swept["error"].notna()
    assert list(failed) == [False, True, False]
    assert "SimulationError: FMU `actuator`: fmi2SetReal(piston.position" in swept["error"][1], swept["error"][1]
    assert "is outside" in swept["error"][1], swept["error"][1]
    assert swept["stroke_time"][[0, 2]].notna().all() and pd.isna(swept["stroke_time"][1])


def test_a_worker_killed_while_it_runs_loses_no_row(client, fmus, tmp_path):
    marker = tmp_path / "killed"

    def kill_once(run):
        """Kills the worker process running the first sample to get here, once."""
        if not marker.exists():
            marker.touch()
            os._exit(1)
        return series(run)

    swept = flexarm.sweep(GRID, {"series": kill_once}, client=client, stop_time=STOP, fmus=fmus)
    assert marker.exists()
    assert len(swept) == 9 and swept["error"].isna().all(), swept["error"]
    expected = serial(GRID, fmus)
    assert list(swept["series"]) == list(expected["series"])


def test_fit_recovers_two_needle_areas_and_the_viscous_friction(client, fmus, tmp_path):
    """Synthetic measurements (base.angle and both port pressures, 0.5 % noise) of an extend
    and a retract; the fit starts 30 % off and lands within 2 %."""
    text = (ROOT / "scenarios" / "paper.toml").read_text()
    text = text.replace("[[0.0, 1.0], [1.5, 0.0], [3.0, -1.0], [4.5, 0.0]]", "[[0.0, 1.0], [0.8, -1.0]]")
    assert "[0.8, -1.0]" in text
    true = {"actuator.needle1.effectiveArea": 2.5e-6, "actuator.needle2.effectiveArea": 3.5e-6,
            "actuator.friction.Kv": 300.0}
    signals = ["arm.base.angle", "actuator.chamber1.pressure", "actuator.chamber2.pressure"]
    actuator = {k.removeprefix("actuator."): v for k, v in true.items()}
    run = flexarm.simulate(text, actuator=actuator, stop_time=STOP, fmus=fmus).iloc[::10]
    rng = np.random.default_rng(7)
    measured = run[signals] + rng.normal(0.0, 0.005, (len(run), 3)) * run[signals].std().to_numpy()
    start = {name: (v * f, v * 0.3, v * 3.0) for (name, v), f in zip(true.items(), [1.3, 0.7, 1.3])}
    result = flexarm.fit(measured.reset_index(), start, signals, client=client, scenario=text,
                         stop_time=STOP, fmus=fmus)
    error = (result.estimates / pd.Series(true) - 1.0).abs()
    assert (error < 0.02).all(), (result.estimates, error)
    assert (result.standard_errors > 0).all() and list(result.residuals.columns) == signals
    result.plot(tmp_path / "fit.png")
    assert (tmp_path / "fit.png").stat().st_size > 10_000


def test_plot_map_writes_a_png_of_a_sweep_with_each_value_in_its_cell(client, fmus, tmp_path):
    grid = {"actuator.supply.pressure": [2.5e5, 4.0e5], "actuator.needle2.effectiveArea": [2.0e-6, 4.5e-6]}
    swept = flexarm.sweep(grid, ["tip_rms"], client=client, stop_time=0.3, fmus=fmus)
    x, y = grid
    fig = flexarm.plot_map(swept, x, y, "tip_rms", tmp_path / "map.png", scale=1e3)
    assert (tmp_path / "map.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    cells = fig.axes[0].collections[0].get_array().reshape(2, 2)   # rows y, columns x, ascending
    for row in swept.to_dict("records"):
        assert cells[grid[y].index(row[y]), grid[x].index(row[x])] == row["tip_rms"] * 1e3
    assert len(set(cells.ravel())) == 4, cells
