"""The cost of calling a model from Python: `Model.acceleration` of the 16-BM per call, against
the Rust call of the same DynamicModel method that criterion measures (benches/typical.rs,
`acceleration/DynamicModel` at n = 16). Run from the repository's root, with the criterion
figure measured in the same session:

    cargo bench --bench typical -- 'acceleration/.*/16$'
    python nbm-py/benches/bench_overhead.py

It prints the time per Python call, its spread, and the same for `energy`, whose Rust cost is
small, so that its time is nearly all the call's own overhead.
"""

import statistics
import timeit
from pathlib import Path

import numpy as np

import nbm

REPO = Path(__file__).resolve().parents[2]


def per_call(function, calls: int = 20000, repeats: int = 7) -> tuple[float, float]:
    times = [t / calls for t in timeit.repeat(function, number=calls, repeat=repeats)]
    return min(times), statistics.median(times)


def main() -> None:
    model = nbm.Model.load(str(REPO / "examples" / "models" / "camshaft16.yaml"))
    rng = np.random.default_rng(1)
    q = rng.normal(scale=1e-4, size=model.dof)
    qd = np.full(model.dof, 62.8) + rng.normal(scale=1e-3, size=model.dof)
    for name, call in [
        ("acceleration", lambda: model.acceleration(0.0, q, qd)),
        ("energy", lambda: model.energy(q, qd)),
    ]:
        best, median = per_call(call)
        print(f"{name:<13} best {best * 1e6:7.3f} µs, median {median * 1e6:7.3f} µs per call")


if __name__ == "__main__":
    main()
