#!/usr/bin/python3
"""Wall time of one sweep run sequentially, on a process pool of 2, and on Dask LocalClusters
of 2 worker processes (grasp.sweep.local_cluster, with grasp.sweep.DASK_CONFIG; and one with
Dask's default settings), with the results checked equal. Reports the speed-ups over
sequential and each Dask path's cost per run against the plain process pool.

usage: PYTHONPATH=build/python /usr/bin/python3 bench/sweep_bench.py [--runs N] [--repeat R] [--views V]
Every executor is warmed by one sweep first, and only one Dask cluster exists at a time; the
medians of R repetitions are printed, the executors alternating within each repetition
(bench/RESULTS.md quotes one such run).
"""
import argparse
import concurrent.futures
import statistics
import tempfile
import time

import distributed

import grasp.sweep as sweep


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--runs", type=int, default=8)
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--views", type=int, default=12, help="views per object of each run (its size)")
    a = p.parse_args()
    spec = {"base": {"objects": ["mug", "coffee_can", "drill"], "views": a.views, "demo_stride": 3, "demo_scale": 0.1,
                     "experiments": ["classification"]},
            "grid": {"seed": list(range(1, a.runs + 1))}}

    def timed(executor):
        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            rows = sweep.run_sweep(spec, out, executor, progress=False)
            return time.perf_counter() - t0, rows["classification_accuracy"].tolist()

    tuned, default = "dask, grasp.sweep settings", "dask, Dask's defaults"
    clusters = {tuned: lambda: sweep.local_cluster(2),
                default: lambda: distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                                          host="127.0.0.1", dashboard_address="127.0.0.1:0",
                                                          worker_dashboard_address="127.0.0.1:0")}
    times = {"sequential": [], "process pool (2)": [], tuned: [], default: []}
    reference = None

    def record(name, executor):
        nonlocal reference
        t, values = timed(executor)
        if reference is None:
            reference = values
        assert values == reference, f"{name} gave other numbers"
        times[name].append(t)

    with concurrent.futures.ProcessPoolExecutor(2) as pool:
        timed(pool)  # warm: the pool's processes import grasp and run once
        for _ in range(a.repeat):
            record("sequential", None)
            record("process pool (2)", pool)
            # One cluster at a time: an idle cluster's own work would slow the other's runs.
            for name, make in clusters.items():
                with make() as cluster, distributed.Client(cluster) as client:
                    timed(client)  # warm, as the pool
                    record(name, client)
    med = {k: statistics.median(v) for k, v in times.items()}
    seq = med["sequential"]
    print(f"sweep of {a.runs} runs (3 objects x {a.views} views, leave-one-out), {seq / a.runs:.2f} s per run "
          f"sequentially; medians of {a.repeat}:")
    for name, t in med.items():
        print(f"  {name:28s} {t:7.2f} s   {seq / t:5.2f}x sequential")
    for name in (tuned, default):
        extra = (med[name] - med["process pool (2)"]) / a.runs
        print(f"  {name}: cost per run against the process pool: {extra * 1e3:+.1f} ms")


if __name__ == "__main__":
    main()
