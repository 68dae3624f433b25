"""Throughput of one 200-variant steady sweep of the 16-BM on 2 workers, three ways: nbm.sweep
here (the Rust sweep, 2 threads), nbm.sweep on a Dask LocalCluster of 2 worker processes, and
`nbm sweep` (the command-line tool, 2 threads). Run from the repository's root:

    python nbm-py/benches/bench_sweep.py [--variants N]

It prints each way's wall time and variants per second, and the Dask/local ratio. The three
tables are checked to agree before any figure is printed.
"""

import argparse
import os
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np

import nbm

REPO = Path(__file__).resolve().parents[2]
MODEL = REPO / "examples" / "models" / "camshaft16.yaml"


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--variants", type=int, default=200)
    parser.add_argument("--nbm", default=str(REPO / "target" / "release" / "nbm"))
    args = parser.parse_args()
    step = 5
    speeds = [300.0 + step * k for k in range(args.variants)]
    model = nbm.Model.load(str(MODEL))

    started = time.perf_counter()
    local = nbm.sweep(model, speeds, steady=True, threads=2)
    local_s = time.perf_counter() - started

    from dask.distributed import Client, LocalCluster

    with LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, Client(cluster) as client:
        client.run(lambda: __import__("nbm"))  # each worker imports nbm before the clock starts
        started = time.perf_counter()
        on_dask = nbm.sweep(model, speeds, steady=True, client=client)
        dask_s = time.perf_counter() - started

    with tempfile.TemporaryDirectory() as out:
        started = time.perf_counter()
        subprocess.run(
            [args.nbm, "sweep", str(MODEL), "--rpm", f"{speeds[0]}:{speeds[-1]}:{step}",
             "--steady", "--threads", "2", "--out", out],
            check=True, capture_output=True,
        )
        cli_s = time.perf_counter() - started
        cli_fluctuation = np.loadtxt(
            os.path.join(out, "sweep.csv"), delimiter=",", skiprows=1, usecols=4
        )

    for name in local.columns:
        a, b = local[name].to_numpy(), on_dask[name].to_numpy()
        same = np.array_equal(a.view(np.int64), b.view(np.int64)) if a.dtype == np.float64 else list(a) == list(b)
        assert same, f"Dask and local differ in {name}"
    assert np.array_equal(cli_fluctuation, local["speed_fluctuation"].to_numpy())

    n = len(speeds)
    print(f"{n} steady variants of the 16-BM on 2 workers")
    for name, seconds in [("nbm.sweep, local", local_s), ("nbm.sweep, Dask", dask_s), ("nbm sweep (CLI)", cli_s)]:
        print(f"{name:<18} {seconds:8.1f} s  {n / seconds:6.2f} variants/s")
    print(f"Dask / local wall time: {dask_s / local_s:.3f}")


if __name__ == "__main__":
    main()
