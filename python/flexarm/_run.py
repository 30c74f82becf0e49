"""One run: the scenario, the FMU pair (opened once per process) and the DataFrame."""

from __future__ import annotations

import os
import threading
from pathlib import Path

import numpy as np
import pandas as pd

from . import _core

Fmus = _core.Fmus

_opened: dict[tuple, Fmus] = {}
_lock = threading.Lock()


def default_fmus() -> tuple[Path, Path]:
    """The packaged FMUs: $FLEXARM_DIST, else the dist/ folder of the repository built from."""
    dist = Path(os.environ.get("FLEXARM_DIST", _core.DIST))
    return dist / "PneumaticActuator.fmu", dist / "FlexibleArm.fmu"


def open_fmus(fmus=None) -> Fmus:
    """An opened `Fmus`, given one, a pair of paths (actuator, arm) or None for the packaged
    pair. Pairs are opened once per process and reopened when a file changes."""
    if isinstance(fmus, Fmus):
        return fmus
    paths = [Path(p).resolve() for p in (fmus or default_fmus())]
    key = tuple((str(p), p.stat().st_mtime_ns) if p.exists() else (str(p), 0) for p in paths)
    with _lock:
        if key not in _opened:
            _opened[key] = Fmus(*map(str, paths))
        return _opened[key]


def _scenario(scenario):
    """(TOML text, origin) for the core, or None for the paper's experiment."""
    if scenario is None:
        return None
    is_text = isinstance(scenario, str) and ("\n" in scenario or "=" in scenario)
    if is_text and not os.path.isfile(scenario):
        return scenario, "<scenario text>"
    path = Path(scenario)
    return path.read_text(), str(path)


def simulate(
    scenario=None,
    actuator: dict | None = None,
    arm: dict | None = None,
    scheme: str | None = None,
    macro_step: float | None = None,
    stop_time: float | None = None,
    fmus=None,
) -> pd.DataFrame:
    """Runs a scenario (a TOML file or text; default the paper's experiment) with parameter
    overrides per FMU, returning every output indexed by time under the CLI's CSV names.

    Raises `SimulationError` (its `fmu`, `call`, `status` and `log` set for a failed FMU call).
    """
    columns, data, (steps, fmu_steps, forced, wall) = _core.run(
        open_fmus(fmus),
        _scenario(scenario),
        actuator or {},
        arm or {},
        scheme,
        macro_step,
        stop_time,
    )
    values = np.frombuffer(data, dtype=np.float64).reshape(len(columns), -1)
    frame = pd.DataFrame(dict(zip(columns[1:], values[1:])), index=pd.Index(values[0], name="time"))
    frame.attrs.update(steps=steps, fmu_steps=fmu_steps, forced=forced, wall_time=wall)
    return frame
