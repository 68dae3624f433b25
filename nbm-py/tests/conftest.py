"""Shared set-up: the repository's example models and the `nbm` command-line tool the Python
results are compared with (NBM_BIN, by default <repo>/target/release/nbm, from
`cargo build --release -p nbm-cli`)."""

import csv
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[2]
MODELS = REPO / "examples" / "models"


def model_path(name: str) -> Path:
    return MODELS / f"{name}.yaml"


@pytest.fixture(scope="session")
def nbm_bin() -> Path:
    path = Path(os.environ.get("NBM_BIN", REPO / "target" / "release" / "nbm"))
    if not path.is_file():
        pytest.fail(f"no nbm tool at {path}: run `cargo build --release -p nbm-cli` or set NBM_BIN")
    return path


def run_cli(nbm_bin: Path, *args: str) -> str:
    done = subprocess.run(
        [str(nbm_bin), *args], capture_output=True, text=True, check=False
    )
    assert done.returncode == 0, done.stderr
    return done.stdout


def read_csv(path: Path) -> tuple[list[str], np.ndarray]:
    """A CSV of numbers as its header and a float64 array, each value parsed by float() (which
    reads back exactly the f64 the tool printed)."""
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    return header, np.array([[float(x) for x in row] for row in body], dtype=np.float64).reshape(
        len(body), len(header)
    )


def table_columns(table) -> tuple[list[str], np.ndarray]:
    """A Result table (DataFrame or dict of arrays) as its column names and a 2-D array."""
    if isinstance(table, dict):
        names = list(table)
        return names, np.column_stack([table[n] for n in names])
    return list(table.columns), table.to_numpy(dtype=np.float64)
