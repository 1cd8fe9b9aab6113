"""The paper's surf-zone figures of one run: successive free-surface profiles through
breaking (Figs. 5-7) and the velocity vectors of the advancing breaker (Fig. 8), at times
picked from the breaker analysis in summary.json."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.colors import Normalize
from matplotlib.figure import Figure

from ..analysis.surface import free_surface
from ..rundir import RunDir, load_snapshot, load_summary, nearest_snapshot
from ..sph.kinds import Kind
from .frames import plot_window
from .style import CMAP, draw_walls, frame_title, nice_ceil, paddle_shift, save_figure


def plot_profiles(run_dir, times, path, *, x_range=None) -> dict:
    """Free-surface profiles eta(x) at the snapshots nearest to ``times``, one stacked panel
    per time (top = earliest), with the bed/beach drawn; eta is relative to still water if
    ``still_water_level`` is set, else the surface height y. Returns ``{"path", "times",
    "indices", "x", "eta"}``."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    entries = RunDir(run_dir).snapshot_entries(summary)
    times = list(np.atleast_1d(np.asarray(times, float)))
    if not times:
        raise ValueError("no times to plot")
    chosen = [nearest_snapshot(entries, t) for t in times]
    dx = float(summary["dx"])
    h = float(summary.get("h", 1.3 * dx))
    swl = summary.get("still_water_level")
    ref = 0.0 if swl is None else float(swl)
    fluid = []
    for e in chosen:
        s = load_snapshot(e["path"])
        k = s.get("kind")
        p = s["pos"] if k is None else s["pos"][k == Kind.FLUID]
        fluid.append(p[np.all(np.isfinite(p), axis=1)])
    if x_range is None:
        allx = np.concatenate([p[:, 0] for p in fluid])
        x_range = (float(allx.min()), float(allx.max())) if allx.size else \
            (summary["domain"]["x_min"], summary["domain"]["x_max"])
    xa, xb = (float(v) for v in x_range)
    xs = np.arange(xa, xb + 0.5 * dx, dx)
    etas = [free_surface(p, dx, xs, h=h) - ref for p in fluid]
    finite = np.concatenate([e[np.isfinite(e)] for e in etas])
    if finite.size:
        e_lo, e_hi = float(finite.min()), float(finite.max())
    else:
        e_lo, e_hi = -dx, dx
    e_lo, e_hi = min(e_lo, 0.0), max(e_hi, 0.0)
    span = max(e_hi - e_lo, 4 * dx)
    ylim = (e_lo - 0.6 * span, e_hi + 0.35 * span)

    n = len(chosen)
    fig = Figure(figsize=(10.0, 0.9 + 1.45 * n), dpi=120)
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    fig.subplots_adjust(left=0.08, right=0.98, top=1 - 0.45 / (0.9 + 1.45 * n),
                        bottom=0.5 / (0.9 + 1.45 * n), hspace=0.08)
    ylabel = "η [m]" if swl is not None else "y [m]"
    for ax, e, eta in zip(axes, chosen, etas):
        draw_walls(ax, summary, thickness=10 * (ylim[1] - ylim[0] + (xb - xa)),
                    y_offset=ref)
        if swl is not None:
            ax.axhline(0.0, color="0.3", lw=0.7, ls=(0, (5, 3)))
        ax.plot(xs, eta, color="C0", lw=1.3)
        ax.set_xlim(xa, xb)
        ax.set_ylim(*ylim)
        ax.set_ylabel(ylabel, fontsize=9)
        ax.tick_params(labelsize=8)
        ax.text(0.01, 0.93, frame_title(e["t"]), transform=ax.transAxes, fontsize=9,
                va="top", ha="left",
                bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.8))
    axes[-1].set_xlabel("x [m]", fontsize=9)
    axes[0].set_title(f"{summary.get('case', '')}: free-surface profiles", fontsize=10,
                      loc="left")
    save_figure(fig, path, 120)
    return {"path": Path(path), "times": [e["t"] for e in chosen],
            "indices": [e["index"] for e in chosen], "x": xs, "eta": etas}


# ---------------------------------------------------------------------------------- vectors
def plot_velocity_vectors(run_dir, t: float, path, *, zoom=None, stride: int = 1) -> dict:
    """Velocity vectors of the fluid particles in ``zoom`` at the snapshot nearest to ``t``
    (every ``stride``-th particle), coloured by |u|, with the fastest particle in the window
    circled and annotated. Returns ``{"path", "t", "index", "max_speed", "max_pos"}``."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    e = nearest_snapshot(RunDir(run_dir).snapshot_entries(summary), float(t))
    snap = load_snapshot(e["path"])
    x0, x1, y0, y1 = plot_window(summary, zoom)
    dx = float(summary["dx"])
    pos, vel = np.asarray(snap["pos"], float), np.asarray(snap["vel"], float)
    kind = snap.get("kind")
    kind = np.zeros(len(pos), int) if kind is None else np.asarray(kind)
    inside = ((pos[:, 0] >= x0) & (pos[:, 0] <= x1) & (pos[:, 1] >= y0) & (pos[:, 1] <= y1)
              & np.all(np.isfinite(pos), axis=1) & np.all(np.isfinite(vel), axis=1))
    fl = np.nonzero(inside & (kind == Kind.FLUID))[0]
    speed = np.hypot(vel[:, 0], vel[:, 1])

    wx, wy = x1 - x0, y1 - y0
    left_in, ax_w, cb_gap, cb_w, right_in = 0.8, 8.2, 0.12, 0.14, 0.6
    w_in = left_in + ax_w + cb_gap + cb_w + right_in
    ax_h = min(max(ax_w * wy / wx, 0.8), 9.0)
    bot_in, top_in = 0.55, 0.5
    h_in = bot_in + ax_h + top_in
    fig = Figure(figsize=(w_in, h_in), dpi=120)
    ax = fig.add_axes([left_in / w_in, bot_in / h_in, ax_w / w_in, ax_h / h_in])
    cax = fig.add_axes([(left_in + ax_w + cb_gap) / w_in, bot_in / h_in, cb_w / w_in,
                        ax_h / h_in])
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="datalim", anchor="C")
    draw_walls(ax, summary, thickness=max(2 * float(summary.get("h", 1.3 * dx)), wx / 200))
    draw_walls(ax, summary, thickness=max(2 * float(summary.get("h", 1.3 * dx)), wx / 200),
                shift=paddle_shift(snap, summary), moving=True, face="0.6")
    swl = summary.get("still_water_level")
    if swl is not None:
        ax.axhline(float(swl), color="0.3", lw=0.7, ls=(0, (5, 3)))
    # faint particles for context
    ax.scatter(pos[fl, 0], pos[fl, 1], s=1.0, c="0.85", linewidths=0, rasterized=True,
               zorder=1.2)
    result = {"path": Path(path), "t": e["t"], "index": e["index"], "max_speed": 0.0,
              "max_pos": None}
    if fl.size:
        umax = float(speed[fl].max())
        imax = fl[np.argmax(speed[fl])]
        scale_top = nice_ceil(umax)
        sub = fl[:: max(1, int(stride))]
        length = max(3.0 * dx * math.sqrt(max(1, int(stride))), 0.02 * wx)  # m for scale_top
        q = ax.quiver(pos[sub, 0], pos[sub, 1], vel[sub, 0], vel[sub, 1], speed[sub],
                      cmap=CMAP, norm=Normalize(0.0, scale_top), angles="xy",
                      scale_units="xy", scale=scale_top / length, width=0.0018,
                      headwidth=3.5, headlength=4, zorder=3)
        cb = fig.colorbar(q, cax=cax, orientation="vertical")
        cb.set_label("|u| [m/s]", fontsize=9)
        ax.quiverkey(q, 0.5, 1.035, scale_top / 2, f"{scale_top / 2:g} m/s", labelpos="E",
                     coordinates="axes", fontproperties={"size": 8})
        mx, my = pos[imax]
        ax.plot([mx], [my], "o", mfc="none", mec="k", ms=11, mew=1.5, zorder=5)
        dxo = -40 if mx > x0 + 0.6 * wx else 40
        dyo = -30 if my > y0 + 0.6 * wy else 30
        ax.annotate(f"max |u| = {umax:.3g} m/s\nat ({mx:.3f}, {my:.3f}) m", xy=(mx, my),
                    xytext=(dxo, dyo), textcoords="offset points", fontsize=8,
                    ha="right" if dxo < 0 else "left", va="center", zorder=6,
                    bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="0.3", alpha=0.9),
                    arrowprops=dict(arrowstyle="->", color="k", lw=1.0))
        result.update(max_speed=umax, max_pos=(float(mx), float(my)))
    else:
        cax.set_visible(False)
    ax.set_xlabel("x [m]", fontsize=9)
    ax.set_ylabel("y [m]", fontsize=9)
    ax.tick_params(labelsize=8)
    ax.set_title(frame_title(e["t"]), loc="right", fontsize=10)
    ax.set_title(f"{summary.get('case', '')}: velocity vectors", loc="left", fontsize=10)
    save_figure(fig, path, 120)
    return result


def break_point(summary: dict) -> dict | None:
    """The break point the figures show: the one the breaker analysis names (``figures_use``),
    else the maximum-height point; None if the analysis found neither."""
    breaker = summary.get("breaker") or {}
    for b in (breaker.get(breaker.get("figures_use", ""), {}), breaker.get("max_height", {})):
        if b.get("x_b") is not None:
            return b
    return None


def breaker_figures(run_dir) -> list[Path]:
    """profiles.png (Figs. 5-7: profiles from T/2 before to T/2 after breaking) and
    vectors.png (Fig. 8: the breaker T/8 after it breaks) of an analysed beach run, at the
    break point that summary.json's breaker analysis gives; none if it found no break."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    b = break_point(summary)
    if b is None:
        return []
    T, d = summary["wave"]["T"], summary["wave"]["d"]
    beach = summary["beach"]
    shore = beach["toe"] + d / beach["slope"]
    times = b["t_b"] + T * np.array([-0.5, -0.25, 0.0, 0.125, 0.25, 0.375, 0.5])
    plot_profiles(run_dir, times.tolist(), run_dir / "profiles.png",
                  x_range=(beach["toe"] - 0.5, shore + 0.3))
    plot_velocity_vectors(run_dir, b["t_b"] + T / 8, run_dir / "vectors.png",
                          zoom=(b["x_b"] - 0.4, b["x_b"] + 0.5, d - 0.25, d + 0.2))
    return [run_dir / "profiles.png", run_dir / "vectors.png"]


def surf_zone_frames(run_dir, fps: float = 20, workers: int | None = None) -> dict | None:
    """Frames and a GIF zoomed on the surf zone (``surf/NNNNN.png``, ``surf.gif``): from one
    local wavelength seaward of the break point to beyond the run-up limit, from 1.5 T before
    breaking to the end, on one fixed |u| scale, and ``surf_strip.png``, the frames of the
    breaker's moments stacked (``strip_times``); None if the analysis found no break point."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    breaker, b = summary.get("breaker") or {}, break_point(summary)
    if b is None:
        return None
    from ..waves.theory import wavelength
    from .frames import render_run

    wave, swl = summary["wave"], float(summary["still_water_level"])
    H0, T = float(wave.get("H0") or wave["H"]), float(wave["T"])
    x0 = b["x_b"] - wavelength(T, max(float(b["h_b"]), 0.5 * H0))
    runup = summary.get("runup") or {}
    x1 = max(runup.get("x") or 0.0, b["x_b"]) + 0.5 * H0 / float(summary["beach"]["slope"])
    zoom = (x0, x1, swl - 2.5 * H0, swl + 2.5 * H0)
    info = render_run(run_dir, zoom=zoom, fps=fps, t_range=(b["t_b"] - 1.5 * T, np.inf),
                      name="surf", workers=workers)
    info["strip"] = breaker_strip(info, strip_times(breaker, b["t_b"], T),
                                  run_dir / "surf_strip.png")
    return info


def strip_times(breaker: dict, t_b: float, T: float) -> list[float]:
    """The moments of a breaker that the strip shows: the steep face, the overturn, the
    jet's touchdown, the splash-up and the second jet, as far as the analysis found them
    (summary.json breaker.evidence); else from T/4 before to 3T/8 after breaking."""
    ev = breaker.get("evidence") or {}
    events = [(ev.get("steep_face") or {}).get("t"), t_b, ev.get("t_touchdown"),
              (ev.get("splash_up") or {}).get("t"), (ev.get("second_jet") or {}).get("t")]
    events = sorted({round(float(t), 6) for t in events if t is not None and t >= t_b - T})
    if len(events) >= 3:
        return events
    return [t_b + f * T for f in (-0.25, 0.0, 0.125, 0.25, 0.375)]


def breaker_strip(frames: dict, times, path) -> Path:
    """The rendered frames (``render_run``'s result) nearest to ``times``, stacked top to
    bottom into one picture: a breaker's history at a glance."""
    from PIL import Image

    t = np.asarray(frames["times"], float)
    picked = sorted({int(np.argmin(np.abs(t - ti))) for ti in times})
    images = [np.asarray(Image.open(frames["frames"][i]).convert("RGB")) for i in picked]
    Image.fromarray(np.vstack(images)).save(path, format="PNG")
    return Path(path)
