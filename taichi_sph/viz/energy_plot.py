"""energy.png: the waves' energy height along the flume, one line per whole period (later
periods darker), with the height its energy flux carries, and the paddle's work against the
waves' energy in the flume. Reads summary.json's ``wave_energy`` (``analysis.wave_energy``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.figure import Figure

from ..rundir import load_summary
from .style import save_figure


def _heights(values) -> np.ndarray:
    """A period's heights per bin, NaN where the bin had none."""
    return np.array([np.nan if v is None else v for v in values], float)


def plot_energy(run_dir) -> Path:
    run_dir = Path(run_dir)
    block = load_summary(run_dir)["wave_energy"]
    fig = Figure(figsize=(12, 4))
    ax_h, ax_w = fig.subplots(1, 2, gridspec_kw={"width_ratios": [2, 1]})
    x = np.array(block["bin_centres"])
    periods = block["periods"]
    colours = colormaps["viridis"](np.linspace(0.9, 0.1, max(len(periods), 1)))
    for p, c in zip(periods, colours):
        ax_h.plot(x, _heights(p["H_E"]), marker="o", ms=3, color=c, lw=1,
                  label=f"{p['t'][0]:.1f}-{p['t'][1]:.1f} s")
        if "H_F" in p:  # runs analysed before 2026-12-22 have no flux heights
            ax_h.plot(x, _heights(p["H_F"]), color=c, lw=0.8, ls="--")
    ax_h.axhline(1.0, color="k", lw=0.8, ls="--")
    ax_h.plot(x, block["H_E_linear"], color="k", lw=1.2, ls=":",
              label="linear wavemaker theory (evanescent modes included)")
    ax_h.axhspan(0.95, 1.05, color="0.92", zorder=0)
    decays = [f"{name} {100 * block[key]:.1f} %/m"
              for name, key in (("energy", "decay_per_m"), ("flux", "flux_decay_per_m"))
              if block.get(key) is not None]
    ax_h.set_title("energy height sqrt(8 E / rho g) / H (dots), flux height sqrt(8 F / rho g c_g)"
                   " / H (dashed), per period"
                   + (f"\ndecay from 1 m: {', '.join(decays)}" if decays else ""), fontsize=9)
    ax_h.set_xlabel("x [m] (bin centres)")
    ax_h.set_ylabel("H_E / H")
    ax_h.grid(alpha=0.3)
    if periods:
        ax_h.legend(fontsize=6, ncol=2)
    b = block["budget"]
    ax_w.plot(b["t"], b["paddle_work"], color="k", label="paddle's work")
    ax_w.plot(b["t"], b["wave_energy"], color="tab:blue", label="waves' energy in the flume")
    ax_w.axvline(b["valid_until"], color="0.5", lw=0.8, ls=":",
                 label="first waves reach the damping zone")
    stretch = block.get("stretch") or {}
    if stretch.get("t"):  # runs analysed before 2026-12-22 have no stretch budget
        span = "{:.2f}-{:.2f} m".format(*stretch["x"])
        ax_w.plot(stretch["t"], stretch["net_inflow"], color="k", ls="--",
                  label=f"flux in less flux out, {span}")
        ax_w.plot(stretch["t"], stretch["gained"], color="tab:blue", ls="--",
                  label=f"energy gained, {span}")
    ax_w.set_xlabel("t [s]")
    ax_w.set_ylabel("J per metre of width")
    ax_w.grid(alpha=0.3)
    ax_w.legend(fontsize=7)
    fig.tight_layout()
    path = run_dir / "energy.png"
    save_figure(fig, path, dpi=110)
    return path
