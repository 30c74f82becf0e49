"""Identification of the two meter-out needle openings from a synthetic measurement: the
paper's experiment shortened to an extend and a retract (2 s), base.angle and both chamber
pressures every 10 ms with 0.5 % noise, fitted from a start 30 % off. Writes
docs/figures/needle_fit.png and prints estimate, standard error and truth.

    python python/examples/needle_fit.py
"""

from pathlib import Path

import numpy as np
import pandas as pd

import flexarm

ROOT = Path(__file__).resolve().parents[2]
SCENARIO = (ROOT / "scenarios" / "paper.toml").read_text().replace(
    "[[0.0, 1.0], [1.5, 0.0], [3.0, -1.0], [4.5, 0.0]]", "[[0.0, 1.0], [0.8, -1.0]]")
STOP = 2.0
TRUTH = {"actuator.needle1.effectiveArea": 2.5e-6, "actuator.needle2.effectiveArea": 3.5e-6}
SIGNALS = ["arm.base.angle", "actuator.chamber1.pressure", "actuator.chamber2.pressure"]
NOISE = 0.005   # of each signal's standard deviation


def measurement() -> pd.DataFrame:
    """The run at the true openings, every 10th macro step, with Gaussian noise."""
    actuator = {k.removeprefix("actuator."): v for k, v in TRUTH.items()}
    run = flexarm.simulate(SCENARIO, actuator=actuator, stop_time=STOP).iloc[::10][SIGNALS]
    noise = np.random.default_rng(7).normal(0.0, NOISE, run.shape) * run.std().to_numpy()
    return (run + noise).reset_index()


def main():
    assert "[0.8, -1.0]" in SCENARIO
    start = {name: (v * f, v * 0.3, v * 3.0) for (name, v), f in zip(TRUTH.items(), [1.3, 0.7])}
    fit = flexarm.fit(measurement(), start, SIGNALS, scenario=SCENARIO, stop_time=STOP)
    fit.plot(ROOT / "docs" / "figures" / "needle_fit.png")
    table = pd.DataFrame({"start": {n: s[0] for n, s in start.items()},
                          "estimate": fit.estimates, "standard error": fit.standard_errors,
                          "truth": pd.Series(TRUTH)})
    table["error %"] = (table["estimate"] / table["truth"] - 1.0) * 100
    print(table.to_string(float_format="%.5g"))
    print(f"runs: {fit.optimizer.nfev} residuals, {fit.optimizer.njev} Jacobians; "
          f"weighted RMS residual {np.sqrt(np.mean(fit.residuals.to_numpy() ** 2)):.4g}")


if __name__ == "__main__":
    main()
