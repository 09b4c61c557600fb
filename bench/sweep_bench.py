#!/usr/bin/python3
"""Wall time of one sweep run sequentially, on a process pool of 2, and on a Dask LocalCluster
of 2 worker processes (grasp.sweep), with the results checked equal. Reports the speed-ups over
sequential and the Dask path's cost per run against the plain process pool.

usage: PYTHONPATH=build/python /usr/bin/python3 bench/sweep_bench.py [--runs N] [--repeat R]
The medians of R repetitions of each are printed (bench/RESULTS.md quotes one such run).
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
    a = p.parse_args()
    spec = {"base": {"objects": ["mug", "coffee_can", "drill"], "views": 12, "demo_stride": 3, "demo_scale": 0.1,
                     "experiments": ["classification"]},
            "grid": {"seed": list(range(1, a.runs + 1))}}

    def timed(executor):
        with tempfile.TemporaryDirectory() as out:
            t0 = time.perf_counter()
            rows = sweep.run_sweep(spec, out, executor, progress=False)
            return time.perf_counter() - t0, rows["classification_accuracy"].tolist()

    times = {"sequential": [], "process pool (2)": [], "dask LocalCluster (2)": []}
    reference = None
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None) as c, \
            distributed.Client(c) as client, concurrent.futures.ProcessPoolExecutor(2) as pool:
        timed(pool)  # warm: the pool's processes import grasp once
        client.run(lambda: __import__("grasp.sweep"))
        for _ in range(a.repeat):
            for name, executor in (("sequential", None), ("process pool (2)", pool), ("dask LocalCluster (2)", client)):
                t, values = timed(executor)
                if reference is None:
                    reference = values
                assert values == reference, f"{name} gave other numbers"
                times[name].append(t)
    med = {k: statistics.median(v) for k, v in times.items()}
    seq = med["sequential"]
    print(f"sweep of {a.runs} runs (3 objects x 12 views, leave-one-out), medians of {a.repeat}:")
    for name, t in med.items():
        print(f"  {name:24s} {t:7.2f} s   {seq / t:5.2f}x sequential")
    extra = (med["dask LocalCluster (2)"] - med["process pool (2)"]) / a.runs
    print(f"  Dask's cost per run against the process pool: {extra * 1e3:+.1f} ms")


if __name__ == "__main__":
    main()
