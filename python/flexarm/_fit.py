"""Identification: bounded least squares (scipy) of parameters against measured time series,
the Jacobian's columns (one run each) in parallel on a Dask client."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.optimize import least_squares

from ._run import simulate
from ._sweep import local_client, split

#: Relative step of the forward differences of the Jacobian.
STEP = 1e-4


@dataclass
class Fit:
    """What `fit` found: estimates and standard errors by parameter, the weighted residuals and
    the fitted series at the measured times."""

    estimates: pd.Series
    standard_errors: pd.Series
    residuals: pd.DataFrame
    measured: pd.DataFrame
    fitted: pd.DataFrame
    optimizer: object

    def plot(self, path=None):
        """Measured against fitted, one panel per signal (a matplotlib Figure, which a notebook
        shows); saved to `path` when given."""
        from matplotlib.figure import Figure

        signals = list(self.measured.columns)
        fig = Figure(figsize=(7, 2.2 * len(signals)))
        axes = fig.subplots(len(signals), 1, sharex=True, squeeze=False)
        for ax, name in zip(axes[:, 0], signals):
            ax.plot(self.measured.index, self.measured[name], ".", ms=2, label="measured")
            ax.plot(self.fitted.index, self.fitted[name], "-", label="fitted")
            ax.set_ylabel(name)
        axes[0, 0].legend()
        axes[-1, 0].set_xlabel("time [s]")
        fig.tight_layout()
        if path is not None:
            fig.savefig(path, dpi=120)
        return fig


def _measured(measured, signals) -> pd.DataFrame:
    frame = pd.read_csv(measured) if isinstance(measured, (str, Path)) else measured
    if "time" in frame.columns:
        frame = frame.set_index("time")
    missing = [s for s in signals if s not in frame.columns]
    if missing:
        raise ValueError(f"the measurements have no {missing}")
    return frame[list(signals)]


def simulated(values: dict, times: np.ndarray, signals: list, options: dict) -> np.ndarray:
    """The signals of a run with these parameter values, at the measured times (interpolated),
    one row per signal."""
    actuator, arm = split(values)
    run = simulate(actuator=actuator, arm=arm, **options)
    t = run.index.to_numpy()
    return np.array([np.interp(times, t, run[s].to_numpy()) for s in signals])


def fit(measured, parameters: dict, signals, client=None, **options) -> Fit:
    """Fits `parameters` ({name: (start, lower, upper)}, names prefixed `actuator.`/`arm.`) so
    that the runs' `signals` match `measured` (a DataFrame or CSV with `time`). Each signal's
    residual is scaled by its measured standard deviation. `options` go to `simulate`."""
    data = _measured(measured, signals)
    times, target = data.index.to_numpy(), data.to_numpy().T
    scale = target.std(axis=1, keepdims=True)
    names = list(parameters)
    start = np.array([parameters[n][0] for n in names], dtype=float)
    lower = np.array([parameters[n][1] for n in names], dtype=float) / start
    upper = np.array([parameters[n][2] for n in names], dtype=float) / start
    own = client is None
    client = local_client() if own else client

    last = {}

    def residual(u):
        values = dict(zip(names, u * start))
        r = ((simulated(values, times, signals, options) - target) / scale).ravel()
        last.update(u=u.copy(), r=r)
        return r

    def jacobian(u):
        base = last["r"] if np.array_equal(last.get("u"), u) else residual(u)
        h = STEP * np.maximum(np.abs(u), 1.0)
        h = np.where(u + h <= upper, h, -h)
        steps = [u + h[i] * np.eye(len(u))[i] for i in range(len(u))]
        columns = client.gather([client.submit(residual, s, pure=False) for s in steps])
        return np.column_stack([(c - base) / h[i] for i, c in enumerate(columns)])

    try:
        opt = least_squares(residual, np.ones(len(names)), jac=jacobian, bounds=(lower, upper),
                            x_scale="jac")
    finally:
        if own:
            cluster = client.cluster
            client.close()
            cluster.close()
    estimates = pd.Series(opt.x * start, index=names)
    dof = max(opt.fun.size - len(names), 1)
    covariance = np.linalg.pinv(opt.jac.T @ opt.jac) * (opt.fun @ opt.fun) / dof
    errors = pd.Series(np.sqrt(np.diag(covariance)) * start, index=names)
    fitted = simulated(dict(estimates), times, signals, options)
    residuals = pd.DataFrame(opt.fun.reshape(target.shape).T, index=data.index, columns=data.columns)
    fitted = pd.DataFrame(fitted.T, index=data.index, columns=data.columns)
    return Fit(estimates, errors, residuals, data, fitted, opt)
