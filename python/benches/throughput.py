"""Throughput of the paper's experiment (10 s simulated): runs per second serially, on a
multiprocessing Pool (what the machine gives to parallel work without Dask) and on a
LocalCluster of N single-threaded workers, and Dask's per-task overhead (samples of one macro
step, whose run costs next to nothing). Usage: python throughput.py [WORKERS] [RUNS]"""
import multiprocessing
import sys
import time

from distributed import Client, LocalCluster

import flexarm

WORKERS = int(sys.argv[1]) if len(sys.argv) > 1 else 2
RUNS = int(sys.argv[2]) if len(sys.argv) > 2 else 40
GRID = {"actuator.supply.pressure": [3.1e5 + i for i in range(RUNS)]}


def timed(f):
    start = time.perf_counter()
    f()
    return time.perf_counter() - start


def one(pressure):
    return flexarm.simulate(actuator={"supply.pressure": pressure}).attrs["steps"]


def main():
    flexarm.simulate(stop_time=0.01)  # opens the FMU pair once, as a worker does
    serial = timed(lambda: [flexarm.simulate(actuator={"supply.pressure": p})
                            for p in GRID["actuator.supply.pressure"]])
    print(f"serial: {RUNS / serial:.2f} runs/s ({serial / RUNS * 1e3:.0f} ms a run)")
    with multiprocessing.get_context("spawn").Pool(WORKERS) as pool:
        pool.map(one, [3.1e5] * WORKERS)  # opens the FMU pair in each process
        pooled = timed(lambda: pool.map(one, GRID["actuator.supply.pressure"], chunksize=1))
    print(f"{WORKERS} processes without Dask: {RUNS / pooled:.2f} runs/s, {serial / pooled:.2f}x serial")
    with LocalCluster(n_workers=WORKERS, threads_per_worker=1, dashboard_address=None) as cluster, \
            Client(cluster) as client:
        flexarm.sweep(GRID, ["air_used"], client=client, stop_time=0.01)  # warm the workers
        # The machine is noisy: the median of three sweeps.
        swept = sorted(timed(lambda: flexarm.sweep(GRID, ["air_used"], client=client)) for _ in range(3))[1]
        print(f"{WORKERS} Dask workers: {RUNS / swept:.2f} runs/s, {serial / swept:.2f}x serial, "
              f"{pooled / swept:.2f}x the processes without Dask (median of 3 sweeps)")
        tiny = {"actuator.supply.pressure": [3.1e5 + i for i in range(10 * RUNS)]}
        overhead = timed(lambda: flexarm.sweep(tiny, ["air_used"], client=client, stop_time=0.001))
        print(f"per-task overhead: {overhead / len(tiny['actuator.supply.pressure']) * 1e3:.1f} ms "
              f"wall per sample of one macro step on {WORKERS} workers")


if __name__ == "__main__":
    main()
