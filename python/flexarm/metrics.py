"""Ready metrics of a run's DataFrame. The swing metrics look at the first valve step (from
t = 0 to the first change of valve.command): the swing is base.angle's change over it."""

from __future__ import annotations

import numpy as np
import pandas as pd

#: Fraction of the swing that counts as arrived (stroke time).
ARRIVED = 0.9
#: Band around the final angle, as a fraction of the swing, that counts as settled.
SETTLED = 0.02


def _first_step(run: pd.DataFrame) -> pd.Series:
    command = run["valve.command"].to_numpy()
    changed = np.flatnonzero(command != command[0])
    end = changed[0] if changed.size else len(command)
    return run["arm.base.angle"].iloc[:end]


def _swing(run: pd.DataFrame):
    angle = _first_step(run)
    t, a = angle.index.to_numpy(), angle.to_numpy()
    return t, a, a[-1] - a[0]


def stroke_time(run: pd.DataFrame) -> float:
    """Time until base.angle has covered 90 % of the first step's swing, s."""
    t, a, swing = _swing(run)
    reached = np.flatnonzero(np.abs(a - a[0]) >= ARRIVED * abs(swing))
    return float(t[reached[0]] - t[0]) if reached.size else float("nan")


def overshoot(run: pd.DataFrame) -> float:
    """Largest excursion of base.angle past its final value in the first step, per swing."""
    _, a, swing = _swing(run)
    past = (a - a[-1]) * np.sign(swing)
    return float(max(past.max(), 0.0) / abs(swing))


def settling_time(run: pd.DataFrame) -> float:
    """Time after which base.angle stays within 2 % of the swing of its final value, s."""
    t, a, swing = _swing(run)
    outside = np.flatnonzero(np.abs(a - a[-1]) > SETTLED * abs(swing))
    return float(t[outside[-1] + 1] - t[0]) if outside.size else 0.0


def tip_peak(run: pd.DataFrame) -> float:
    """Peak |tip.deflection|, m."""
    return float(run["arm.tip.deflection"].abs().max())


def tip_rms(run: pd.DataFrame) -> float:
    """Root mean square of tip.deflection over the samples, m."""
    return float(np.sqrt(np.mean(run["arm.tip.deflection"].to_numpy() ** 2)))


def force_peak(run: pd.DataFrame) -> float:
    """Peak |rod.force|, N."""
    return float(run["actuator.rod.force"].abs().max())


def air_used(run: pd.DataFrame) -> float:
    """Net mass drawn from the supply over the run, kg."""
    mass = run["actuator.supply.mass"]
    return float(mass.iloc[-1] - mass.iloc[0])


#: The ready metrics by name, for `sweep(metrics=[...])`.
METRICS = {
    f.__name__: f
    for f in (stroke_time, overshoot, settling_time, tip_peak, tip_rms, force_peak, air_used)
}
