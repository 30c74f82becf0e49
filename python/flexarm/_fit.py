"""Identification: bounded least squares (scipy) of parameters against measured time series,
the Jacobian's columns (one run each) in parallel on a Dask client."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.optimize import least_squares

from ._bounds import resolve
from ._progress import progress_bar
from ._run import open_fmus, simulate
from ._sweep import local_client, split

#: Relative step of the forward differences of the Jacobian.
STEP = 1e-4


@dataclass
class Fit:
    """What `fit` found: estimates and standard errors by parameter, the weighted residuals and
    the fitted series at the measured times; `bounds` the start, lower and upper bound each
    parameter had."""

    estimates: pd.Series
    standard_errors: pd.Series
    residuals: pd.DataFrame
    measured: pd.DataFrame
    fitted: pd.DataFrame
    optimizer: object
    bounds: pd.DataFrame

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


@dataclass(eq=False)
class Residual:
    """The weighted residual at scaled parameters `u` (values `u * scale`), each signal divided
    by its measured standard deviation: picklable, so that the Jacobian's columns run as tasks."""

    names: list
    scale: np.ndarray
    data: pd.DataFrame
    options: dict

    def __call__(self, u: np.ndarray) -> np.ndarray:
        target = self.data.to_numpy().T
        run = simulated(dict(zip(self.names, u * self.scale)), self.data.index.to_numpy(),
                        list(self.data.columns), self.options)
        return ((run - target) / target.std(axis=1, keepdims=True)).ravel()


def _scale(bounds: pd.DataFrame) -> np.ndarray:
    """What each parameter is divided by: its start, or where that is 0 the bounds' width."""
    start, width = bounds["start"].abs().to_numpy(), (bounds["upper"] - bounds["lower"]).to_numpy()
    return np.where(start > 0, start, np.where(np.isfinite(width), width, 1.0))


def fit(measured, parameters: dict, signals, client=None, progress=None, **options) -> Fit:
    """Fits `parameters` ({name: (lower, upper) or (start, lower, upper)}, names prefixed
    `actuator.`/`arm.`; a missing start is the declared default, or the middle of the bounds
    where that lies outside them) so that the runs' `signals` match `measured` (a DataFrame or
    CSV with `time`). Each signal's residual is scaled by its measured standard deviation.
    A progress bar of the runs shows on a terminal (`progress` None), always (True) or never
    (False). `options` go to `simulate`."""
    data = _measured(measured, signals)
    bounds = resolve(parameters, open_fmus(options.get("fmus")).paths)
    names, scale = list(bounds.index), _scale(bounds)
    residual = Residual(names, scale, data, options)
    own = client is None
    client = local_client() if own else client
    with progress_bar(progress, "fit") as bar:
        try:
            opt = _optimize(residual, bounds, client, bar)
        finally:
            if own:
                cluster = client.cluster
                client.close()
                cluster.close()
        estimates = pd.Series(opt.x * scale, index=names)
        fitted = simulated(dict(estimates), data.index.to_numpy(), list(signals), options)
        bar.update(1)
    dof = max(opt.fun.size - len(names), 1)
    covariance = np.linalg.pinv(opt.jac.T @ opt.jac) * (opt.fun @ opt.fun) / dof
    errors = pd.Series(np.sqrt(np.diag(covariance)) * scale, index=names)
    residuals = pd.DataFrame(opt.fun.reshape(fitted.shape).T, index=data.index, columns=data.columns)
    fitted = pd.DataFrame(fitted.T, index=data.index, columns=data.columns)
    return Fit(estimates, errors, residuals, data, fitted, opt, bounds)


def _optimize(residual: Residual, bounds: pd.DataFrame, client, bar):
    """scipy's trust region reflective least squares in the scaled parameters, the forward
    differences of each Jacobian as parallel tasks; every run counted on `bar`."""
    lower, upper = (bounds[b].to_numpy() / residual.scale for b in ("lower", "upper"))
    last = {}

    def here(u):
        r = residual(u)
        last.update(u=u.copy(), r=r)
        bar.update(1)
        bar.set_postfix(cost=f"{0.5 * r @ r:.4g}")
        return r

    def jacobian(u):
        base = last["r"] if np.array_equal(last.get("u"), u) else here(u)
        h = STEP * np.maximum(np.abs(u), 1.0)
        h = np.where(u + h <= upper, h, -h)
        steps = [u + h[i] * np.eye(len(u))[i] for i in range(len(u))]
        columns = client.gather([client.submit(residual, s, pure=False) for s in steps])
        bar.update(len(steps))
        return np.column_stack([(c - base) / h[i] for i, c in enumerate(columns)])

    start = bounds["start"].to_numpy() / residual.scale
    return least_squares(here, start, jac=jacobian, bounds=(lower, upper), x_scale="jac")
