"""The study case from Python, step by step as in a notebook: the 16-BM's modes, one steady run
at 600 rpm with the perturbation of every follower over the revolution, and a resonance curve
over speed. Figures are drawn with matplotlib when it is installed (into out/python/).

    python nbm-py/examples/study.py
"""

from pathlib import Path

import numpy as np

import nbm

REPO = Path(__file__).resolve().parents[2]
OUT = REPO / "out" / "python"

# %% The model and its lowest natural frequencies at rest.
model = nbm.Model.load(str(REPO / "examples" / "models" / "camshaft16.yaml"))
print(f"{model.dof} coordinates: {', '.join(model.coordinates[:5])}, ...")
modes = model.modes()
print("lowest frequencies (Hz):", np.round(modes["frequency_hz"][:5], 2))

# %% One run from the rigid rotation at 600 rpm to the steady state.
run = model.simulate(600.0, steady=True)
summary = run.summary
finish = summary["finish"]
print(f"{finish['kind']} after {finish['revolutions']} revolutions; "
      f"speed fluctuation {summary['speed']['fluctuation']:.3e}")
perturbations = run.perturbations
followers = [b for b in summary["branches"] if b["peak_follower"] is not None]
worst = max(followers, key=lambda b: abs(b["peak_follower"]["normalized"] or 0.0))
peak = worst["peak_follower"]
print(f"largest follower perturbation: branch {worst['branch']}, {peak['coordinate']}, "
      f"{abs(peak['normalized']):.3%} of the lift at {peak['angle_deg']:.0f}°")
weakest = min(followers, key=lambda b: b["min_contact_force"]["value"])
print(f"smallest contact force: {weakest['min_contact_force']['value']:.1f} N on branch "
      f"{weakest['branch']}")

# %% A resonance curve: the largest peak and the smallest contact force against speed.
speeds = list(np.arange(300.0, 1201.0, 50.0))
curve = nbm.sweep(model, speeds, revs=5)
print(curve[["rpm", "largest_peak", "min_contact", "lost_contact"]].to_string(index=False))

# %% Figures, if matplotlib is there.
try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no figures")
else:
    OUT.mkdir(parents=True, exist_ok=True)
    fig, ax = plt.subplots(figsize=(8, 4))
    last = perturbations[perturbations["rev"] == perturbations["rev"].max()]
    for name in [c for c in perturbations.columns if c.startswith("d_y")][:4]:
        ax.plot(last["angle_deg"], last[name] * 1e6, label=name)
    ax.set(xlabel="cam angle over the last revolution (°)", ylabel="perturbation (µm)")
    ax.legend()
    fig.savefig(OUT / "perturbations.png", dpi=150, bbox_inches="tight")
    fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(8, 6))
    top.plot(curve["rpm"], curve["largest_peak"], marker="o")
    top.set(ylabel="largest peak (of the lift)")
    bottom.plot(curve["rpm"], curve["min_contact"], marker="o")
    bottom.axhline(0.0, color="grey", lw=0.8)
    bottom.set(xlabel="speed (rpm)", ylabel="min contact force (N)")
    fig.savefig(OUT / "resonance.png", dpi=150, bbox_inches="tight")
    print(f"figures in {OUT}")
