"""Python gives the `nbm` tool's numbers to the bit: the same states.csv and perturbations.csv,
the same modes."""

import numpy as np
import pytest

import nbm
from conftest import model_path, read_csv, run_cli, table_columns

RUNS = [
    ("camshaft16", ["--rpm", "600"], dict(rpm=600)),
    ("valve_train", ["--rpm", "1500", "--revs", "2"], dict(rpm=1500, revs=2)),
    (
        "valve_train",
        ["--rpm", "1200", "--method", "gen-alpha", "--rho-inf", "0.7", "--samples-per-rev", "90"],
        dict(rpm=1200, method="gen-alpha", rho_inf=0.7, samples_per_rev=90),
    ),
    (
        "weak_spring",
        ["--rpm", "1000", "--method", "rk4", "--step", "2e-5", "--contact", "unilateral"],
        dict(rpm=1000, method="rk4", step=2e-5, contact="unilateral"),
    ),
]


@pytest.mark.parametrize("name,cli_args,kwargs", RUNS)
def test_simulate_equals_the_cli_csv(nbm_bin, tmp_path, name, cli_args, kwargs):
    run_cli(nbm_bin, "simulate", str(model_path(name)), *cli_args, "--out", str(tmp_path))
    result = nbm.Model.load(model_path(name)).simulate(**kwargs)
    for table, file in [(result.states, "states.csv"), (result.perturbations, "perturbations.csv")]:
        header, expected = read_csv(tmp_path / file)
        names, values = table_columns(table)
        assert names == header
        assert values.dtype == np.float64
        assert values.shape == expected.shape
        # Bit for bit (the tool prints the shortest text that reads back the same f64), NaN
        # (a normalized perturbation without a lift) included.
        assert np.array_equal(values, expected, equal_nan=True)


@pytest.mark.parametrize("name,rpm,angle", [("camshaft16", 0, 0), ("valve_train", 900, 40)])
def test_modes_equal_the_cli_csv(nbm_bin, name, rpm, angle):
    out = run_cli(nbm_bin, "modes", str(model_path(name)), "--rpm", str(rpm), "--angle-deg",
                  str(angle), "--csv")
    lines = out.strip().splitlines()
    assert lines[0] == "f_Hz,zeta_of_critical"
    expected = np.array([[float(x) for x in line.split(",")] for line in lines[1:]])
    modes = nbm.Model.load(model_path(name)).modes(rpm=rpm, angle_deg=angle)
    oscillatory = np.array([k == "oscillatory" for k in modes["kind"]])
    got = np.column_stack([modes["frequency_hz"][oscillatory], modes["damping_ratio"][oscillatory]])
    assert np.array_equal(got, expected)
    assert modes["main_frequency"] == expected[0, 0]
    assert modes["shapes"].shape == (len(modes["coordinates"]), len(modes["kind"]))


def test_stability_as_the_cli_prints_it(nbm_bin):
    out = run_cli(nbm_bin, "stability", str(model_path("valve_train")), "--rpm", "900")
    stability = nbm.Model.load(model_path("valve_train")).stability(900)
    assert f"{stability['steps']} RK4 steps" in out
    assert f"spectral radius (every other multiplier): {stability['spectral_radius']:.6f}" in out
    assert f"{stability['switches']} switches of unilateral elements" in out
    assert stability["verdict"] == "not applicable"
    assert f"branch {stability['branch']} leaves its cam at {stability['angle_deg']:.2f}°" in out
    assert stability["multipliers"].dtype == np.complex128
    assert np.all(np.diff(np.abs(stability["multipliers"])) <= 0)
