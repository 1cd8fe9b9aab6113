"""Where, when and how the waves break: break point, breaker indices and breaker type.

Plain numpy, no Taichi. The only input is a run directory (docs/run_directory.md):
``summary.json`` (``dx``, ``h``, ``still_water_level``, ``beach`` = {toe, slope}, ``walls``,
``wave`` = {H, H0, T, d, L, ramp_periods, stroke, ...}, ``snapshots``) and the snapshots'
particle positions. The result goes into ``summary["breaker"]``.

Quantities (the paper's Figs. 9-10; docs/references.md 2)
---------------------------------------------------------------------
* eta(x, t) and h(x) as ``surf_profiles`` gives them.
* breaker depth index gamma_b = H_b / h_b, breaker height index Omega_b = H_b / H0
  (H0 = wave.H0 if set, else wave.H; in a 2D flume H0' = H0), L0 = g T^2 / 2 pi.
* surf similarity xi0 = m / sqrt(H0/L0) and the predicted type from Battjes (1974)
  (docs/references.md 3): spilling xi0 < 0.5 < plunging < 3.3 < surging/collapsing.
* comparison values: Weggel (1972) gamma_b(H_b, T, m) (docs/references.md 2.1), Munk (1949)
  Omega_b(H0, L0) (docs/references.md 2.2), Komar & Gaughan (1972) Omega_b (docs/references.md 2.3),
  all from
  :mod:`taichi_sph.waves.breaker_formulas`.

Three break-point definitions (docs/references.md 2.7: Smith & Kraus 1990, as the paper cites it)
---------------------------------------------------------------------------------------
``incipient``: the point of incipient breaking, where the crest's front face first becomes
    multi-valued (overturns). The first snapshot of the developed wave train (below) in which
    :func:`detect_overturning` finds a wet tongue over an air gap on the shoreward face of a
    crest: x_b is the crest (max eta) within half a local wavelength seaward of the jet tip,
    t_b the snapshot time, H_b = crest eta - the lowest eta within one local wavelength
    seaward of the crest (the height of that wave, read from that one profile), h_b = h(x_b).
    An overhang on a wave with H/h < 0.5 (``MIN_GAMMA``) is surface noise, not breaking, and
    is skipped (case 2 at dx = 0.01 m had one at h = 0.29 m); so is one under a "crest" less
    than H/2 above still water (``CREST_MIN``): a wave about to break is crest-heavy (linear
    theory puts its crest H/2 up, cnoidal waves and measured breakers higher), while the foam
    on the back of a bore, or in the trough behind it, hangs from a low point of the surface
    (case3_fine had one 7 mm up on a 25 mm "wave" behind the bore of a 72 mm breaker).
    If no snapshot overturns (a spilling breaker), the first snapshot whose front face is
    steeper than ``steep_face_deg`` (60 deg, over two grid cells) is used instead; the entry's
    ``criterion`` says which ("overturning" or "steep_face").
``vertical_face``: the instant, before the first developed overturn, when that wave's front face
    turned vertical (:mod:`front_face`: the face's lean crosses zero between two snapshots;
    t_b, x_b = the crest and H_b interpolated there, h_b = h(x_b)). The overturn is seen only
    once its air gap is 0.1 H0 tall; by then the crest of a breaker on a 1/5 beach has run
    2.5-5.6 cm further, into water 9-14 % shallower (docs/waves.md "When the face turns
    vertical"). Null if no snapshot within T/4 before the overturn shows the face leaning back.
``max_height``: the point of maximum wave height. H(x) = max_t eta - min_t eta over the
    developed waves at x (below); x_b = argmax H over the beach (x >= toe: seaward of it the
    waves do not shoal, and numerical damping would put the maximum at the window's seaward
    edge, as it did in case 2 at alpha = 0.01) with h(x) >= ``min_depth`` (0.2 H0: a
    shallower column holds fewer than two particle layers and its "height" is swash);
    H_b = H(x_b), h_b = h(x_b), t_b = time of the highest crest at x_b. Counted as a break
    point only if H drops shoreward of x_b to (1 - ``height_drop``) H_b = 0.8 H_b or less,
    H_b >= 0.1 H0 and H_b / h_b >= 0.5 (``MIN_GAMMA``: a wave that only decays up
    the slope from the toe has its maximum there, in water far too deep to break: McCowan's
    limit is 0.78); otherwise its values are null.

Each definition also carries its **gauge reading**: ``H_b_gauge``, the height a wave gauge at x_b
records of that wave (the crest there within T/4 of t_b less the trough before it, within the
period before t_b: the zero-down-crossing wave height; :func:`gauge_height`), with
``gamma_b_gauge``, ``omega_b_gauge`` and Weggel's value at that height. ``H_b`` itself is read
from the one profile at t_b, down to the lowest point within a local wavelength seaward of the
crest (on the 1/5 beach 0.4-0.5 m seaward, in 14-19 cm of water): the two differ by a few per
cent either way (in the fine runs of cases 1 and 2 the first wave's gauge reads 4-10 % less,
a later wave's up to 9 % more: the trough at x_b drawn down by the backwash of the wave before,
the crest still rising as it passes; docs/waves.md "The breaker height a gauge records").

The figures (:mod:`taichi_sph.viz.breaker_plots`) use ``incipient`` (``figures_use``): it is the
Smith & Kraus break point the paper compares with Weggel and Munk; ``max_height`` is shown
beside it with another marker.

An overturn counts for ``incipient`` only if a crest above still water lies within half a
local wavelength seaward of it; the first one in the developed train is taken (the ramp's
first, smaller waves break further shoreward), or the first of all if none is in it.

Observed breaker type
---------------------
* ``plunging``: a jet whose overhang is at least ``jet_min_extent`` = H_b/4 long
  (x extent of its air gap) and an air pocket of that size closed off from the atmosphere
  (the jet tip has reached the water ahead of the crest), in the developed train. A jet that
  long that is never seen to touch down (run or snapshots ended) is still ``plunging``, with
  ``evidence.touchdown`` false.
* ``spilling``: breaking without such a jet: an overturn shorter than jet_min_extent, or a
  front face steeper than steep_face_deg, or the max-height break point.
* ``none``: none of these; all break-point values are null.

Wave by wave (``incipient_waves``, and ``vertical_face_waves`` with each wave's instant of a
vertical face before that overturn, where it is found): each developed wave of a regular train
breaks once, about T after the one before, at about the same place. The developed overturn
events are cut into windows one period long centred on the first one's time plus multiples of
T; the first overturn of each window is that wave's incipient break point, with the same
definitions as ``incipient`` (which is the first wave's). Their median (with mean and standard
deviation) over the waves are the indices of the wave train, the median because a wave now and
then first overturns far up the slope, in the backwash of the one before: one wave's indices
move with round-off by about +-15 % in gamma_b at dx = 0.01 m (docs/waves.md "What round-off
does to a breaker"). ``gamma_b_weggel`` is Weggel's value at the median H_b.

After the touchdown (``evidence``): the **splash-up**, the highest the water surface rises
within half a local wavelength of the touchdown point during the half period after it, and a
**second jet** (the paper's case 2), the first overturn that appears after the touchdown,
shoreward of the first jet's tip, with an overhang of at least half jet_min_extent (the
splash plunging in its turn).
"""

from __future__ import annotations

import math
import warnings
from pathlib import Path

import numpy as np

from ..rundir import RunDir, json_safe, load_snapshot, load_summary
from ..waves.breaker_formulas import (
    classify_breaker,
    iribarren,
    komar_gaughan_omega_b,
    munk_omega_b,
    weggel_gamma_b,
)
from ..waves.theory import deep_water_wavelength, wavelength
from .front_face import vertical_instant
from .surf_profiles import developed_start, fluid_positions, surface_profiles

MIN_GAMMA = 0.5  #: a wave with H/h below this does not break (McCowan's limit is 0.78)
CREST_MIN = 0.5  #: an overturn hangs from a wave crest at least this many H above still water
# Thresholds in units of the wave, not of dx, so that a finer run is judged by the same rule:
GAP_MIN = 0.1  #: an air gap under a jet counts if taller than this many H0
JET_MIN = 0.25  #: a jet is a plunging jet if its overhang is this many H_b long
MIN_DEPTH = 0.2  #: the max-height search keeps to water deeper than this many H0
DEFINITIONS = ("incipient", "vertical_face", "max_height")
FIGURES_USE = "incipient"

_DEF_KEYS = ("x_b", "t_b", "H_b", "h_b", "gamma_b", "omega_b", "gamma_b_weggel", "omega_b_munk",
             "omega_b_komar_gaughan", "xi_b", "type_predicted_b", "H_b_gauge", "gamma_b_gauge",
             "omega_b_gauge", "gamma_b_weggel_gauge")
_WAVE_KEYS = ("x_b", "H_b", "h_b", "gamma_b", "omega_b", "H_b_gauge", "gamma_b_gauge",
              "omega_b_gauge")


def _finite(v):
    return v is not None and np.isfinite(v)


def _weggel(H_b, T, m):
    """Weggel's (1972) gamma_b at H_b, None where an input is unknown."""
    return weggel_gamma_b(H_b, T, m) if _finite(H_b) and _finite(T) and _finite(m) else None


def _null_definition():
    return {k: None for k in _DEF_KEYS}


def _definition(x_b, t_b, H_b, h_b, H0, L0, T, m):
    if not (_finite(x_b) and _finite(H_b) and _finite(h_b)):
        return _null_definition()
    out = {"x_b": x_b, "t_b": t_b, "H_b": H_b, "h_b": h_b,
           "gamma_b": H_b / h_b if h_b > 0 else None,
           "omega_b": H_b / H0 if _finite(H0) and H0 > 0 else None,
           "gamma_b_weggel": _weggel(H_b, T, m),
           "omega_b_munk": munk_omega_b(H0, L0) if _finite(H0) and _finite(L0) else None,
           "omega_b_komar_gaughan": (komar_gaughan_omega_b(H0, L0)
                                     if _finite(H0) and _finite(L0) else None),
           "xi_b": iribarren(m, H_b, L0) if _finite(m) and _finite(L0) and H_b > 0 else None}
    out["type_predicted_b"] = (classify_breaker(out["xi_b"], at="breaking")
                               if out["xi_b"] is not None else None)
    return out


def gauge_height(xs, ts, eta, x_b, t_b, T):
    """What a wave gauge at x_b records of the wave whose crest passes it at about t_b:
    (H, crest, trough), H = crest - trough, the crest the highest eta(x_b) within T/4 of t_b,
    the trough the lowest in the period before t_b (the trough that precedes the crest: the
    zero-down-crossing wave). eta(x_b) is interpolated linearly between the profile's
    columns. None if the record does not reach a period back, or the gauge is dry then."""
    if not (_finite(x_b) and _finite(t_b)) or ts[0] > t_b - T + 1e-9:
        return None
    i = int(np.clip(np.searchsorted(xs, x_b) - 1, 0, len(xs) - 2))
    w = float(np.clip((x_b - xs[i]) / (xs[i + 1] - xs[i]), 0.0, 1.0))
    record = (1 - w) * eta[:, i] + w * eta[:, i + 1]
    at_crest = (ts >= t_b - 0.25 * T - 1e-9) & (ts <= t_b + 0.25 * T + 1e-9)
    before = (ts >= t_b - T - 1e-9) & (ts <= t_b + 1e-9)
    if not (np.isfinite(record[at_crest]).any() and np.isfinite(record[before]).any()):
        return None
    crest, trough = float(np.nanmax(record[at_crest])), float(np.nanmin(record[before]))
    return crest - trough, crest, trough


def _add_gauge(d, prof, H0, L0, T, m):
    """Adds to d (a definition) its gauge reading: H_b_gauge = gauge_height at (x_b, t_b),
    and the indices _definition makes from it (gamma_b_gauge, omega_b_gauge, Weggel's value
    at H_b_gauge)."""
    g = gauge_height(prof["xs"], prof["t"], prof["eta"], d["x_b"], d["t_b"], T)
    q = (_definition(d["x_b"], d["t_b"], g[0], d["h_b"], H0, L0, T, m)
         if g is not None and g[0] > 0 else _null_definition())
    d.update(H_b_gauge=q["H_b"], gamma_b_gauge=q["gamma_b"], omega_b_gauge=q["omega_b"],
             gamma_b_weggel_gauge=q["gamma_b_weggel"])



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



def _max_height(xs, ts, eta, depth, t_dev, t_end, wet_x, toe, T, dx, H0, height_drop):
    """The max-height break point: (ib, it, H_b, drop_ok) or None (module docstring)."""
    in_win = (ts[:, None] >= t_dev[None, :] - 1e-9) & (ts[:, None] <= t_end + 1e-9)
    enough = (t_end - t_dev) >= T - 1e-9
    e_win = np.where(in_win, eta, np.nan)
    with np.errstate(invalid="ignore"), warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN columns
        Hx = np.nanmax(e_win, axis=0) - np.nanmin(e_win, axis=0)
    on_beach = xs >= toe if toe is not None else np.ones(len(xs), bool)
    Hx = np.where(enough & wet_x & on_beach & (np.sum(np.isfinite(e_win), axis=0) >= 2), Hx,
                  np.nan)
    if not np.any(np.isfinite(Hx)):
        return None
    ib = int(np.nanargmax(Hx))
    H_b = float(Hx[ib])
    shoreward = Hx[ib + 1:]
    shoreward = shoreward[np.isfinite(shoreward)]
    drop_ok = bool(len(shoreward) and shoreward.min() <= (1 - height_drop) * H_b
                   and H_b >= 0.1 * (H0 or 0.0)
                   and H_b >= MIN_GAMMA * depth[ib])
    return ib, int(np.nanargmax(e_win[:, ib])), H_b, drop_ok


def _overturn_events(prof, t_dev, t_end, T, dx):
    """Overturns under a crest of a breaking-sized wave: [(t index, region, crest index,
    trough index, in the developed train)]."""
    xs, ts, eta, depth = prof["xs"], prof["t"], prof["eta"], prof["depth"]
    events = []
    for n, ov in enumerate(prof["overturn"]):
        for r in ov["regions"] if ov is not None else ():
            ix = int(np.clip(np.searchsorted(xs, r["x_min"]), 0, len(xs) - 1))
            Lc = _local_wavelength(T, depth[ix], dx)
            ct = _crest_and_trough(xs, eta[n], r["x_min"] - 0.5 * Lc, r["jet_tip_x"], T, depth,
                                   dx)
            if ct is None or not eta[n][ct[0]] > 0:
                continue
            ic, it = ct
            if eta[n][ic] - eta[n][it] < MIN_GAMMA * depth[ic]:
                continue  # an overhang of surface noise in water too deep to break
            if eta[n][ic] < CREST_MIN * (eta[n][ic] - eta[n][it]):
                continue  # foam on the back of a bore or in a trough, not a breaking crest
            developed = ts[n] >= t_dev[ic] - 1e-9 and ts[n] <= t_end + 1e-9
            events.append((n, r, ic, it, developed))
    return events


def wave_windows(t_events, T):
    """Indices of the events of each wave: events (times t_events, sorted) go to the window of
    one period T centred on t_events[0] + k T that holds them; a list per window with events,
    in time order."""
    t = np.asarray(t_events, float)
    if len(t) == 0:
        return []
    k = np.floor((t - t[0]) / T + 0.5).astype(int)
    return [list(np.flatnonzero(k == w)) for w in np.unique(k)]


def _per_wave(prof, dev_events, H0, L0, T, m, definition_of=None):
    """The break point of every developed wave, and their median, mean and spread (module
    docstring): the incipient one, or definition_of(event) (a definition dict, or None where
    the wave has none)."""
    xs, ts, eta, depth = prof["xs"], prof["t"], prof["eta"], prof["depth"]
    ordered = sorted(dev_events, key=lambda e: (e[0], e[1]["x_min"]))
    waves = []
    for members in wave_windows([ts[e[0]] for e in ordered], T):
        n, r, ic, it, _ = event = ordered[members[0]]
        d = (definition_of(event) if definition_of is not None else
             _definition(float(xs[ic]), float(ts[n]), float(eta[n][ic] - eta[n][it]),
                         float(depth[ic]), H0, L0, T, m))
        if d is not None and d.get("x_b") is not None:
            _add_gauge(d, prof, H0, L0, T, m)
            waves.append({k: d[k] for k in ("t_b",) + _WAVE_KEYS})
    out = {"n": len(waves), "per_wave": waves, "mean": None, "std": None, "median": None}
    if waves:
        vals = {k: np.array([w[k] for w in waves if w[k] is not None], float)
                for k in _WAVE_KEYS}
        for stat, f in (("mean", np.mean), ("std", np.std), ("median", np.median)):
            out[stat] = {k: float(f(v)) for k, v in vals.items() if len(v)}
        out["gamma_b_weggel"] = _weggel(out["median"].get("H_b"), T, m)
        out["gamma_b_weggel_gauge"] = _weggel(out["median"].get("H_b_gauge"), T, m)
    return out


def _steep_face(prof, t_dev, wet_x, T, dx, steep_face_deg):
    """The first snapshot of the developed train with a front face steeper than
    steep_face_deg under a crest: (t index, face index, crest index, trough index) or None."""
    xs, ts, eta, depth = prof["xs"], prof["t"], prof["eta"], prof["depth"]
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
                return n, i, ct[0], ct[1]
    return None


def _vertical_face(entries, summary, prof, n, ic, H0, L0, T, m):
    """The ``vertical_face`` break point of the wave that overturns in snapshot n (crest
    xs[ic]; entries: the run's snapshots): front_face.py; null if its face is not seen
    leaning back before."""
    xs, eta, depth = prof["xs"], prof["eta"], prof["depth"]
    dx = float(summary["dx"])

    def crest_at(k, x_from, x_to):
        ct = _crest_and_trough(xs, eta[k], x_from, x_to, T, depth, dx)
        return ct if ct is not None and eta[k][ct[0]] > 0 else None

    v = vertical_instant(entries, lambda e: fluid_positions(load_snapshot(e["path"])),
                         crest_at, n, ic, xs, eta, depth, T, dx, float(summary["h"]),
                         float(summary["still_water_level"]))
    if v is None:
        return _null_definition()
    out = _definition(v["x_b"], v["t_b"], v["H_b"], v["h_b"], H0, L0, T, m)
    out.update({k: v[k] for k in ("lean_before", "lean_after", "t_before", "t_after")})
    return out


def _after_touchdown(prof, events, td, T, dx, jet_min):
    """The splash-up and the second jet after touchdown ``td`` = (t index, region)."""
    xs, ts, eta, depth = prof["xs"], prof["t"], prof["eta"], prof["depth"]
    n_td, first = td
    x_td, t_td = float(first["jet_tip_x"]), float(ts[n_td])
    i_td = int(np.clip(np.searchsorted(xs, x_td), 0, len(xs) - 1))
    half = 0.5 * _local_wavelength(T, depth[i_td], dx)
    near = (xs >= x_td - half) & (xs <= x_td + half)
    after = np.flatnonzero((ts > t_td) & (ts <= t_td + 0.5 * T))
    splash = None
    if len(after) and near.any():
        window = np.where(near[None, :], eta[after], np.nan)
        if np.isfinite(window).any():
            k, i = np.unravel_index(np.nanargmax(window), window.shape)
            splash = {"t": float(ts[after[k]]), "x": float(xs[i]), "eta": float(window[k, i])}
    second = next(({"t": float(ts[n]), "x": float(r["x_min"]), "extent": float(r["extent"]),
                    "closed": bool(r["closed"])}
                   for n, r, *_ in sorted(events, key=lambda e: (e[0], e[1]["x_min"]))
                   if t_td < ts[n] <= t_td + T and r["x_min"] > x_td
                   and r["extent"] >= 0.5 * jet_min), None)
    return splash, second


def _constants(summary):
    """(T, H0, L0, m, xi0) of a run: period, deep-water height, L0, beach slope, xi0."""
    wave = summary.get("wave") or {}
    beach = summary.get("beach") or None
    T = float(wave["T"]) if wave.get("T") else None
    H0 = wave.get("H0") or wave.get("H")
    H0 = float(H0) if H0 else None
    L0 = deep_water_wavelength(T) if T else None
    m = float(beach["slope"]) if beach else None
    xi0 = iribarren(m, H0, L0) if (m and H0 and L0) else None
    return T, H0, L0, m, xi0


def analyze_breaking(run_dir, *, gap_min=None, jet_min_extent=None, steep_face_deg=60.0,
                     height_drop=0.2, min_depth=None, t_window=None, write=True,
                     workers=None):
    """Break point, breaker indices and breaker type of a run; writes summary["breaker"].

    See the module docstring for the definitions and thresholds. Keyword overrides: gap_min
    (0.1 H0), jet_min_extent (H_b/4), steep_face_deg (60), height_drop (0.2), min_depth
    (0.2 H0), t_window ((t0, t1) instead of the developed-train window); workers: processes
    that read the snapshots (default one per core). Returns the dict written (JSON-safe;
    null where a value does not exist).
    """
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    dx = float(summary["dx"])
    T, H0, L0, m, xi0 = _constants(summary)
    H_ref = H0 or 4 * dx
    gap_min = GAP_MIN * H_ref if gap_min is None else float(gap_min)
    min_depth = MIN_DEPTH * H_ref if min_depth is None else float(min_depth)
    result = {"incipient": _null_definition(), "vertical_face": _null_definition(),
              "max_height": _null_definition(),
              "incipient_waves": None, "vertical_face_waves": None,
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
    ev = result["evidence"]
    entries = RunDir(run_dir).snapshot_entries(summary)
    if summary.get("still_water_level") is None or T is None or not entries:
        ev["note"] = "no still-water level, wave period or snapshots"
        return _finish(run_dir, result, write)

    prof = surface_profiles(run_dir, summary, gap_min=gap_min, workers=workers)
    xs, ts, eta, depth = prof["xs"], prof["t"], prof["eta"], prof["depth"]
    if t_window is not None:
        t_dev = np.full(len(xs), float(t_window[0]))
        t_end = float(t_window[1])
    else:
        t_dev = developed_start(xs, depth, summary["wave"], floor=dx)
        t_end = float(ts[-1])
    wet_x = depth >= min_depth
    ev["window"] = {"x_from": float(xs[0]), "x_to": float(xs[-1]),
                    "t_developed_at_x_from": float(t_dev[0]),
                    "t_developed_at_x_to": float(t_dev[-1]), "t_end": t_end}

    mh, drop_ok = _null_definition(), False
    peak = _max_height(xs, ts, eta, depth, t_dev, t_end, wet_x, prof.get("toe"), T, dx, H0,
                       height_drop)
    if peak is not None:
        ib, it, H_b, drop_ok = peak
        ev["H_max"] = {"x": float(xs[ib]), "H": H_b, "height_drop": drop_ok}
        if drop_ok:
            mh = _definition(float(xs[ib]), float(ts[it]), H_b, float(depth[ib]), H0, L0, T, m)

    events = _overturn_events(prof, t_dev, t_end, T, dx)
    dev_events = [e for e in events if e[4]] or events
    steep = _steep_face(prof, t_dev, wet_x, T, dx, steep_face_deg)
    found = {}  # (snapshot, crest): its wave's vertical_face, looked for once per wave

    def vertical_face(n, ic):
        if (n, ic) not in found:
            found[(n, ic)] = _vertical_face(entries, summary, prof, n, ic, H0, L0, T, m)
        return found[(n, ic)]

    inc, vf = _null_definition(), _null_definition()
    if dev_events:
        n, r, ic, it, developed = min(dev_events, key=lambda e: (e[0], e[1]["x_min"]))
        inc = _definition(float(xs[ic]), float(ts[n]), float(eta[n][ic] - eta[n][it]),
                          float(depth[ic]), H0, L0, T, m)
        inc.update(criterion="overturning", developed=bool(developed),
                   jet_tip_x=r["jet_tip_x"], jet_extent=r["extent"], gap=r["gap"])
        vf = vertical_face(n, ic)
    elif steep is not None:
        n, i, ic, it = steep
        inc = _definition(float(xs[ic]), float(ts[n]), float(eta[n][ic] - eta[n][it]),
                          float(depth[ic]), H0, L0, T, m)
        inc.update(criterion="steep_face", developed=True, face_x=float(xs[i]))

    # observed type
    H_b_ref = next((d["H_b"] for d in (inc, mh) if d.get("H_b")), H0 or 4 * dx)
    jet_min = JET_MIN * H_b_ref if jet_min_extent is None else float(jet_min_extent)
    result["thresholds"]["jet_min_extent"] = jet_min
    big = [e for e in dev_events if e[1]["extent"] >= jet_min]
    closed = [e for e in big if e[1]["closed"]]
    splash, second = (_after_touchdown(prof, events, closed[0][:2], T, dx, jet_min)
                      if closed else (None, None))
    ev.update(overturn_events=len(events), developed_overturn_events=sum(e[4] for e in events),
              jet_extent_max=max((e[1]["extent"] for e in dev_events), default=None),
              jet=bool(big), touchdown=bool(closed),
              t_touchdown=float(ts[closed[0][0]]) if closed else None,
              x_touchdown=closed[0][1]["jet_tip_x"] if closed else None,
              splash_up=splash, second_jet=second,
              steep_face=({"t": float(ts[steep[0]]), "x": float(xs[steep[1]])}
                          if steep is not None else None))
    if big:
        result["type_observed"] = "plunging"
    elif dev_events or steep is not None or drop_ok:
        result["type_observed"] = "spilling"
    else:
        result["type_observed"] = "none"
        inc, vf, mh = _null_definition(), _null_definition(), _null_definition()
    for d in (inc, vf, mh):  # how many particle spacings the breaker is tall, and the gauge
        d["H_b_over_dx"] = d["H_b"] / dx if d.get("H_b") else None
        _add_gauge(d, prof, H0, L0, T, m)
    result["incipient"], result["vertical_face"], result["max_height"] = inc, vf, mh
    developed_events = [e for e in events if e[4]]
    result["incipient_waves"] = _per_wave(prof, developed_events, H0, L0, T, m)
    result["vertical_face_waves"] = _per_wave(prof, developed_events, H0, L0, T, m,
                                              lambda e: vertical_face(e[0], e[2]))
    return _finish(run_dir, result, write)


def _finish(run_dir, result, write):
    result = json_safe(result)
    if write:
        RunDir(run_dir).update_summary(breaker=result)
    return result
