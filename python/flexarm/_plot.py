"""Maps of a sweep: one metric over two swept parameters, as a heat map with contour lines."""

from __future__ import annotations

import numpy as np
import pandas as pd


def plot_map(results: pd.DataFrame, x: str, y: str, z: str, path=None, *, levels=None,
             scale: float = 1.0, label: str | None = None, limit: float | None = None,
             cmap: str = "viridis"):
    """Heat map of column `z` of a sweep's `results` over the swept columns `x` and `y` (every
    (x, y) pair once, e.g. a full-factorial grid), with contour lines at `levels` (a count or
    values, in the scaled unit) and a heavy one at `limit`. `z` is multiplied by `scale` for
    display (e.g. 1e3 for m -> mm). Cells of failed samples stay blank. Returns a matplotlib
    Figure; saved as PNG to `path` when given."""
    from matplotlib.figure import Figure

    table = results.pivot(index=y, columns=x, values=z).sort_index().sort_index(axis=1)
    xs, ys = table.columns.to_numpy(float), table.index.to_numpy(float)
    values = np.ma.masked_invalid(table.to_numpy(float) * scale)
    fig = Figure(figsize=(6.4, 4.8))
    ax = fig.subplots()
    mesh = ax.pcolormesh(xs, ys, values, shading="nearest", cmap=cmap)
    fig.colorbar(mesh, ax=ax, label=label or z)
    if len(xs) > 1 and len(ys) > 1:
        lines = ax.contour(xs, ys, values, levels=levels if levels is not None else 6,
                           colors="white", linewidths=0.8)
        ax.clabel(lines, fontsize=8)
        if limit is not None and values.min() < limit < values.max():
            edge = ax.contour(xs, ys, values, levels=[limit], colors="red", linewidths=2.0)
            ax.clabel(edge, fontsize=9, fmt="%g")
    ax.set_xlabel(x)
    ax.set_ylabel(y)
    fig.tight_layout()
    if path is not None:
        fig.savefig(path, dpi=120)
    return fig
