"""runup.png: the shoreline's excursion up the beach against time (summary.json "runup", from
``analysis.runup``), the run-up of each wave marked, Hunt's R = xi0 H0 drawn beside it."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..rundir import load_summary
from .style import save_figure


def plot_runup(run_dir) -> Path | None:
    """Write runup.png into an analysed beach run's directory; None if it has no run-up."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    r = summary.get("runup")
    if not r or not r.get("t"):
        return None
    t, R = np.asarray(r["t"], float), np.asarray(r["R_series"], float)
    fig = Figure(figsize=(9, 3.6), layout="constrained")
    ax = fig.subplots()
    if r.get("R_rest_window"):
        ax.axvspan(*r["R_rest_window"], color="0.92", label="still water's shoreline measured")
    ax.plot(t, 100 * R, color="tab:blue", lw=1.2, label="shoreline height above SWL")
    waves = r.get("per_wave") or []
    for dev, style in ((True, dict(color="tab:red", label="run-up of a developed wave")),
                       (False, dict(color="0.6", label="run-up of an early wave"))):
        pts = [w for w in waves if w["developed"] == dev]
        if pts:
            ax.plot([w["t"] for w in pts], [100 * w["R"] for w in pts], "o", ms=5, **style)
    ax.axhline(100 * r["R_hunt"], color="k", ls="--", lw=1.0,
               label=f"Hunt (1959): R = xi0 H0 = {100 * r['R_hunt']:.1f} cm")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("R [cm]")
    title = f"{summary.get('case', '')}: run-up"
    if r.get("R") is not None:
        title += (f"  R = {100 * r['R']:.1f} cm at t = {r['t_R']:.2f} s "
                  f"({r['R_over_R_hunt']:.2f} x Hunt)")
    ax.set_title(title, fontsize=10, loc="left")
    ax.legend(fontsize=8, loc="upper left")
    return save_figure(fig, run_dir / "runup.png", 110)
