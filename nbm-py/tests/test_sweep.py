"""nbm.sweep: the grid's table here and on a Dask cluster, to the bit; a worker lost midway;
failed variants as rows; the design database and its resume; the same table as `nbm sweep`."""

import os
import shutil
import signal
import sqlite3
import subprocess
import sys
import threading
import time

import numpy as np
import pandas as pd
import pytest

import nbm

from conftest import model_path, read_csv, run_cli

WEAK_SPRING = model_path("weak_spring")
CAMSHAFT16 = model_path("camshaft16")

# 10 speeds × 4 masses: 40 variants, past the follower's separation (about 908 rpm at 0.3 kg)
# at the top.
SPEEDS = [400.0 + 70.0 * k for k in range(10)]
MASSES = {"branch.main.mass": [0.2, 0.3, 0.4, 0.5]}


def same_to_the_bit(a: pd.DataFrame, b: pd.DataFrame) -> None:
    assert list(a.columns) == list(b.columns)
    assert len(a) == len(b)
    for name in a.columns:
        x, y = a[name].to_numpy(), b[name].to_numpy()
        if x.dtype == np.float64:
            assert np.array_equal(x.view(np.int64), y.view(np.int64)), name
        else:
            assert list(x) == list(y), name


@pytest.fixture(scope="module")
def weak_spring():
    return nbm.Model.load(str(WEAK_SPRING))


@pytest.fixture(scope="module")
def local_table(weak_spring):
    return nbm.sweep(weak_spring, SPEEDS, MASSES, revs=2)


@pytest.fixture(scope="module")
def cluster():
    distributed = pytest.importorskip("dask.distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None
    ) as cluster, distributed.Client(cluster) as client:
        yield client


def test_the_table_has_a_row_per_variant_in_grid_order(local_table):
    table = local_table
    assert len(table) == 40
    assert list(table["index"]) == list(range(40))
    assert list(table["rpm"]) == SPEEDS * 4
    assert list(table["branch.main.mass"]) == [m for m in MASSES["branch.main.mass"] for _ in SPEEDS]
    assert set(table["status"]) == {"ok"}
    assert table["error"].isna().all()
    assert len(set(table["model_hash"])) == 1 and len(table["model_hash"][0]) == 64
    assert set(table["version"]) == {nbm.__version__}
    # Heavier followers leave the cam at lower speeds; the lightest keeps contact throughout.
    lost = table.groupby("branch.main.mass")["lost_contact"].sum()
    assert lost[0.2] <= lost[0.3] <= lost[0.4] <= lost[0.5]
    assert lost[0.5] > lost[0.2]
    # Where the follower leaves its cam, the table says at which angle.
    assert (table["leaves1_deg"].notna() == (table["lost_contact"])).all()


def test_the_table_is_the_same_whatever_the_threads(weak_spring, local_table):
    one = nbm.sweep(weak_spring, SPEEDS, MASSES, revs=2, threads=1)
    same_to_the_bit(one, local_table)


def test_the_table_is_that_of_nbm_sweep(tmp_path, nbm_bin, weak_spring):
    # The values of 0.2:0.4:0.1 as the tool makes them.
    masses = [0.2, 0.2 + 0.1, 0.4]
    table = nbm.sweep(weak_spring, [1000.0], {"branch.main.mass": masses}, revs=2)
    run_cli(
        nbm_bin, "sweep", str(WEAK_SPRING), "--rpm", "1000", "--param",
        "branch.main.mass=0.2:0.4:0.1", "--revs", "2", "--out", str(tmp_path),
    )
    header, rows = read_csv_mixed(tmp_path / "sweep.csv")
    assert [float(r["branch.main.mass_kg"]) for r in rows] == masses
    # The CSV's columns name their units (docs/model.md, "Outputs"); the table keeps the design
    # database's names.
    columns = {
        "speed_fluctuation_of_mean": "speed_fluctuation",
        "peak1_of_lift": "peak1",
        "peak1_m": "peak1_m",
        "min_contact1_N": "min_contact1",
        "min_contact1_deg": "min_contact1_deg",
    }
    for k, row in enumerate(rows):
        for csv_name, name in columns.items():
            assert float(row[csv_name]) == table[name][k], name


def read_csv_mixed(path):
    import csv

    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return list(rows[0]), rows


def test_dask_gives_the_local_table_to_the_bit(cluster, weak_spring, local_table):
    on_dask = nbm.sweep(weak_spring, SPEEDS, MASSES, revs=2, client=cluster, chunk_size=3)
    same_to_the_bit(on_dask, local_table)


def test_a_measured_cam_reaches_the_workers_with_its_descriptor(cluster, tmp_path):
    # The lift table is read once, when the study is made, and shipped in its spec: the workers
    # rebuild the model from it, so the file may be gone by the time they run.
    from nbm import _nbm, _sweep

    for name in ["measured_lift.yaml", "measured_lift.csv"]:
        shutil.copy(model_path("measured_lift").with_name(name), tmp_path / name)
    model = nbm.Model.load(str(tmp_path / "measured_lift.yaml"))
    study = _nbm.Study(model, 2.0, False, 90, 1e-6)
    variants = study.grid([600.0, 900.0], [])
    here = study.run(variants)
    (tmp_path / "measured_lift.csv").unlink()
    there = cluster.submit(_sweep._run_chunk, study.spec, variants, pure=False).result()
    assert there == here
    assert all(error is None for error in _nbm.records_table(here)["error"])


def test_a_worker_lost_midway_costs_no_variant(cluster, tmp_path):
    camshaft = nbm.Model.load(str(CAMSHAFT16))
    speeds = [400.0 + 25.0 * k for k in range(20)]
    params = {"branch.main.mass": [0.3, 0.35]}
    db = str(tmp_path / "study.sqlite")
    out = {}

    def run():
        out["table"] = nbm.sweep(
            camshaft, speeds, params, revs=2, client=cluster, chunk_size=2, db=db
        )

    sweeping = threading.Thread(target=run)
    sweeping.start()
    deadline = time.time() + 120
    while kept(db) < 4:
        assert time.time() < deadline, "no variant finished"
        time.sleep(0.05)
    assert kept(db) < 40
    victim = next(iter(cluster.run(os.getpid).values()))
    os.kill(victim, signal.SIGKILL)
    sweeping.join(timeout=300)
    assert not sweeping.is_alive()
    table = out["table"]
    assert len(table) == 40 and list(table["index"]) == list(range(40))
    assert set(table["status"]) == {"ok"}
    assert kept(db) == 40
    local = nbm.sweep(camshaft, speeds, params, revs=2)
    same_to_the_bit(table, local)


def kept(db: str) -> int:
    """Variants in the database, read by another process: two SQLite libraries in one process
    (Python's and nbm's own) do not see each other's locks, so a reader beside a live sweep
    must be in a process of its own."""
    if not os.path.exists(db):
        return 0
    count = subprocess.run(
        [sys.executable, "-c", COUNT, db], capture_output=True, text=True, check=False
    )
    return int(count.stdout) if count.returncode == 0 else 0


COUNT = """
import sqlite3, sys
with sqlite3.connect(sys.argv[1]) as connection:
    print(connection.execute("select count(*) from variants").fetchone()[0])
"""


def test_a_failed_variant_is_a_row_with_its_error(weak_spring):
    table = nbm.sweep(weak_spring, [600.0], {"branch.main.mass": [0.3, -1.0]}, revs=1)
    assert list(table["status"]) == ["ok", "failed"]
    assert pd.isna(table["error"][0])
    assert "mass" in table["error"][1]
    assert np.isnan(table["largest_peak"][1])


def test_the_database_resumes_and_skips_what_it_holds(tmp_path, weak_spring, local_table):
    db = str(tmp_path / "study.sqlite")
    first = nbm.sweep(weak_spring, SPEEDS[:5], MASSES, revs=2, db=db)
    assert len(first) == 20 and kept(db) == 20
    whole = nbm.sweep(weak_spring, SPEEDS, MASSES, revs=2, db=db)
    assert kept(db) == 40
    same_to_the_bit(whole, local_table)
    with sqlite3.connect(db) as connection:
        runs = connection.execute("select model_hash, version from runs").fetchall()
        duplicates = connection.execute(
            "select count(*) from (select key from variants group by run_id, key having count(*) > 1)"
        ).fetchone()[0]
    assert runs == [(whole["model_hash"][0], nbm.__version__)]
    assert duplicates == 0
    # Read back with pandas, as the README shows.
    with sqlite3.connect(db) as connection:
        variants = pd.read_sql("select * from variants", connection)
    assert len(variants) == 40


def test_bad_grids_are_value_errors(weak_spring):
    for rpm, params, expected in [
        ([], None, "at least one speed"),
        ([-5.0], None, "positive"),
        ([600.0, 600.0], None, "twice"),
        ([600.0], {"branch.main.mass": []}, "no values"),
    ]:
        with pytest.raises(ValueError, match=expected):
            nbm.sweep(weak_spring, rpm, params)
    with pytest.raises(ValueError, match="revs"):
        nbm.sweep(weak_spring, [600.0], revs=-1)
    with pytest.raises(ValueError, match="threads.*a core"):
        nbm.sweep(weak_spring, [600.0], threads=2**40)
    with pytest.raises(ValueError, match="samples_per_rev"):
        nbm.sweep(weak_spring, [600.0], samples_per_rev=10**9)


def test_ctrl_c_keeps_the_finished_variants_and_a_rerun_completes_them(tmp_path):
    camshaft = nbm.Model.load(str(CAMSHAFT16))
    speeds = [400.0 + 25.0 * k for k in range(16)]
    db = str(tmp_path / "study.sqlite")

    def interrupt_after_two():
        deadline = time.time() + 120
        while kept(db) < 2 and time.time() < deadline:
            time.sleep(0.05)
        os.kill(os.getpid(), signal.SIGINT)

    interrupter = threading.Thread(target=interrupt_after_two)
    interrupter.start()
    with pytest.raises(KeyboardInterrupt):
        nbm.sweep(camshaft, speeds, revs=2, threads=1, db=db)
    interrupter.join()
    done = kept(db)
    assert 2 <= done < 16
    resumed = nbm.sweep(camshaft, speeds, revs=2, threads=1, db=db)
    assert kept(db) == 16
    same_to_the_bit(resumed, nbm.sweep(camshaft, speeds, revs=2))


def test_each_design_has_the_separation_speed_nbm_sweep_prints(tmp_path, nbm_bin, local_table):
    printed = run_cli(
        nbm_bin, "sweep", str(WEAK_SPRING), "--rpm", "400:1030:70", "--revs", "2",
        "--out", str(tmp_path),
    )
    line = next(l for l in printed.splitlines() if l.startswith("branch 1:"))
    assert "leaves its cam from" in line, printed
    expected = float(line.split("from ")[1].split(" rpm")[0])
    design = local_table[local_table["branch.main.mass"] == 0.3]
    assert design["separation1_rpm"].nunique() == 1
    assert round(design["separation1_rpm"].iloc[0], 2) == expected
    # A lighter follower separates later, or not at all within the grid.
    light = local_table[local_table["branch.main.mass"] == 0.2]["separation1_rpm"].iloc[0]
    assert np.isnan(light) or light > expected


def test_a_cli_sweep_killed_midway_resumes_with_every_variant_once(tmp_path, nbm_bin):
    db = str(tmp_path / "study.sqlite")
    command = [
        str(nbm_bin), "sweep", str(CAMSHAFT16), "--rpm", "400:775:25", "--revs", "2",
        "--threads", "1", "--db", db, "--out", str(tmp_path / "out"),
    ]
    child = subprocess.Popen(command, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.time() + 120
    while kept(db) < 2:
        assert time.time() < deadline, "the sweep keeps no variant"
        time.sleep(0.05)
    child.send_signal(signal.SIGTERM)
    _, stderr = child.communicate(timeout=120)
    assert child.returncode == 130, stderr
    done = kept(db)
    assert 2 <= done < 16 and f"{done} of 16 variants done" in stderr
    rerun = subprocess.run(command, capture_output=True, text=True, check=False)
    assert rerun.returncode == 0, rerun.stderr
    assert f"{done} of 16 variants already there" in rerun.stdout
    with sqlite3.connect(db) as connection:
        keys = [k for (k,) in connection.execute("select key from variants")]
    assert len(keys) == 16 and len(set(keys)) == 16
