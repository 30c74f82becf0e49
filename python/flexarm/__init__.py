"""The pneumatic flexible arm from Python: single runs of the Rust co-simulation master
(in-process, GIL released), parameter sweeps on Dask and identification of parameters."""

from ._core import SimulationError
from ._run import Fmus, default_fmus, simulate
from ._fit import Fit, fit
from .metrics import METRICS
from ._sweep import samples, sweep
from ._plot import plot_map

__all__ = [
    "METRICS",
    "Fit",
    "Fmus",
    "SimulationError",
    "default_fmus",
    "fit",
    "plot_map",
    "samples",
    "simulate",
    "sweep",
]
