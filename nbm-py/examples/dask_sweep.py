"""A design study on a Dask cluster: the 16-BM's closing-spring preload × speed, every variant
run to its steady state on the cluster's workers and kept in a SQLite design database as it
arrives, so that a study stopped midway resumes where it stopped.

    python nbm-py/examples/dask_sweep.py                   # a LocalCluster of 2 processes
    python nbm-py/examples/dask_sweep.py tcp://host:8786   # an existing scheduler

The workers need the nbm package installed (`pip install ./nbm-py`), nothing else: each chunk of
variants goes out as the descriptor's text, the options and the variants, and comes back as
plain bytes.
"""

import sys
from pathlib import Path

from dask.distributed import Client, LocalCluster

import nbm

REPO = Path(__file__).resolve().parents[2]


def main() -> None:
    model = nbm.Model.load(str(REPO / "examples" / "models" / "camshaft16.yaml"))
    speeds = [400.0 + 50.0 * k for k in range(13)]
    preloads = {"branch.main.closing.force": [200.0, 250.0, 300.0, 350.0]}
    out = REPO / "out" / "dask"
    out.mkdir(parents=True, exist_ok=True)
    db = str(out / "study.sqlite")

    if len(sys.argv) > 1:
        client = Client(sys.argv[1])
    else:
        client = Client(LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None))
    with client:
        table = nbm.sweep(model, speeds, preloads, steady=True, client=client, db=db)

    print(f"{len(table)} variants, {int((table['status'] == 'ok').sum())} ran; kept in {db}")
    # The usual question: the smallest perturbation among the designs that keep 50 N of contact
    # force at every speed.
    by_design = table.groupby("branch.main.closing.force").agg(
        largest_peak=("largest_peak", "max"), min_contact=("min_contact", "min")
    )
    print(by_design)
    feasible = by_design[by_design["min_contact"] >= 50.0]
    if feasible.empty:
        print("no preload keeps 50 N of contact force up to the top speed")
    else:
        best = feasible["largest_peak"].idxmin()
        print(f"best preload: {best} N (largest peak {feasible.loc[best, 'largest_peak']:.3e} of the lift)")


if __name__ == "__main__":
    main()
