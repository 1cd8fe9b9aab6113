"""The surf zone seen from a run directory: the bed and beach, the shoreline, and the
free-surface profiles eta(x, t) of every snapshot with their overturning regions (plain numpy).

* eta(x, t) = free_surface(...) - still_water_level (``surface.free_surface``: the top of the
  water connected to the bed, where the kernel fluid fraction phi = sum_j dx^2 W falls below
  1/2) on a grid of spacing dx from the toe - 1 wavelength (clipped at the paddle's travel +
  2h) to the still-water shoreline.
* h(x) = still_water_level - bed(x), bed(x) linear between the points of the bed-and-beach
  polyline in ``walls``.

Search window: overturns are looked for over x from the start of the eta grid (toe - L) to
the still-water shoreline + H_ref/m (run-up; H_ref = max(H0, H, 4 dx)) and over y from
swl - 1.5 H_ref - 2h to swl + 2.5 H_ref + 4h. (Waves on a 1/10 slope break about 3 m, i.e.
three wavelengths, shoreward of the toe, so the window is not cut at toe + L.) An overturn
counts for ``incipient`` only if a crest above still water lies within half a local
wavelength seaward of it; the first one in the developed train is taken (the ramp's first,
smaller waves break further shoreward), or the first of all if none is in it.

Sub-bed fill: free_surface scans up from the lowest particle, and over a sloping bed
that particle lies seaward and below the local bed, where phi < 1/2, so the column reads dry
(NaN). The analysis therefore gives free_surface the particles above y_cut = swl - 1.5 H_ref
- 4h (well below any trough; this also makes it ~2x cheaper in deep water) plus a fixed
lattice of dummy particles under max(bed(x), y_cut) (top row dx/2 under it, 4h deep); a column
whose surface is then less than dx/2 above the bed is dry (NaN).

The developed wave train at x starts at t_dev(x) = (ramp_periods + 1) T + integral_0^x dx'/c_g,
with c_g the linear group velocity at the local depth (constant depth d seaward of the grid,
depth floored at dx near the shoreline): the end of the paddle's ramp travels at c_g, plus
one period for the front's transient. The window ends at the last snapshot and must hold at
least one period (else H(x) is NaN). ``t_window=(t0, t1)`` overrides it with fixed times.
"""

from __future__ import annotations

import math
from functools import partial

import numpy as np

from ..rundir import RunDir, load_snapshot, load_summary
from ..sph.kinds import Kind
from ..waves.theory import group_velocity, wavelength
from ..workers import map_blocks
from .overturning import detect_overturning
from .surface import free_surface


def bed_profile(summary):
    """(x, y) of the bed polyline, x increasing: the wall that carries the beach.

    The non-moving wall with a segment of the beach slope (or, failing that, a vertex at the
    toe; with no beach, a horizontal segment); vertical and backward steps are dropped so
    the profile is a function bed(x) = np.interp(x, *bed_profile(summary)). Falls back to a
    flat bed y = 0 (docs: the bed at the paddle is y = 0) across the domain.
    """
    beach = summary.get("beach") or None
    best, best_score = None, 0
    for w in summary.get("walls") or []:
        if w.get("moving"):
            continue
        p = np.asarray(w.get("points") or [], float).reshape(-1, 2)
        if len(p) < 2:
            continue
        if p[-1, 0] < p[0, 0]:
            p = p[::-1]
        d = np.diff(p, axis=0)
        fwd = d[:, 0] > 0
        slope = np.where(fwd, d[:, 1] / np.where(fwd, d[:, 0], 1.0), np.nan)
        score = 0
        if beach:
            m, toe = float(beach["slope"]), float(beach["toe"])
            if np.any(np.abs(slope - m) <= 1e-6 + 1e-3 * abs(m)):
                score = 3
            elif np.any(np.hypot(p[:, 0] - toe, p[:, 1]) < 1e-6 + 1e-3 * abs(toe)):
                score = 2
        if score == 0 and np.any(np.abs(slope) <= 1e-9):
            score = 1
        if score > best_score:
            best, best_score = p, score
    if best is None:
        dom = summary.get("domain") or {}
        x0, x1 = float(dom.get("x_min", -1e3)), float(dom.get("x_max", 1e3))
        return np.array([x0, x1]), np.array([0.0, 0.0])
    keep = [0]
    for i in range(1, len(best)):
        if best[i, 0] > best[keep[-1], 0]:
            keep.append(i)
    return best[keep, 0].copy(), best[keep, 1].copy()


def shoreline(bx, by, swl):
    """x where the bed polyline first rises through the still-water level (or its end)."""
    for i in range(len(bx) - 1):
        if by[i] < swl <= by[i + 1]:
            return float(bx[i] + (swl - by[i]) * (bx[i + 1] - bx[i]) / (by[i + 1] - by[i]))
    return float(bx[-1])


def _sub_bed_fill(bx, by, x0, x1, dx, h, floor=-np.inf):
    """Dummy particles for free_surface: rows dx apart, 4h deep, the top row dx/2 below
    max(bed(x), floor) (floor: where the band of real particles given to it is cut)."""
    xc = np.arange(x0 - 3 * h, x1 + 3 * h, dx)
    nrow = int(math.ceil(4 * h / dx)) + 1
    top = np.maximum(np.interp(xc, bx, by), floor) - 0.5 * dx
    return np.column_stack([np.repeat(xc, nrow),
                            (top[:, None] - dx * np.arange(nrow)[None, :]).ravel()])



def fluid_positions(snap: dict) -> np.ndarray:
    """The finite positions of a snapshot's fluid particles."""
    pos = np.asarray(snap["pos"], float)
    if "kind" in snap:
        pos = pos[np.asarray(snap["kind"]) == Kind.FLUID]
    return pos[np.isfinite(pos).all(axis=1)]


def surface_profiles(run_dir, summary=None, *, gap_min=None, overturning=True, workers=None):
    """eta(x, t) and the overturning regions of every snapshot, as analyze_breaking sees them.

    Returns a dict: ``xs`` [m], ``t`` [s], ``eta[len(t), len(xs)]`` [m] (NaN where dry),
    ``depth`` = h(xs) [m], ``bed`` (bx, by), ``x_shore``, ``toe``, ``overturn``: per snapshot
    the :func:`detect_overturning` result (or None), ``window`` (x0, x1, y0, y1) of that search.
    The snapshots are read on ``workers`` processes (default one per core).
    """
    summary = load_summary(run_dir) if summary is None else summary
    dx, h = float(summary["dx"]), float(summary["h"])
    swl = float(summary["still_water_level"])
    wave = summary.get("wave") or {}
    beach = summary.get("beach") or None
    bx, by = bed_profile(summary)
    x_shore = shoreline(bx, by, swl)
    T = wave.get("T")
    L = wave.get("L") or (wavelength(T, wave["d"]) if T and wave.get("d") else None)
    pad = [max(np.asarray(w["points"], float)[:, 0]) for w in summary.get("walls") or []
           if w.get("moving") and w.get("points")]
    x_pad = (max(pad) if pad else float(bx[0])) + 0.5 * float(wave.get("stroke") or 0.0) + 2 * h
    toe = float(beach["toe"]) if beach else None
    x_lo = max(toe - L, x_pad) if (toe is not None and L) else x_pad
    x_lo = min(x_lo, x_shore - dx)
    xs = x_lo + dx * np.arange(int(math.floor((x_shore - x_lo) / dx + 1e-9)) + 1)
    depth = swl - np.interp(xs, bx, by)
    H_ref = max(float(wave.get("H0") or 0.0), float(wave.get("H") or 0.0), 4 * dx)
    m = float(beach["slope"]) if beach else 0.0
    x_hi = min(x_shore + (H_ref / m if m > 0 else 0.0), float(bx[-1]))
    y_lo = max(swl - 1.5 * H_ref - 2 * h, float(by.min()) - 2 * h)
    y_hi = swl + 2.5 * H_ref + 4 * h
    # free_surface gets the particles above y_cut (well below any trough) over the dummy fill
    y_cut = swl - 1.5 * H_ref - 4 * h
    fill = _sub_bed_fill(bx, by, xs[0], xs[-1], dx, h, floor=y_cut)
    entries = RunDir(run_dir).snapshot_entries(summary)
    rows = map_blocks(partial(_profile_block, xs=xs, bed=(bx, by), fill=fill, y_cut=y_cut,
                              dx=dx, h=h, search=((xs[0], x_hi), (y_lo, y_hi)),
                              gap_min=gap_min, overturning=overturning), entries, workers)
    ts = [e["t"] for e in entries]
    return {"xs": xs, "t": np.array(ts),
            "eta": np.array([r[0] - swl for r in rows]).reshape(len(ts), len(xs)),
            "depth": depth, "bed": (bx, by), "x_shore": x_shore, "toe": toe,
            "overturn": [r[1] for r in rows], "window": (float(xs[0]), x_hi, y_lo, y_hi)}


def _profile_block(entries, *, xs, bed, fill, y_cut, dx, h, search, gap_min, overturning):
    """(surface height y(xs), overturning or None) of each snapshot entry of a block."""
    bx, by = bed
    bed_at = lambda x: np.interp(x, bx, by)  # noqa: E731
    out = []
    for e in entries:
        fluid = fluid_positions(load_snapshot(e["path"]))
        band = fluid[(fluid[:, 1] >= y_cut) & (fluid[:, 0] >= xs[0] - 3 * h)
                     & (fluid[:, 0] <= xs[-1] + 3 * h)]
        y = free_surface(np.concatenate([band, fill]), dx, xs, h=h)
        y[y - bed_at(xs) < 0.5 * dx] = np.nan  # only the sub-bed fill: dry
        out.append((y, detect_overturning(fluid, dx, h, *search, gap_min=gap_min, bed=bed_at)
                    if overturning else None))
    return out


def developed_start(xs, depth, wave, floor=1e-3):
    """t_dev(x) = (ramp_periods + 1) T + integral_0^x dx'/c_g(h(x')): the developed train's front.

    xs [m] increasing, depth = h(xs) [m] (floored at ``floor`` [m]); constant depth wave.d
    from the paddle (x = 0) to xs[0]. Linear group velocity (waves.theory.group_velocity).
    """
    T = float(wave["T"])
    d = float(wave.get("d") or np.nanmax(depth))
    inv = np.array([1.0 / group_velocity(T, max(float(hx), floor)) for hx in depth])
    travel = max(float(xs[0]), 0.0) / group_velocity(T, d) + np.concatenate(
        [[0.0], np.cumsum(0.5 * (inv[1:] + inv[:-1]) * np.diff(xs))])
    return (float(wave.get("ramp_periods") or 0.0) + 1.0) * T + travel

