"""Where, when and how the waves break: break point, breaker indices and breaker type.

Plain numpy, no Taichi. The only input is a run directory (docs/run_directory.md):
``summary.json`` (``dx``, ``h``, ``still_water_level``, ``beach`` = {toe, slope}, ``walls``,
``wave`` = {H, H0, T, d, L, ramp_periods, stroke, ...}, ``snapshots``) and the snapshots'
particle positions. The result goes into ``summary["breaker"]``.

Quantities (PAPER.md, Figs. 9-10; REFERENCE.md section 2)
---------------------------------------------------------
* eta(x, t) = free_surface(...) - still_water_level, from :func:`taichi_sph.gauges.free_surface`
  (the top of the water connected to the bed, where the kernel fluid fraction
  phi = sum_j dx^2 W falls below 1/2) on a grid of spacing dx from the toe - 1 wavelength
  (clipped at the paddle's travel + 2h) to the still-water shoreline.
* h(x) = still_water_level - bed(x), bed(x) linear between the points of the bed-and-beach
  polyline in ``walls``.
* breaker depth index gamma_b = H_b / h_b, breaker height index Omega_b = H_b / H0
  (H0 = wave.H0 if set, else wave.H; in a 2D flume H0' = H0), L0 = g T^2 / 2 pi.
* surf similarity xi0 = m / sqrt(H0/L0) and the predicted type from Battjes (1974)
  (REFERENCE 3): spilling xi0 < 0.5 < plunging < 3.3 < surging/collapsing.
* comparison values: Weggel (1972) gamma_b(H_b, T, m) (REFERENCE 2.1), Munk (1949)
  Omega_b(H0, L0) (REFERENCE 2.2), Komar & Gaughan (1972) Omega_b (REFERENCE 2.3), all from
  :mod:`taichi_sph.breaker_formulas`.

Two break-point definitions (REFERENCE 2.7: Smith & Kraus 1990, as the paper cites it)
-------------------------------------------------------------------------------------
``incipient``: the point of incipient breaking, where the crest's front face first becomes
    multi-valued (overturns). The first snapshot of the developed wave train (below) in which
    :func:`detect_overturning` finds a wet tongue over an air gap on the shoreward face of a
    crest: x_b is the crest (max eta) within half a local wavelength seaward of the jet tip,
    t_b the snapshot time, H_b = crest eta - the lowest eta within one local wavelength
    seaward of the crest (the height of that wave, read from that one profile), h_b = h(x_b).
    An overhang on a wave with H/h < 0.5 (``MIN_GAMMA``) is surface noise, not breaking, and
    is skipped (case 2 at dx = 0.01 m had one at h = 0.29 m).
    If no snapshot overturns (a spilling breaker), the first snapshot whose front face is
    steeper than ``steep_face_deg`` (60 deg, over a 2 dx baseline) is used instead; the entry's
    ``criterion`` says which ("overturning" or "steep_face").
``max_height``: the point of maximum wave height. H(x) = max_t eta - min_t eta over the
    developed waves at x (below); x_b = argmax H over the beach (x >= toe: seaward of it the
    waves do not shoal, and numerical damping would put the maximum at the window's seaward
    edge, as it did in case 2 at alpha = 0.01) with h(x) >= ``min_depth`` (2 dx: a
    shallower column holds fewer than two particle layers and its "height" is swash);
    H_b = H(x_b), h_b = h(x_b), t_b = time of the highest crest at x_b. Counted as a break
    point only if H drops shoreward of x_b to (1 - ``height_drop``) H_b = 0.8 H_b or less,
    H_b >= max(2 dx, 0.1 H0) and H_b / h_b >= 0.5 (``MIN_GAMMA``: a wave that only decays up
    the slope from the toe has its maximum there, in water far too deep to break: McCowan's
    limit is 0.78); otherwise its values are null.

The figures (:mod:`taichi_sph.breaker_plots`) use ``incipient`` (``figures_use``): it is the
Smith & Kraus break point the paper compares with Weggel and Munk; ``max_height`` is shown
beside it with another marker.

The developed wave train at x starts at t_dev(x) = (ramp_periods + 1) T + integral_0^x dx'/c_g,
with c_g the linear group velocity at the local depth (constant depth d seaward of the grid,
depth floored at dx near the shoreline): the end of the paddle's ramp travels at c_g, plus
one period for the front's transient. The window ends at the last snapshot and must hold at
least one period (else H(x) is NaN). ``t_window=(t0, t1)`` overrides it with fixed times.

Observed breaker type
---------------------
* ``plunging``: a jet whose overhang is at least ``jet_min_extent`` = max(H_b/4, 2 dx) long
  (x extent of its air gap) and an air pocket of that size closed off from the atmosphere
  (the jet tip has reached the water ahead of the crest), in the developed train. A jet that
  long that is never seen to touch down (run or snapshots ended) is still ``plunging``, with
  ``evidence.touchdown`` false.
* ``spilling``: breaking without such a jet: an overturn shorter than jet_min_extent, or a
  front face steeper than steep_face_deg, or the max-height break point.
* ``none``: none of these; all break-point values are null.

Overturning (multi-valued surface) on a grid
--------------------------------------------
phi is computed on a grid of spacing dx/2 (:func:`fluid_fraction`); a column's wet intervals
are its runs with phi >= 1/2 (:func:`wet_intervals`). A column is multi-valued where a dry run
(an air gap, taller than ``gap_min`` = dx, i.e. about two particle spacings of empty space
between particle centres) separates two wet runs that both belong to the water body connected
to the bed (wet runs are connected across neighbouring columns where they overlap; the body is
every component with a column's lowest run on the bed or the grid's bottom), so a detached
drop of spray (phi <= 0.27 per particle, and not connected) is never a jet. Gaps connected
across columns form one region; a region is closed when its air touches neither the grid's
top (the atmosphere) nor its side edges.

Search window: overturns are looked for over x from the start of the eta grid (toe - L) to
the still-water shoreline + H_ref/m (run-up; H_ref = max(H0, H, 4 dx)) and over y from
swl - 1.5 H_ref - 2h to swl + 2.5 H_ref + 4h. (Waves on a 1/10 slope break about 3 m, i.e.
three wavelengths, shoreward of the toe, so the window is not cut at toe + L.) An overturn
counts for ``incipient`` only if a crest above still water lies within half a local
wavelength seaward of it; the first one in the developed train is taken (the ramp's first,
smaller waves break further shoreward), or the first of all if none is in it.

Sub-bed fill: free_surface scans up from the lowest particle within 2h, and over a sloping bed
that particle lies seaward and below the local bed, where phi < 1/2, so the column reads dry
(NaN). The analysis therefore gives free_surface the particles above y_cut = swl - 1.5 H_ref
- 4h (well below any trough; this also makes it ~2x cheaper in deep water) plus a fixed
lattice of dummy particles under max(bed(x), y_cut) (top row dx/2 under it, 4h deep); a column
whose surface is then less than dx/2 above the bed is dry (NaN).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from .breaker_formulas import (classify_breaker, iribarren, komar_gaughan_omega_b, munk_omega_b,
                               weggel_gamma_b)
from .gauges import free_surface
from .rundir import RunDir, load_snapshot, load_summary
from .smoothing_kernel import KAPPA, cubic_spline
from .wave_theory import deep_water_wavelength, group_velocity, wavelength

WET = 0.5  #: phi at the free surface (as in gauges.free_surface)
MIN_GAMMA = 0.5  #: a wave with H/h below this does not break (McCowan's limit is 0.78)
DEFINITIONS = ("incipient", "max_height")
FIGURES_USE = "incipient"

_DEF_KEYS = ("x_b", "t_b", "H_b", "h_b", "gamma_b", "omega_b", "gamma_b_weggel", "omega_b_munk",
             "omega_b_komar_gaughan", "xi_b", "type_predicted_b")


# ------------------------------------------------------------------------ fluid fraction
def fluid_fraction(pos, dx, h, xs, ys, *, max_pairs=400_000):
    """Kernel fluid fraction phi(x, y) = sum_j dx^2 W(|(x, y) - x_j|, h) on the grid xs x ys.

    pos: (N, 2) particle positions [m]; dx: particle spacing (V_j = dx^2); h: smoothing
    length [m]; xs, ys: grid coordinates (any order). Returns phi[len(ys), len(xs)]; ~1 inside
    the water, 1/2 at its surface, 0 further than 2h from every particle. Vectorised over
    tiles of grid points, each against the particles within 2h of the tile (at most about
    max_pairs distances at once).
    """
    xs = np.atleast_1d(np.asarray(xs, float))
    ys = np.atleast_1d(np.asarray(ys, float))
    phi = np.zeros((len(ys), len(xs)))
    pos = np.asarray(pos, float).reshape(-1, 2)
    pos = pos[np.isfinite(pos).all(axis=1)]
    if len(xs) == 0 or len(ys) == 0 or len(pos) == 0:
        return phi
    R = KAPPA * h
    keep = ((pos[:, 0] >= xs.min() - R) & (pos[:, 0] <= xs.max() + R)
            & (pos[:, 1] >= ys.min() - R) & (pos[:, 1] <= ys.max() + R))
    p = pos[keep]
    if len(p) == 0:
        return phi
    p = p[np.argsort(p[:, 0])]
    xi, yi = np.argsort(xs), np.argsort(ys)
    xsort, ysort = xs[xi], ys[yi]
    # tiles about 2R wide and tall (or fewer points where the grid is sparse)
    x_edges = _tile_edges(xsort, 2 * R)
    y_edges = _tile_edges(ysort, 2 * R)
    vol = dx * dx
    for a0, a1 in zip(x_edges[:-1], x_edges[1:]):
        gx = xsort[a0:a1]
        lo, hi = np.searchsorted(p[:, 0], [gx[0] - R, gx[-1] + R])
        strip = p[lo:hi]
        if len(strip) == 0:
            continue
        strip = strip[np.argsort(strip[:, 1])]
        for b0, b1 in zip(y_edges[:-1], y_edges[1:]):
            gy = ysort[b0:b1]
            lo, hi = np.searchsorted(strip[:, 1], [gy[0] - R, gy[-1] + R])
            near = strip[lo:hi]
            if len(near) == 0:
                continue
            npts = len(gy) * len(gx)
            block = np.zeros(npts)
            step = max(1, max_pairs // npts)
            for c0 in range(0, len(near), step):
                q = near[c0:c0 + step]
                # squared distances, (ny_tile, nx_tile, n_particles) flattened to (npts, n)
                r2 = ((gy[:, None, None] - q[None, None, :, 1]) ** 2
                      + (gx[None, :, None] - q[None, None, :, 0]) ** 2).reshape(npts, -1)
                gi, pj = np.nonzero(r2 < R * R)
                if len(gi):
                    block += np.bincount(gi, weights=cubic_spline(np.sqrt(r2[gi, pj]), h),
                                         minlength=npts)
            phi[np.ix_(yi[b0:b1], xi[a0:a1])] = vol * block.reshape(len(gy), len(gx))
    return phi


def _tile_edges(sorted_coords, width):
    """Split sorted coordinates into consecutive tiles about ``width`` long; index edges."""
    n = len(sorted_coords)
    edges = [0]
    while edges[-1] < n:
        start = sorted_coords[edges[-1]]
        nxt = int(np.searchsorted(sorted_coords, start + width, side="right"))
        edges.append(max(nxt, edges[-1] + 1))
    return edges


# ------------------------------------------------------------------------ wet intervals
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


# ------------------------------------------------------------------------ overturning
class _UnionFind:
    def __init__(self, n):
        self.parent = list(range(n))

    def find(self, a):
        p = self.parent
        while p[a] != a:
            p[a] = p[p[a]]
            a = p[a]
        return a

    def union(self, a, b):
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            self.parent[rb] = ra


def _link_columns(cols, uf):
    """Union intervals (s, e, id) of neighbouring columns whose index ranges overlap."""
    for left, right in zip(cols[:-1], cols[1:]):
        j0 = 0
        for s1, e1, i1 in left:
            for k in range(j0, len(right)):
                s2, e2, i2 = right[k]
                if e2 < s1:
                    j0 = k + 1
                    continue
                if s2 > e1:
                    break
                uf.union(i1, i2)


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
    wet_runs, dry_runs = _column_runs(wet), _column_runs(~wet)
    wet_cols, dry_cols = [], []
    wet_info, dry_info = [], []  # per id: (col, s, e)
    for c in range(nx):
        wc = []
        for s, e in wet_runs[c]:
            wc.append((s, e, len(wet_info)))
            wet_info.append((c, s, e))
        dc = []
        for s, e in dry_runs[c]:
            dc.append((s, e, len(dry_info)))
            dry_info.append((c, s, e))
        wet_cols.append(wc)
        dry_cols.append(dc)
    if not wet_info:
        return None
    uf = _UnionFind(len(wet_info))
    _link_columns(wet_cols, uf)
    tol = 2.0 * dx + spacing
    grounded = set()
    for c, wc in enumerate(wet_cols):
        if not wc:
            continue
        s, e, i = wc[0]
        if s == 0 or (bed is not None and _interval_y(ys, phi[:, c], s, e)[0]
                      <= float(bed(xs[c])) + tol):
            grounded.add(uf.find(i))
    if not grounded:  # no water touches bed or bottom: take the largest body
        size = {}
        for i, (c, s, e) in enumerate(wet_info):
            r = uf.find(i)
            size[r] = size.get(r, 0) + e - s + 1
        grounded = {max(size, key=size.get)}
    # air: dry runs connected across columns; open where they reach the grid's top
    ufd = _UnionFind(len(dry_info))
    _link_columns(dry_cols, ufd)
    open_air = {ufd.find(i) for i, (c, s, e) in enumerate(dry_info) if e == ny - 1}
    edge_air = {ufd.find(i) for i, (c, s, e) in enumerate(dry_info) if c in (0, nx - 1)}
    # gaps: dry runs between two wet runs of the bed-connected body
    gap_cols = [[] for _ in range(nx)]
    gaps = []  # (col, s, e, dry id, height, y_top_below, (y0, y1) wet above)
    for c in range(nx):
        wc = wet_cols[c]
        by_end = {e: i for s, e, i in wc}
        by_start = {s: i for s, e, i in wc}
        for s, e, i in dry_cols[c]:
            if s == 0 or e == ny - 1:
                continue
            below, above = by_end.get(s - 1), by_start.get(e + 1)
            if below is None or above is None:
                continue
            if uf.find(below) not in grounded or uf.find(above) not in grounded:
                continue
            yb = _interval_y(ys, phi[:, c], *wet_info[below][1:])
            ya = _interval_y(ys, phi[:, c], *wet_info[above][1:])
            gap_cols[c].append((s, e, len(gaps)))
            gaps.append((c, s, e, i, ya[0] - yb[1], yb[1], ya))
    if not gaps:
        return None
    ufg = _UnionFind(len(gaps))
    _link_columns(gap_cols, ufg)
    members = {}
    for g in range(len(gaps)):
        members.setdefault(ufg.find(g), []).append(g)
    regions = []
    for group in members.values():
        heights = [gaps[g][4] for g in group]
        if max(heights) <= gap_min:
            continue
        cols = [gaps[g][0] for g in group]
        air = {ufd.find(gaps[g][3]) for g in group}
        tip_c = max(cols)
        tip = max((g for g in group if gaps[g][0] == tip_c), key=lambda g: gaps[g][6][0])
        ya = gaps[tip][6]
        x_min, x_max = float(xs[min(cols)]), float(xs[tip_c])
        regions.append({
            "x_min": x_min, "x_max": x_max, "extent": x_max - x_min + spacing,
            "jet_tip_x": x_max, "jet_tip_y": 0.5 * (ya[0] + ya[1]),
            "gap": float(max(heights)),
            "gap_area": float(sum(gaps[g][2] - gaps[g][1] + 1 for g in group) * spacing ** 2),
            "closed": not (air & open_air) and not (air & edge_air),
            "at_edge": min(cols) == 0 or tip_c == nx - 1,
            "n_columns": len(set(cols)),
        })
    if not regions:
        return None
    regions.sort(key=lambda r: r["x_min"])
    out = dict(regions[0])
    out["regions"] = regions
    return out


# ------------------------------------------------------------------------ geometry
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


def _snapshot_entries(run_dir, summary):
    run_dir = Path(run_dir)
    out = []
    for s in summary.get("snapshots") or []:
        p = run_dir / s["file"]
        if not p.exists():
            p = run_dir / "snapshots" / Path(s["file"]).name
        if p.exists():
            out.append((float(s["t"]), p))
    if not out:
        for p in sorted((run_dir / "snapshots").glob("*.npz")):
            out.append((float(load_snapshot(p)["t"]), p))
    return sorted(out, key=lambda e: e[0])


def _fluid(snap):
    pos = np.asarray(snap["pos"], float)
    if "kind" in snap:
        pos = pos[np.asarray(snap["kind"]) == 0]
    return pos[np.isfinite(pos).all(axis=1)]


# ------------------------------------------------------------------------ analysis
def _finite(v):
    return v is not None and np.isfinite(v)


def _null_definition():
    return {k: None for k in _DEF_KEYS}


def _definition(x_b, t_b, H_b, h_b, H0, L0, T, m):
    if not (_finite(x_b) and _finite(H_b) and _finite(h_b)):
        return _null_definition()
    out = {"x_b": x_b, "t_b": t_b, "H_b": H_b, "h_b": h_b,
           "gamma_b": H_b / h_b if h_b > 0 else None,
           "omega_b": H_b / H0 if _finite(H0) and H0 > 0 else None,
           "gamma_b_weggel": weggel_gamma_b(H_b, T, m) if _finite(m) and _finite(T) else None,
           "omega_b_munk": munk_omega_b(H0, L0) if _finite(H0) and _finite(L0) else None,
           "omega_b_komar_gaughan": (komar_gaughan_omega_b(H0, L0)
                                     if _finite(H0) and _finite(L0) else None),
           "xi_b": iribarren(m, H_b, L0) if _finite(m) and _finite(L0) and H_b > 0 else None}
    out["type_predicted_b"] = (classify_breaker(out["xi_b"], at="breaking")
                               if out["xi_b"] is not None else None)
    return out


def _clean(v):
    """JSON-safe: numpy scalars to Python, NaN/inf to None."""
    if isinstance(v, dict):
        return {k: _clean(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [_clean(x) for x in v]
    if isinstance(v, (np.bool_, bool)):
        return bool(v)
    if isinstance(v, (np.integer,)):
        return int(v)
    if isinstance(v, (float, np.floating)):
        return float(v) if np.isfinite(v) else None
    return v


def surface_profiles(run_dir, summary=None, *, gap_min=None, overturning=True):
    """eta(x, t) and the overturning regions of every snapshot, as analyze_breaking sees them.

    Returns a dict: ``xs`` [m], ``t`` [s], ``eta[len(t), len(xs)]`` [m] (NaN where dry),
    ``depth`` = h(xs) [m], ``bed`` (bx, by), ``x_shore``, ``toe``, ``overturn``: per snapshot
    the :func:`detect_overturning` result (or None), ``window`` (x0, x1, y0, y1) of that search.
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
    bed = lambda x: np.interp(x, bx, by)  # noqa: E731
    depth = swl - bed(xs)
    H_ref = max(float(wave.get("H0") or 0.0), float(wave.get("H") or 0.0), 4 * dx)
    m = float(beach["slope"]) if beach else 0.0
    x_hi = min(x_shore + (H_ref / m if m > 0 else 0.0), float(bx[-1]))
    y_lo = max(swl - 1.5 * H_ref - 2 * h, float(by.min()) - 2 * h)
    y_hi = swl + 2.5 * H_ref + 4 * h
    # free_surface gets the particles above y_cut (well below any trough) over the dummy fill
    y_cut = swl - 1.5 * H_ref - 4 * h
    fill = _sub_bed_fill(bx, by, xs[0], xs[-1], dx, h, floor=y_cut)
    entries = _snapshot_entries(run_dir, summary)
    ts, eta, overturn = [], [], []
    for t, path in entries:
        fluid = _fluid(load_snapshot(path))
        band = fluid[(fluid[:, 1] >= y_cut) & (fluid[:, 0] >= xs[0] - 3 * h)
                     & (fluid[:, 0] <= xs[-1] + 3 * h)]
        y = free_surface(np.concatenate([band, fill]), dx, xs, h=h)
        y[y - bed(xs) < 0.5 * dx] = np.nan  # only the sub-bed fill: dry
        ts.append(t)
        eta.append(y - swl)
        overturn.append(detect_overturning(fluid, dx, h, (xs[0], x_hi), (y_lo, y_hi),
                                           gap_min=gap_min, bed=bed) if overturning else None)
    return {"xs": xs, "t": np.array(ts), "eta": np.array(eta).reshape(len(ts), len(xs)),
            "depth": depth, "bed": (bx, by), "x_shore": x_shore, "toe": toe,
            "overturn": overturn, "window": (float(xs[0]), x_hi, y_lo, y_hi)}


def developed_start(xs, depth, wave, floor=1e-3):
    """t_dev(x) = (ramp_periods + 1) T + integral_0^x dx'/c_g(h(x')): the developed train's front.

    xs [m] increasing, depth = h(xs) [m] (floored at ``floor`` [m]); constant depth wave.d
    from the paddle (x = 0) to xs[0]. Linear group velocity (wave_theory.group_velocity).
    """
    T = float(wave["T"])
    d = float(wave.get("d") or np.nanmax(depth))
    inv = np.array([1.0 / group_velocity(T, max(float(hx), floor)) for hx in depth])
    travel = max(float(xs[0]), 0.0) / group_velocity(T, d) + np.concatenate(
        [[0.0], np.cumsum(0.5 * (inv[1:] + inv[:-1]) * np.diff(xs))])
    return (float(wave.get("ramp_periods") or 0.0) + 1.0) * T + travel


def _local_wavelength(T, depth_here, dx):
    return wavelength(T, max(float(depth_here), dx))


def _crest_and_trough(xs, eta_row, x_from, x_to, T, depth, dx):
    """Crest (max eta) in [x_from, x_to] and the trough within one local L seaward of it."""
    sel = np.flatnonzero((xs >= x_from - 1e-12) & (xs <= x_to + 1e-12) & np.isfinite(eta_row))
    if len(sel) == 0:
        return None
    ic = sel[np.argmax(eta_row[sel])]
    Lc = _local_wavelength(T, depth[ic], dx)
    tr = np.flatnonzero((xs >= xs[ic] - Lc) & (xs <= xs[ic]) & np.isfinite(eta_row))
    it = tr[np.argmin(eta_row[tr])]
    return ic, it


def analyze_breaking(run_dir, *, gap_min=None, jet_min_extent=None, steep_face_deg=60.0,
                     height_drop=0.2, min_depth=None, t_window=None, write=True):
    """Break point, breaker indices and breaker type of a run; writes summary["breaker"].

    See the module docstring for the definitions and thresholds. Keyword overrides: gap_min
    (dx), jet_min_extent (max(H_b/4, 2 dx)), steep_face_deg (60), height_drop (0.2),
    min_depth (2 dx), t_window ((t0, t1) instead of the developed-train window).
    Returns the dict written (JSON-safe; null where a value does not exist).
    """
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    dx = float(summary["dx"])
    gap_min = dx if gap_min is None else float(gap_min)
    min_depth = 2 * dx if min_depth is None else float(min_depth)
    wave = summary.get("wave") or {}
    beach = summary.get("beach") or None
    T = float(wave["T"]) if wave.get("T") else None
    H0 = wave.get("H0") or wave.get("H")
    H0 = float(H0) if H0 else None
    L0 = deep_water_wavelength(T) if T else None
    m = float(beach["slope"]) if beach else None
    xi0 = iribarren(m, H0, L0) if (m and H0 and L0) else None
    result = {"incipient": _null_definition(), "max_height": _null_definition(),
              "xi0": xi0, "type_predicted": classify_breaker(xi0) if xi0 is not None else None,
              "type_observed": "none", "figures_use": FIGURES_USE,
              "H0": H0, "T": T, "L0": L0, "slope": m,
              "H0_over_L0": H0 / L0 if (H0 and L0) else None,
              "omega_b_munk": munk_omega_b(H0, L0) if (H0 and L0) else None,
              "omega_b_komar_gaughan": komar_gaughan_omega_b(H0, L0) if (H0 and L0) else None,
              "thresholds": {"grid_spacing": 0.5 * dx, "gap_min": gap_min,
                             "steep_face_deg": steep_face_deg, "height_drop": height_drop,
                             "min_depth": min_depth, "jet_min_extent": jet_min_extent},
              "evidence": {}}
    if summary.get("still_water_level") is None or T is None or not _snapshot_entries(
            run_dir, summary):
        result["evidence"]["note"] = "no still-water level, wave period or snapshots"
        return _finish(run_dir, result, write)

    prof = surface_profiles(run_dir, summary, gap_min=gap_min)
    xs, ts, eta, depth = prof["xs"], prof["t"], prof["eta"], prof["depth"]
    if t_window is not None:
        t_dev = np.full(len(xs), float(t_window[0]))
        t_end = float(t_window[1])
    else:
        t_dev = developed_start(xs, depth, wave, floor=dx)
        t_end = float(ts[-1])
    wet_x = depth >= min_depth
    result["evidence"]["window"] = {"x_from": float(xs[0]), "x_to": float(xs[-1]),
                                    "t_developed_at_x_from": float(t_dev[0]),
                                    "t_developed_at_x_to": float(t_dev[-1]), "t_end": t_end}

    # ---- max height
    in_win = (ts[:, None] >= t_dev[None, :] - 1e-9) & (ts[:, None] <= t_end + 1e-9)
    enough = (t_end - t_dev) >= T - 1e-9
    e_win = np.where(in_win, eta, np.nan)
    with np.errstate(invalid="ignore"), _quiet():
        Hx = np.nanmax(e_win, axis=0) - np.nanmin(e_win, axis=0)
    on_beach = xs >= prof["toe"] if prof.get("toe") is not None else np.ones(len(xs), bool)
    Hx = np.where(enough & wet_x & on_beach & (np.sum(np.isfinite(e_win), axis=0) >= 2), Hx,
                  np.nan)
    mh = _null_definition()
    drop_ok = False
    if np.any(np.isfinite(Hx)):
        ib = int(np.nanargmax(Hx))
        H_b = float(Hx[ib])
        shoreward = Hx[ib + 1:]
        shoreward = shoreward[np.isfinite(shoreward)]
        drop_ok = bool(len(shoreward) and shoreward.min() <= (1 - height_drop) * H_b
                       and H_b >= max(2 * dx, 0.1 * (H0 or 0.0))
                       and H_b >= MIN_GAMMA * depth[ib])
        result["evidence"]["H_max"] = {"x": float(xs[ib]), "H": H_b, "height_drop": drop_ok}
        if drop_ok:
            it = int(np.nanargmax(e_win[:, ib]))
            mh = _definition(float(xs[ib]), float(ts[it]), H_b, float(depth[ib]), H0, L0, T, m)

    # ---- overturning events (developed train first), steep faces
    events = []  # (t index, region, crest index, trough index, developed)
    for n, ov in enumerate(prof["overturn"]):
        if ov is None:
            continue
        for r in ov["regions"]:
            ix = int(np.clip(np.searchsorted(xs, r["x_min"]), 0, len(xs) - 1))
            Lc = _local_wavelength(T, depth[ix], dx)
            ct = _crest_and_trough(xs, eta[n], r["x_min"] - 0.5 * Lc, r["jet_tip_x"], T, depth,
                                   dx)
            if ct is None or not eta[n][ct[0]] > 0:
                continue
            ic, it = ct
            if eta[n][ic] - eta[n][it] < MIN_GAMMA * depth[ic]:
                continue  # an overhang of surface noise in water too deep to break
            developed = ts[n] >= t_dev[ic] - 1e-9 and ts[n] <= t_end + 1e-9
            events.append((n, r, ic, it, developed))
    dev_events = [e for e in events if e[4]] or events
    steep = None
    tan_face = math.tan(math.radians(steep_face_deg))
    for n in range(len(ts)):
        row = eta[n]
        slope = (row[:-2] - row[2:]) / (2 * dx)
        ok = (np.isfinite(slope) & (slope >= tan_face) & wet_x[:-2]
              & (np.fmax(row[:-2], row[1:-1]) > 0) & (ts[n] >= t_dev[:-2] - 1e-9))
        if np.any(ok):
            i = int(np.flatnonzero(ok)[0])
            Lc = _local_wavelength(T, depth[i], dx)
            ct = _crest_and_trough(xs, row, xs[i] - 0.5 * Lc, xs[i] + 2 * dx, T, depth, dx)
            if ct is not None and row[ct[0]] > 0:
                steep = (n, i, ct[0], ct[1])
                break

    inc = _null_definition()
    if dev_events:
        n, r, ic, it, developed = min(dev_events, key=lambda e: (e[0], e[1]["x_min"]))
        inc = _definition(float(xs[ic]), float(ts[n]), float(eta[n][ic] - eta[n][it]),
                          float(depth[ic]), H0, L0, T, m)
        inc.update(criterion="overturning", developed=bool(developed),
                   jet_tip_x=r["jet_tip_x"], jet_extent=r["extent"], gap=r["gap"])
    elif steep is not None:
        n, i, ic, it = steep
        inc = _definition(float(xs[ic]), float(ts[n]), float(eta[n][ic] - eta[n][it]),
                          float(depth[ic]), H0, L0, T, m)
        inc.update(criterion="steep_face", developed=True, face_x=float(xs[i]))

    # ---- observed type
    H_ref = next((d["H_b"] for d in (inc, mh) if d.get("H_b")), H0 or 4 * dx)
    jet_min = max(H_ref / 4, 2 * dx) if jet_min_extent is None else float(jet_min_extent)
    result["thresholds"]["jet_min_extent"] = jet_min
    big = [e for e in dev_events if e[1]["extent"] >= jet_min]
    closed = [e for e in big if e[1]["closed"]]
    ev = result["evidence"]
    ev.update(overturn_events=len(events), developed_overturn_events=sum(e[4] for e in events),
              jet_extent_max=max((e[1]["extent"] for e in dev_events), default=None),
              jet=bool(big), touchdown=bool(closed),
              t_touchdown=float(ts[closed[0][0]]) if closed else None,
              x_touchdown=closed[0][1]["jet_tip_x"] if closed else None,
              steep_face=({"t": float(ts[steep[0]]), "x": float(xs[steep[1]])}
                          if steep is not None else None))
    if big:
        result["type_observed"] = "plunging"
    elif dev_events or steep is not None or drop_ok:
        result["type_observed"] = "spilling"
    else:
        result["type_observed"] = "none"
        inc, mh = _null_definition(), _null_definition()
    result["incipient"], result["max_height"] = inc, mh
    return _finish(run_dir, result, write)


class _quiet:
    """Silence numpy's all-NaN-slice RuntimeWarning inside a block."""

    def __enter__(self):
        import warnings
        self._w = warnings.catch_warnings()
        self._w.__enter__()
        warnings.simplefilter("ignore", RuntimeWarning)

    def __exit__(self, *exc):
        return self._w.__exit__(*exc)


def _finish(run_dir, result, write):
    result = _clean(result)
    if write:
        RunDir(run_dir).update_summary(breaker=result)
    return result
