"""reflection.png: the reflection gauges' records over the analysis window, and at the first
of them the separated incident and reflected first-harmonic waves with their sum. Reads the
run directory's ``summary.json`` (``reflection``, from ``analysis.reflection``) and
``gauges.csv``."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..rundir import load_summary, read_gauges
from ..waves.theory import angular_frequency
from .style import save_figure


def _mm(v) -> str:
    return "n/a" if v is None else f"{1000 * v:.1f} mm"


def _title(summary: dict, ref: dict) -> str:
    kr = "n/a" if ref.get("Kr") is None else f"{ref['Kr']:.3f}"
    text = (f"{summary.get('case', '')}: H_I = {_mm(ref.get('H_incident'))}, "
            f"H_R = {_mm(ref.get('H_reflected'))}, Kr = {kr}")
    if ref.get("Kr_battjes") is not None:
        text += f"  (Battjes 1974: Kr = {ref['Kr_battjes']:.3f}, xi0 = {ref['xi0']:.3f})"
    return text + f"\n{ref.get('method', '')}"


def plot_reflection(run_dir) -> Path | None:
    """Write reflection.png into a run directory with a reflection analysis; returns its
    path, or None when summary.json has no separated waves (no block, or only a note)."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    ref = summary.get("reflection")
    if not isinstance(ref, dict) or not ref.get("harmonics"):
        return None
    first = ref["harmonics"][0]
    if first.get("a_I") is None:
        return None
    T = float(summary["wave"]["T"])
    sigma = angular_frequency(T)
    t0, t1 = ref["window"]
    t, names, eta = read_gauges(run_dir / "gauges.csv")
    column = {name: i for i, name in enumerate(names)}
    sel = (t >= t0 - 1e-6 * T) & (t <= t1 + 1e-6 * T)
    tw = t[sel]

    fig = Figure(figsize=(10, 6), layout="constrained")
    top, bottom = fig.subplots(2, 1, sharex=True)
    for name, x in zip(ref["gauges"], ref["x"]):
        if name in column:
            top.plot(tw, eta[sel, column[name]], lw=1.0, label=f"{name} (x = {x:.2f} m)")
    top.set_title(f"gauge records, window {t0:.2f}-{t1:.2f} s ({ref.get('n_periods')} "
                  f"periods)", fontsize=9)
    top.set_ylabel("eta [m]")
    top.legend(loc="upper right", fontsize=8, ncols=4)

    name = ref["gauges"][0]
    ts = np.linspace(tw[0], tw[-1], 40 * max(1, int(round((tw[-1] - tw[0]) / T))) + 1)
    inc = first["a_I"] * np.cos(sigma * ts - first["phase_I"])
    refl = first["a_R"] * np.cos(sigma * ts - first["phase_R"])
    if name in column:
        e = eta[sel, column[name]]
        bottom.plot(tw, e - np.nanmean(e), color="0.6", lw=1.0, label=f"{name} (less its mean)")
    bottom.plot(ts, inc, color="tab:blue", lw=1.2, label="incident, 1st harmonic")
    bottom.plot(ts, refl, color="tab:red", lw=1.2, label="reflected, 1st harmonic")
    bottom.plot(ts, inc + refl, color="k", ls="--", lw=1.0, label="incident + reflected")
    bottom.set_title(f"separated first-harmonic waves at {name} (x = {ref['x'][0]:.2f} m)",
                     fontsize=9)
    bottom.set_xlabel("t [s]")
    bottom.set_ylabel("eta [m]")
    bottom.legend(loc="upper right", fontsize=8, ncols=4)
    top_eta = [eta[sel, column[n]] for n in ref["gauges"] if n in column]
    big = float(np.nanmax(np.abs(top_eta))) if top_eta and np.isfinite(top_eta).any() else 0.0
    big = max(big, first["a_I"] + first["a_R"], 1e-6)
    for ax in (top, bottom):
        ax.axhline(0.0, color="0.8", lw=0.5)
        ax.set_ylim(-1.15 * big, 1.75 * big)       # room for the legend above the waves
    fig.suptitle(_title(summary, ref), fontsize=10)
    return save_figure(fig, run_dir / "reflection.png", 110)
