"""Overturning: where the free surface of one snapshot is multi-valued, a jet of water over
an air gap (plain numpy and scipy.ndimage).

phi, the kernel fluid fraction (``surface.fluid_fraction``), is computed on a grid of spacing
dx/2; a column's wet intervals are its runs with phi >= 1/2 (:func:`wet_intervals`). A column
is multi-valued where a dry run (an air gap, taller than ``gap_min`` = dx, i.e. about two
particle spacings of empty space between particle centres) separates two wet runs that both
belong to the water body connected to the bed. Wet cells connect to their four neighbours
(``scipy.ndimage.label``), so two runs of neighbouring columns belong to one body where they
overlap; the body is every component with a column's lowest run on the bed or the grid's
bottom, so a detached drop of spray (phi <= 0.27 per particle, and not connected) is never a
jet. Gap cells connected the same way form one region; a region is closed when its air
touches neither the grid's top (the atmosphere) nor its side edges: the jet has touched down.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from .surface import fluid_fraction

WET = 0.5  #: phi at the free surface (as in surface.free_surface)


def _runs(mask):
    """Index runs [start, end] (inclusive) where mask is True, bottom up."""
    m = np.concatenate([[False], np.asarray(mask, bool), [False]]).astype(np.int8)
    d = np.diff(m)
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1))


def _cross(ys, phi, i, j):
    """y between grid levels i and j where phi crosses WET (linear interpolation)."""
    a, b = phi[i], phi[j]
    if a == b:
        return 0.5 * (ys[i] + ys[j])
    f = (WET - a) / (b - a)
    return ys[i] + f * (ys[j] - ys[i])


def _interval_y(ys, phi, s, e):
    n = len(ys)
    y0 = ys[s] if s == 0 else _cross(ys, phi, s - 1, s)
    y1 = ys[e] if e == n - 1 else _cross(ys, phi, e, e + 1)
    return float(y0), float(y1)


def wet_intervals(phi_column, ys):
    """The wet (phi >= 1/2) y-intervals [(y_bottom, y_top), ...] of one column, bottom up.

    ys: increasing grid levels [m]; the ends are interpolated to where phi crosses 1/2 (an
    interval touching the grid's bottom or top ends at ys[0] or ys[-1]).
    """
    phi = np.asarray(phi_column, float)
    ys = np.asarray(ys, float)
    return [_interval_y(ys, phi, s, e) for s, e in _runs(phi >= WET)]



def detect_overturning(pos, dx, h, x_range, y_range, *, spacing=None, gap_min=None, bed=None):
    """Columns of one snapshot where the free surface is multi-valued (an overturning jet).

    pos: (N, 2) fluid particle positions [m]; dx, h [m]; x_range, y_range: the window
    (x0, x1), (y0, y1) [m]; spacing: grid spacing (dx/2); gap_min: the smallest air gap
    height that counts (dx); bed: optional callable bed(x) [m], so water whose lowest wet
    run starts within 2 dx of the bed counts as connected to the bed (otherwise only runs
    starting at the grid's bottom do).

    A multi-valued column has a wet interval above an air gap taller than gap_min, which sits
    above the water connected to the bed, both wet runs belonging to that water body. Returns
    None if there is none, else a dict describing the most seaward region (smallest x: the
    youngest breaker of a train that runs towards +x): ``x_min``, ``x_max`` (x extent of the
    multi-valued columns), ``extent`` (x_max - x_min + spacing), ``jet_tip_x``, ``jet_tip_y``
    (the most shoreward wet point above the gap: last column's wet run above the gap, its
    mid-height), ``gap`` (largest gap height), ``gap_area`` [m^2], ``closed`` (the gap's air
    is cut off from the atmosphere: the jet has touched down), ``at_edge`` (the region
    touches the window's side: its extent may be cut), and ``regions``: all regions, by x.
    """
    spacing = 0.5 * dx if spacing is None else float(spacing)
    gap_min = dx if gap_min is None else float(gap_min)
    xs = np.arange(x_range[0], x_range[1] + 0.5 * spacing, spacing)
    ys = np.arange(y_range[0], y_range[1] + 0.5 * spacing, spacing)
    if len(xs) < 2 or len(ys) < 3:
        return None
    phi = fluid_fraction(pos, dx, h, xs, ys)
    return _overturning_from_grid(phi, xs, ys, dx, spacing, gap_min, bed)



def _column_runs(mask):
    """Per column of a (ny, nx) mask: its index runs [(start, end), ...] bottom up."""
    ny, nx = mask.shape
    pad = np.zeros((ny + 2, nx), np.int8)
    pad[1:-1] = mask
    d = np.diff(pad, axis=0).T  # (nx, ny + 1)
    sc, sr = np.nonzero(d == 1)
    ec, er = np.nonzero(d == -1)
    cols = [[] for _ in range(nx)]
    for c, s, e in zip(sc.tolist(), sr.tolist(), (er - 1).tolist()):
        cols[c].append((s, e))
    return cols



def _overturning_from_grid(phi, xs, ys, dx, spacing, gap_min, bed):
    ny, nx = phi.shape
    wet = phi >= WET
    n_runs = np.count_nonzero(np.diff(np.vstack([np.zeros((1, nx), bool), wet]).astype(np.int8),
                                      axis=0) == 1, axis=0)
    if n_runs.max(initial=0) < 2:  # single-valued everywhere: the common case, decided fast
        return None
    water, n_water = ndimage.label(wet)
    air, _ = ndimage.label(~wet)
    wet_runs, dry_runs = _column_runs(wet), _column_runs(~wet)
    grounded = set()
    tol = 2.0 * dx + spacing
    for c in range(nx):
        if wet_runs[c]:
            s, e = wet_runs[c][0]
            if s == 0 or (bed is not None and _interval_y(ys, phi[:, c], s, e)[0]
                          <= float(bed(xs[c])) + tol):
                grounded.add(water[s, c])
    if not grounded:  # no water touches bed or bottom: take the largest body
        grounded = {int(np.argmax(np.bincount(water.ravel())[1:])) + 1}
    open_air = set(np.unique(air[-1])) - {0}
    edge_air = set(np.unique(air[:, [0, -1]])) - {0}
    # gaps: dry runs between two wet runs of the bed-connected body
    gap_mask = np.zeros_like(wet)
    gaps = {}  # (col, start row): (end row, height, y_top_below, (y0, y1) wet above)
    for c in range(nx):
        below = {e: s for s, e in wet_runs[c]}
        above = {s: e for s, e in wet_runs[c]}
        for s, e in dry_runs[c]:
            if s == 0 or e == ny - 1 or water[s - 1, c] not in grounded \
                    or water[e + 1, c] not in grounded:
                continue
            yb = _interval_y(ys, phi[:, c], below[s - 1], s - 1)
            ya = _interval_y(ys, phi[:, c], e + 1, above[e + 1])
            gap_mask[s:e + 1, c] = True
            gaps[(c, s)] = (e, ya[0] - yb[1], yb[1], ya)
    if not gaps:
        return None
    region_of, _ = ndimage.label(gap_mask)
    members = {}
    for (c, s), g in gaps.items():
        members.setdefault(region_of[s, c], []).append((c, s, *g))
    regions = []
    for group in members.values():
        if max(g[3] for g in group) <= gap_min:
            continue
        cols = [g[0] for g in group]
        tip_c = max(cols)
        tip = max((g for g in group if g[0] == tip_c), key=lambda g: g[5][0])
        ya = tip[5]
        gap_air = {air[g[1], g[0]] for g in group}
        x_min, x_max = float(xs[min(cols)]), float(xs[tip_c])
        regions.append({
            "x_min": x_min, "x_max": x_max, "extent": x_max - x_min + spacing,
            "jet_tip_x": x_max, "jet_tip_y": 0.5 * (ya[0] + ya[1]),
            "gap": float(max(g[3] for g in group)),
            "gap_area": float(sum(g[2] - g[1] + 1 for g in group) * spacing ** 2),
            "closed": not (gap_air & open_air) and not (gap_air & edge_air),
            "at_edge": min(cols) == 0 or tip_c == nx - 1,
            "n_columns": len(set(cols)),
        })
    if not regions:
        return None
    regions.sort(key=lambda r: r["x_min"])
    out = dict(regions[0])
    out["regions"] = regions
    return out
