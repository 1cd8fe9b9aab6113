"""stokes.png, the paper's Fig. 4: each gauge's record over its analysis window against
2nd-order Stokes theory, then the spatial profile at one snapshot, with the velocity field's
numbers under it. Reads the run directory's ``summary.json`` (``stokes`` from
``analysis.stokes``, ``velocity_field``), ``gauges.csv`` and that snapshot."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..analysis.stokes import profile_curve
from ..rundir import load_summary, read_gauges
from ..waves.theory import piston_evanescent_eta, stokes2_eta
from .style import save_figure


def _fmt(v, scale, spec):
    """v * scale formatted with spec, or "n/a" for None."""
    return "n/a" if v is None else format(v * scale, spec)


def _gauge_panel(ax, g, res, t, eta, T, d, H):
    window = res.get("t_window") if "n_waves" in res else None
    if window is None:
        ax.plot(t, eta, color="0.5", lw=0.8, label="SPH (whole record)")
        ax.set_title(f"{g['name']}  x = {g['x']:.2f} m: {res['note']}", fontsize=9)
        return
    t0, t1 = window
    sel = (t >= t0 - 1e-6 * T) & (t <= t1 + 1e-6 * T) & np.isfinite(eta)
    tw, ew = t[sel], eta[sel]
    ts = np.linspace(tw[0], tw[-1], 40 * int(round((tw[-1] - tw[0]) / T)) + 1)
    ax.plot(tw, ew, color="tab:blue", lw=1.2, label="SPH")
    ax.plot(ts, stokes2_eta(g["x"], ts, H, T, d), color="k", ls="--", lw=1.0,
            label="Stokes II")
    near = ""
    if "a1_near_field" in res:
        ax.plot(ts, stokes2_eta(g["x"], ts, H, T, d) + piston_evanescent_eta(g["x"], ts, H, T, d),
                color="tab:red", ls=":", lw=1.0, label="with the paddle's evanescent modes")
        near = f",  a1 / near-field theory = {res['a1'] / res['a1_near_field']:.3f}"
    ax.set_title(f"{g['name']}  x = {g['x']:.2f} m:  H/H_th = "
                 f"{_fmt(res['ratio'], 1, '.3f')},  phase lag = "
                 f"{res['phase_lag_rad']:+.3f} rad,  T = "
                 f"{_fmt(res['T_measured'], 1, '.3f')} s{near}", fontsize=9)


def _profile_panel(ax, run_dir, summary, prof, T, d, H):
    if "file" not in prof:
        ax.set_title(f"profile: {prof['note']}", fontsize=9)
        return
    t, xs, eta, _ = profile_curve(run_dir, summary, prof["file"])
    ax.plot(xs, eta, color="tab:blue", lw=1.2, label="SPH")
    if "x_window" in prof:
        xa, xb = prof["x_window"]
        xt = np.linspace(xa, xb, 400)
        ax.plot(xt, stokes2_eta(xt, prof["t"], H, T, d), color="k", ls="--", lw=1.0,
                label="Stokes II (developed waves)")
        ax.axvspan(xa, xb, color="0.93", zorder=0)
        ax.set_title(f"profile at t = {prof['t']:.2f} s:  rms error = "
                     f"{_fmt(prof['rms_error'], 1000, '.1f')} mm,  "
                     f"H/H_th = {_fmt(prof['H_ratio'], 1, '.3f')}", fontsize=9)
    else:
        ax.set_title(f"profile at t = {prof['t']:.2f} s: {prof['note']}", fontsize=9)
    for g in summary.get("gauges", []):
        ax.axvline(g["x"], color="tab:red", lw=0.6, ls=":")
    ax.legend(loc="upper right", fontsize=8)


def plot_stokes(run_dir) -> Path:
    """Write stokes.png into an analysed wave run's directory; returns its path."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    stokes, wave = summary["stokes"], summary["wave"]
    T, d, H = float(wave["T"]), float(wave["d"]), float(wave["H"])
    t, names, eta = read_gauges(run_dir / "gauges.csv")
    column = {name: i for i, name in enumerate(names)}
    gauges = summary.get("gauges", [])
    n = len(gauges) + 1
    fig = Figure(figsize=(10, 2.3 * n), layout="constrained")
    axes = fig.subplots(n, 1, squeeze=False)[:, 0]
    lim = 0.75 * H + 0.01
    for ax, g in zip(axes, gauges):
        if g["name"] in column:
            _gauge_panel(ax, g, stokes[g["name"]], t, eta[:, column[g["name"]]], T, d, H)
            ax.legend(loc="upper right", fontsize=8)
        ax.set_ylim(-lim, lim)
        ax.set_xlabel("t [s]")
        ax.set_ylabel("eta [m]")
        ax.axhline(0.0, color="0.8", lw=0.5)
    ax = axes[-1]
    _profile_panel(ax, run_dir, summary, stokes["profile"], T, d, H)
    ax.set_ylim(-lim, lim)
    ax.set_xlabel("x [m] (from the paddle at rest; dotted: gauges)")
    ax.set_ylabel("eta [m]")
    fig.suptitle(f"{summary.get('case', '')}: H = {H} m, T = {T} s, d = {d} m vs 2nd-order Stokes",
                 fontsize=10)
    velocity = [f"{key}: U/U_th = {w['amplitude_ratio']:.3f}, noise {100 * w['noise']:.1f} %"
                for key, w in (summary.get("velocity_field") or {}).items() if "noise" in w]
    if velocity:
        ax.text(0.0, -0.32, "velocity field below the troughs (linear-wave fit): "
                + ";  ".join(velocity), transform=ax.transAxes, fontsize=8, va="top")
    return save_figure(fig, run_dir / "stokes.png", 110)
