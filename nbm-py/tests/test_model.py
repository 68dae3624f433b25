"""The model API: the reference values of the Rust tests to the bit, the matrix form and the
residual consistent with the accelerations, arguments checked, errors as the tool words them."""

import csv
import signal
import threading
import time
from collections import defaultdict

import numpy as np
import pytest

import nbm
from conftest import REPO, model_path

FIXTURE = REPO / "nbm-py" / "tests" / "reference" / "acceleration.csv"


@pytest.fixture(scope="module")
def camshaft():
    return nbm.Model.load(model_path("camshaft16"))


def reference_states():
    """The fixture of tests/reference_values.rs: per (model, case) t, q, qd, qdd and energy."""
    cases = defaultdict(lambda: defaultdict(dict))
    with open(FIXTURE, newline="") as f:
        for row in csv.DictReader(f):
            case = cases[(row["model"], int(row["case"]))]
            case["t"] = float(row["t"])
            case[row["quantity"]][int(row["index"])] = float(row["value"])
    for (name, case), values in sorted(cases.items()):
        vector = lambda key: np.array([values[key][i] for i in sorted(values[key])])
        yield name, case, values["t"], vector("q"), vector("qd"), vector("qdd"), values["energy"][0]


def test_acceleration_and_energy_equal_the_rust_reference_values():
    seen = 0
    for name, _, t, q, qd, qdd, energy in reference_states():
        model = nbm.Model.load(model_path(name))
        assert np.array_equal(model.acceleration(t, q, qd), qdd)
        assert model.energy(q, qd) == energy
        seen += 1
    assert seen == 6


def test_acceleration_solves_the_matrix_form_and_zeroes_the_residual():
    for name, _, t, q, qd, _, _ in reference_states():
        model = nbm.Model.load(model_path(name))
        qdd = model.acceleration(t, q, qd)
        m = model.matrices(t, q, qd)
        assert set(m) == {"Mj", "Mb", "Mc", "Feq"}
        assert m["Mj"].shape == (model.dof, model.dof) and m["Feq"].shape == (model.dof,)
        # docs/model.md, "Matrix form": Mj q̈ + Mb q̇ + Mc q = Feq.
        solved = np.linalg.solve(m["Mj"], m["Feq"] - m["Mb"] @ qd - m["Mc"] @ q)
        assert np.allclose(solved, qdd, rtol=1e-12, atol=1e-12 * np.abs(qdd).max())
        r = model.residual(t, q, qd, qdd)
        scale = np.abs(m["Mj"] @ qdd).max() + np.abs(m["Feq"]).max()
        assert np.abs(r).max() <= 1e-12 * scale
        j = model.jacobians(t, q, qd, qdd)
        assert set(j) == {"dr_dq", "dr_dqd", "dr_dqdd"}
        assert np.allclose(j["dr_dqdd"], m["Mj"], rtol=1e-12, atol=0)


def test_states_accept_lists(camshaft):
    q = [0.0] * camshaft.dof
    qd = [62.8] * camshaft.dof
    assert np.array_equal(camshaft.acceleration(0.0, q, qd),
                          camshaft.acceleration(0.0, np.zeros(camshaft.dof), np.full(camshaft.dof, 62.8)))


@pytest.mark.parametrize(
    "q,message",
    [
        (np.zeros(3), r"q must have shape \(65,\), got \(3,\)"),
        (np.zeros((65, 1)), r"q must have shape \(65,\), got \(65, 1\)"),
        (np.zeros(65, dtype=np.int64), "q must be a float64 array, got dtype int64"),
        (np.zeros(65, dtype=np.complex128), "q must be a float64 array, got dtype complex128"),
        (np.zeros(65, dtype=object), "q must be a float64 array, got dtype object"),
        ([1.0, "x"], "q must be a 1-D float64 array of shape"),
    ],
)
def test_wrong_shapes_and_dtypes_are_value_errors(camshaft, q, message):
    with pytest.raises(ValueError, match=message):
        camshaft.acceleration(0.0, q, np.zeros(camshaft.dof))


def test_each_argument_is_named(camshaft):
    n = camshaft.dof
    with pytest.raises(ValueError, match=r"qdd must have shape \(65,\)"):
        camshaft.residual(0.0, np.zeros(n), np.zeros(n), np.zeros(n + 1))
    with pytest.raises(ValueError, match="^qd must"):
        camshaft.energy(np.zeros(n), np.zeros(2))


def test_bad_yaml_is_a_value_error_with_line_and_column():
    text = model_path("camshaft16").read_text().replace("params:", "bogus: 1\nparams:", 1)
    with pytest.raises(ValueError, match=r"^\d+:\d+: unknown field `bogus`") as error:
        nbm.Model.from_yaml(text)
    assert "camshaft16" not in str(error.value)
    bad = REPO / "nbm-py" / "tests" / "bad.yaml"
    try:
        bad.write_text(text)
        with pytest.raises(ValueError, match=rf"^{bad}:\d+:\d+: "):
            nbm.Model.load(bad)
    finally:
        bad.unlink()
    with pytest.raises(ValueError, match=r"^2:1: did not find expected node content"):
        nbm.Model.from_yaml("de: [")


def test_contact_override_is_checked():
    with pytest.raises(ValueError, match="not a contact law"):
        nbm.Model.load(model_path("weak_spring"), contact="sticky")
    model = nbm.Model.load(model_path("weak_spring"), contact="unilateral")
    assert model.contact == "unilateral"


@pytest.mark.parametrize(
    "kwargs,message",
    [
        (dict(rpm=-600), "invalid value '-600' for rpm: must be positive and finite"),
        (dict(rpm=600, method="euler"), "invalid value 'euler' for method"),
        (dict(rpm=600, method="rk4"), "needs a step"),
        (dict(rpm=600, rho_inf=0.5), "rho_inf applies to"),
        (dict(rpm=600, method="gen-alpha", rho_inf=2.0), r"rho_inf must lie in \[0, 1\], not 2"),
        (dict(rpm=600, revs=2, steady=True), "exclude each other"),
        (dict(rpm=600, samples_per_rev=0), "samples_per_rev: must be from 1 to 100000"),
        (dict(rpm=600, samples_per_rev=10**9), "samples_per_rev: must be from 1 to 100000"),
        (dict(rpm=600, rtol=0.0), "rtol: must be positive"),
    ],
)
def test_bad_options_are_value_errors(camshaft, kwargs, message):
    with pytest.raises(ValueError, match=message):
        camshaft.simulate(**kwargs)


def test_a_fixed_step_above_the_fastest_modes_limit_is_a_value_error(camshaft):
    with pytest.raises(ValueError, match=r"the fixed step 1e-2 s is above rk4's stability limit .* Hz"):
        camshaft.simulate(600, method="rk4", step=1e-2)
    with pytest.raises(ValueError, match=r"above gen-alpha's resolution limit \(two steps a period\)"):
        camshaft.simulate(600, method="gen-alpha", step=1e3)


def test_a_failing_run_is_a_simulation_error_with_what_it_recorded(camshaft):
    # Forced beyond its stability limit, RK4 diverges.
    with pytest.warns(RuntimeWarning, match="rk4's stability limit"):
        with pytest.raises(nbm.SimulationError, match="the simulation failed: ") as error:
            camshaft.simulate(600, method="rk4", step=1e-2, force=True)
    assert isinstance(error.value, RuntimeError)
    assert error.value.result.finish is None
    assert len(error.value.result.states) >= 1
    assert error.value.result.summary["withheld"].startswith("the run failed")


def test_a_summary_of_one_step_a_revolution_gives_no_verdict():
    model = nbm.Model.load(model_path("weak_spring"))
    with pytest.warns(RuntimeWarning):
        result = model.simulate(1000, method="gen-alpha", step=1e3, force=True)
    summary = result.summary
    assert summary["withheld"].startswith("1.00 integrator steps a revolution, fewer than the 16")
    branch = summary["branches"][0]
    assert branch["contact_loss"] is None
    assert branch["leaves_cam"] is True


def test_result_summary_and_events():
    model = nbm.Model.load(model_path("weak_spring"))
    result = model.simulate(1000, revs=2)
    summary = result.summary
    assert summary["finish"] == {"kind": "completed", "revolutions": 2.0}
    assert summary["withheld"] is None
    branch = summary["branches"][0]
    assert branch["leaves_cam"] is True
    assert branch["contact_loss"]["contact_loss"] is True
    assert branch["min_contact_force"]["value"] < 0
    assert any(e["contact_loss"] for e in result.events)
    assert summary["speed"]["fluctuation"] > 0
    unilateral = nbm.Model.load(model_path("valve_train")).simulate(1500, revs=2)
    assert unilateral.impacts and {"branch", "element", "landing", "peak_force"} <= set(unilateral.impacts[0])


def test_without_pandas_tables_are_dicts_of_arrays(camshaft, monkeypatch):
    import sys

    result = camshaft.simulate(600, revs=0.1)
    monkeypatch.setitem(sys.modules, "pandas", None)
    states = result.states
    assert isinstance(states, dict)
    assert list(states)[:4] == ["rev", "angle_deg", "t_s", "phi0_rad"]
    assert states["t_s"].dtype == np.float64 and states["t_s"].shape == (len(states["angle_deg"]),)


def test_with_params_a_heavier_mass_lowers_the_first_frequency():
    model = nbm.Model.load(model_path("weak_spring"))
    heavier = model.with_params({"branch.main.mass": 3.0 * _first_mass(model)})
    assert heavier.modes()["main_frequency"] < model.modes()["main_frequency"]
    assert "mass" in heavier.text
    with pytest.raises(ValueError, match="^`branch.main.mass.x`: "):
        model.with_params({"branch.main.mass.x": 1.0})
    with pytest.raises(ValueError, match="`branch.main.mass` is -1: a mass or inertia must lie"):
        model.with_params({"branch.main.mass": -1.0})


def _first_mass(model):
    import re

    return float(re.search(r"mass:\s*([0-9.eE+-]+)", model.text.split("main:", 1)[1]).group(1))


def test_equations_as_the_tool_prints_them(nbm_bin, camshaft):
    from conftest import run_cli

    for format in ["text", "latex", "mathematica"]:
        expected = run_cli(nbm_bin, "equations", str(model_path("camshaft16")), "--format", format)
        assert camshaft.equations(format) == expected
    with pytest.raises(ValueError, match="format"):
        camshaft.equations("html")


def test_a_run_lets_other_threads_go_on(camshaft):
    # A run that held the GIL would stop every other Python thread until it returned: the main
    # thread would not tick once while the run is inside nbm.
    inside = threading.Event()

    def run():
        inside.set()
        camshaft.simulate(600, revs=6)

    thread = threading.Thread(target=run)
    thread.start()
    inside.wait()
    ticks = 0
    while thread.is_alive():
        ticks += 1
        time.sleep(0.001)
    thread.join()
    assert ticks >= 20, ticks


@pytest.mark.parametrize("call", [lambda m: m.simulate(600, revs=200), lambda m: m.stability(600)],
                         ids=["simulate", "stability"])
def test_ctrl_c_interrupts_a_run(camshaft, call):
    previous = signal.signal(signal.SIGALRM, lambda *_: (_ for _ in ()).throw(KeyboardInterrupt))
    try:
        signal.setitimer(signal.ITIMER_REAL, 0.2)
        start = time.perf_counter()
        with pytest.raises(KeyboardInterrupt):
            call(camshaft)
        assert time.perf_counter() - start < 2.0
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)


def test_docstrings_and_version():
    assert nbm.__version__ == "0.1.0"
    for item in [nbm.Model, nbm.Result, nbm.SimulationError, nbm.Model.simulate, nbm.Model.modes,
                 nbm.Model.stability, nbm.Model.acceleration, nbm.Model.with_params]:
        assert item.__doc__ and len(item.__doc__) > 40, item
    assert "rpm" in nbm.Model.simulate.__text_signature__
    assert "samples_per_rev" in nbm.Model.simulate.__doc__


def test_an_unreadable_file_is_an_os_error():
    with pytest.raises(OSError, match="cannot read .*missing.yaml"):
        nbm.Model.load(model_path("missing"))


def test_the_stubs_match_the_module():
    pytest.importorskip("mypy")
    import subprocess
    import sys

    done = subprocess.run([sys.executable, "-m", "mypy.stubtest", "nbm"], capture_output=True,
                          text=True, check=False)
    assert done.returncode == 0, done.stdout + done.stderr


def test_a_model_pickles_as_its_descriptor():
    import pickle

    model = nbm.Model.load(model_path("weak_spring"), contact="unilateral")
    copy = pickle.loads(pickle.dumps(model))
    assert copy.text == model.text and copy.contact == "unilateral"
    q, qd = np.zeros(model.dof), np.full(model.dof, 60.0)
    assert np.array_equal(copy.acceleration(0.0, q, qd), model.acceleration(0.0, q, qd))


def test_the_jit_and_the_interpreter_give_the_same_model(camshaft):
    interpreted = nbm.Model.load(model_path("camshaft16"), jit=False)
    assert camshaft.jit and not interpreted.jit
    rng = np.random.default_rng(12)
    for _ in range(10):
        q = rng.uniform(-1e-4, 1e-4, camshaft.dof)
        q[:17] = rng.uniform(0, 2 * np.pi)
        qd = np.full(camshaft.dof, 60.0) + rng.uniform(-1, 1, camshaft.dof)
        qdd = rng.uniform(-100, 100, camshaft.dof)
        a, b = camshaft.acceleration(0.1, q, qd), interpreted.acceleration(0.1, q, qd)
        assert np.max(np.abs(a - b)) <= 1e-12 * np.max(np.abs(b))
        r, s = camshaft.residual(0.1, q, qd, qdd), interpreted.residual(0.1, q, qd, qdd)
        assert np.max(np.abs(r - s)) <= 1e-12 * np.max(np.abs(s))
        j, k = camshaft.jacobians(0.1, q, qd, qdd), interpreted.jacobians(0.1, q, qd, qdd)
        for name in j:
            assert np.max(np.abs(j[name] - k[name])) <= 1e-12 * np.max(np.abs(k[name]))
        assert camshaft.energy(q, qd) == pytest.approx(interpreted.energy(q, qd), rel=1e-12)
    # The choice survives the models made from this one.
    assert not interpreted.with_params({"branch.main.mass": 0.35}).jit
    import pickle

    assert not pickle.loads(pickle.dumps(interpreted)).jit
