"""Sweeps: a grid of variants of one model, run on every core here or on a Dask cluster.

A variant is a speed and a set of parameter overrides by path (``branch.main.mass``,
``branches.3.cam.phase_deg``; docs/model.md, "Parameters"). Each runs from the rigid rotation
as ``nbm sweep`` runs it, and is deterministic: the same grid gives the same table, to the bit,
locally or on any number of Dask workers in any order.
"""

from __future__ import annotations

import math
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple

from . import _nbm

Variant = Tuple[int, float, List[Tuple[str, float]]]

__all__ = ["sweep"]


def sweep(
    model: "_nbm.Model",
    rpm: Iterable[float],
    params: Optional[Mapping[str, Sequence[float]]] = None,
    *,
    revs: float = 5.0,
    steady: bool = False,
    samples_per_rev: int = 360,
    rtol: float = 1e-6,
    contact: Optional[str] = None,
    client: Any = None,
    db: Optional[str] = None,
    threads: Optional[int] = None,
    chunk_size: Optional[int] = None,
):
    """Run every combination of the speeds ``rpm`` and the values in ``params``.

    Each variant starts from the rigid rotation at its speed and runs ``revs`` revolutions or,
    with ``steady=True``, to a steady state (DOPRI5 at ``rtol``; ``samples_per_rev`` samples a
    revolution). ``params`` maps parameter paths to their values; the first path varies slowest,
    the speed fastest. ``contact`` overrides every branch's contact law ("bilateral",
    "unilateral"), as the model's own override does when not given.

    Without ``client`` the variants run here on ``threads`` threads (every core by default),
    releasing the GIL; Ctrl-C stops the sweep once the variants under way are done. With a
    ``dask.distributed.Client`` they run on its workers in chunks of ``chunk_size`` variants
    (by default about four chunks per worker): each chunk goes out as the descriptor's text,
    the options and the variants, and comes back as plain bytes. A worker lost midway has its
    chunks run again elsewhere, and every variant is in the table once.

    With ``db`` (a path), every finished variant is kept in that SQLite design database as it
    arrives, and the variants it already holds for this study are not run again (README,
    "Design database"). While the sweep runs, read the database from another process: nbm's
    own SQLite and Python's ``sqlite3`` in one process do not see each other's locks.

    Returns a pandas DataFrame (a dict of columns without pandas), one row per variant in grid
    order: ``index``, ``rpm``, each parameter, ``status`` (``ok`` or ``failed``), ``error``,
    ``finish``, ``revolutions``, ``speed_fluctuation``, ``lost_contact``, ``held_on_cam``,
    ``largest_peak`` and its branch, ``min_contact`` (N) and its branch, ``steps``, per branch
    ``peak<j>``, ``peak<j>_m``, ``min_contact<j>``, ``min_contact<j>_deg`` and
    ``leaves<j>_deg`` (the cam angle where the follower first leaves, NaN if it does not) and
    ``separation<j>_rpm`` (the speed from which the follower of the row's design leaves its cam,
    over the grid's speeds; NaN if it keeps contact), then the options (``revs``, ``steady``,
    ``samples_per_rev``, ``rtol``, ``contact``), ``model_hash`` and ``version``. A variant that
    failed is a row with its error.
    """
    grid_params = [(str(path), [float(v) for v in values]) for path, values in (params or {}).items()]
    study = _nbm.Study(model, float(revs), bool(steady), int(samples_per_rev), float(rtol), contact)
    variants: List[Variant] = study.grid([float(r) for r in rpm], grid_params)
    if client is None:
        records = study.run_local(variants, threads, db)
    else:
        records = _on_dask(study, variants, client, db, chunk_size)
    columns: Dict[str, Any] = _nbm.records_table(records)
    contact_law = study.spec[1]
    n = len(variants)
    columns["revs"] = [math.nan if steady else float(revs)] * n
    columns["steady"] = [bool(steady)] * n
    columns["samples_per_rev"] = [int(samples_per_rev)] * n
    columns["rtol"] = [float(rtol)] * n
    columns["contact"] = [contact_law] * n
    columns["model_hash"] = [study.model_hash] * n
    columns["version"] = [_nbm.__version__] * n
    try:
        import pandas  # type: ignore[import-untyped]
    except ImportError:
        return columns
    return pandas.DataFrame(columns)


def _on_dask(study, variants: List[Variant], client, db, chunk_size) -> List[bytes]:
    from dask.distributed import as_completed

    kept, todo = study.pending(db, variants) if db is not None else ([], variants)
    if chunk_size is None:
        workers = max(1, len(client.scheduler_info().get("workers", {})))
        chunk_size = max(1, math.ceil(len(todo) / (4 * workers)))
    if chunk_size < 1:
        raise ValueError(f"invalid value '{chunk_size}' for chunk_size: must be at least 1")
    chunks = [todo[k : k + chunk_size] for k in range(0, len(todo), chunk_size)]
    spec = study.spec
    # pure=False: a chunk is always run, never taken from another sweep's results.
    futures = [client.submit(_run_chunk, spec, chunk, pure=False) for chunk in chunks]
    chunk_of = {future.key: chunk for future, chunk in zip(futures, chunks)}
    by_index: Dict[int, bytes] = dict(kept)
    for future in as_completed(futures):
        records = future.result()
        if db is not None:
            study.keep(db, records)
        for (index, _, _), record in zip(chunk_of[future.key], records):
            by_index[index] = record
    return [by_index[index] for index, _, _ in variants]


def _run_chunk(spec, chunk: List[Variant]) -> List[bytes]:
    """A worker's task: rebuild the study from plain data and run its chunk."""
    return _nbm.Study.from_spec(spec).run(chunk)
