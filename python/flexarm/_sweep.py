"""Parameter sweeps on a Dask distributed client: the samples in a few chunks per worker (one
task each, so that Dask's own cost per task is paid a few times per worker, not once per run),
each worker process opening the FMU pair once and reusing it (every run instantiates it
afresh)."""

from __future__ import annotations

import itertools
import math
import os
import uuid

import pandas as pd

from ._progress import progress_bar
from ._run import simulate
from .metrics import METRICS

PREFIXES = ("actuator.", "arm.")


def samples(grid) -> pd.DataFrame:
    """The samples of `grid`: a dict of lists (full factorial, last name fastest) or a
    DataFrame of samples (one row each), columns named `actuator.<p>` or `arm.<p>`."""
    if isinstance(grid, pd.DataFrame):
        frame = grid.reset_index(drop=True)
    else:
        names = list(grid)
        frame = pd.DataFrame(list(itertools.product(*(grid[n] for n in names))), columns=names)
    bad = [c for c in frame.columns if not str(c).startswith(PREFIXES)]
    if bad:
        raise ValueError(f"sweep parameters must start with actuator. or arm.: {bad}")
    return frame


def resolve_metrics(metrics) -> dict:
    """A dict of name → function of a run's DataFrame; ready metrics may be given by name."""
    if isinstance(metrics, (list, tuple)):
        metrics = {name: name for name in metrics}
    resolved = {}
    for name, f in metrics.items():
        if isinstance(f, str):
            if f not in METRICS:
                raise ValueError(f"unknown metric {f!r}; ready ones: {', '.join(METRICS)}")
            f = METRICS[f]
        resolved[name] = f
    return resolved


def split(sample: dict) -> tuple[dict, dict]:
    """The sample's parameters per FMU, their prefixes removed."""
    per = {p: {} for p in PREFIXES}
    for name, value in sample.items():
        prefix = next(p for p in PREFIXES if name.startswith(p))
        per[prefix][name[len(prefix):]] = value
    return per["actuator."], per["arm."]


def run_sample(sample: dict, metrics: dict, options: dict) -> dict:
    """The metrics of one sample, or its error: never raises."""
    actuator, arm = split(sample)
    try:
        run = simulate(actuator=actuator, arm=arm, **options)
        row = {name: f(run) for name, f in metrics.items()}
        row["error"] = None
    except Exception as e:  # a failed sample is a row, never the end of the sweep
        row = {name: None for name in metrics}
        row["error"] = f"{type(e).__name__}: {e}"
    return row


def run_samples(chunk: list[dict], metrics: dict, options: dict) -> list[dict]:
    """The rows of a chunk of samples, in order."""
    return [run_sample(sample, metrics, options) for sample in chunk]


#: Tasks per worker: enough that workers finishing at different times idle little at the end,
#: few enough that Dask's cost per task (about 5 ms) is a small part of a chunk.
CHUNKS_PER_WORKER = 4


def chunks(records: list, workers: int) -> list[list]:
    """`records` in consecutive chunks, `CHUNKS_PER_WORKER` per worker (fewer when short)."""
    size = max(1, math.ceil(len(records) / (CHUNKS_PER_WORKER * max(1, workers))))
    return [records[i:i + size] for i in range(0, len(records), size)]


def local_client():
    """A LocalCluster of one single-threaded worker process per core this process may use."""
    from distributed import Client, LocalCluster

    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    cluster = LocalCluster(n_workers=cores, threads_per_worker=1, processes=True)
    return Client(cluster)


def sweep(grid, metrics, client=None, parquet=None, progress=None, **options) -> pd.DataFrame:
    """Runs every sample of `grid` (see `samples`) on `client` (default: a LocalCluster sized to
    the cores, closed afterwards) and returns one row per sample: its parameters, the metrics
    and `error` (None, or why the sample failed). `options` go to `simulate` for every sample
    (scenario, scheme, macro_step, stop_time, fmus). Written to `parquet` when given. A progress
    bar of the runs shows on a terminal (`progress` None), always (True) or never (False)."""
    frame = samples(grid)
    metrics = resolve_metrics(metrics)
    own = client is None
    client = local_client() if own else client
    try:
        rows = _run_all(client, frame, metrics, options, progress)
    finally:
        if own:
            cluster = client.cluster
            client.close()
            cluster.close()
    result = pd.concat([frame, pd.DataFrame(rows, index=frame.index)], axis=1)
    if parquet is not None:
        result.to_parquet(parquet)
    return result


def _run_all(client, frame: pd.DataFrame, metrics: dict, options: dict, progress) -> list[dict]:
    from distributed import as_completed

    tag = uuid.uuid4().hex
    workers = len(client.scheduler_info().get("workers", {}))
    parts = chunks(frame.to_dict("records"), workers)
    futures = [
        client.submit(run_samples, c, metrics, options, key=f"flexarm-samples-{i}-{tag}")
        for i, c in enumerate(parts)
    ]
    sizes = {f.key: len(c) for f, c in zip(futures, parts)}
    with progress_bar(progress, "sweep", len(frame)) as bar:
        for done in as_completed(futures):
            bar.update(sizes[done.key])
    return [row for f, c in zip(futures, parts) for row in _result(f, c, metrics)]


def _result(future, chunk: list, metrics: dict) -> list[dict]:
    """A task's rows; a task Dask gave up on (its workers kept dying) gives error rows too."""
    try:
        return future.result()
    except Exception as e:
        row = {name: None for name in metrics}
        row["error"] = f"{type(e).__name__}: {e}"
        return [dict(row) for _ in chunk]
