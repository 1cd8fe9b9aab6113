"""Run-up: how far up the beach the water reaches, wave by wave and overall, against Hunt's
(1959) formula R / H0 = xi0 as Battjes (1974) wrote it (docs/references.md 3.1).

The shoreline at one snapshot: the fluid fraction phi = sum_j dx^2 W (``surface``) is probed
a height ``PROBE_HEIGHT`` (in units of dx) above the beach, every dx/2 along it; the beach is
the bed polyline of ``surf_profiles.bed_profile``. On the bed only half of a kernel support
lies in the water, so a probe counts as wet where phi >= 1/4 (half the 1/2 of the free
surface). Walking up the beach from the still-water shoreline minus one wave height, which
the swash never uncovers, the shoreline x_s is the end of the run of wet probes, unbroken but
for dry stretches of at most ``GAP`` dx (a thin tongue of one particle layer has such holes):
a drop of spray further up is not run-up. The run-up is R = bed(x_s) - still water level -
R_rest, with R_rest the height of the still water's shoreline once it has settled: the median
over the snapshots of the quiet interval before the first waves come, from half their arrival
time to their arrival (the ramp's front at the linear group velocity, as
``surf_profiles.developed_start`` carries it). The first snapshot is not the rest state: the
initial lattice ends about one spacing below the still-water line (no particle sits closer
than dx/2 to the bed or the surface), and in every beach run the water's edge then slides up
the slope to within a few millimetres of the still-water line in 1-5 s, long before a wave
arrives (case 2 at dx = 0.01 m: -1.2 cm at t = 0, -0.4 to +0.2 cm over 3-5 s, with either form
of the walls' force). A record with fewer than three snapshots in that interval (a run
resumed later, or too short) falls back to the first snapshot, and ``R_rest_window`` says so.

Per wave: the maxima of R(t) at least 0.6 T apart that stand out by a tenth of the largest
(scipy.signal.find_peaks); those after the developed train has reached the still-water
shoreline are the developed waves' (``surf_profiles.developed_start``, with the depth floored
at H0 near the shore: a broken wave runs in as a bore at about sqrt(g H0), not at the group
velocity of the vanishing depth). Overall: the largest
R of the developed waves (of all, if none is developed yet).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.signal import find_peaks

from ..rundir import RunDir, load_snapshot, load_summary
from ..waves.breaker_formulas import iribarren
from ..waves.theory import deep_water_wavelength
from .surf_profiles import bed_profile, developed_start, fluid_positions, shoreline
from .surface import fluid_fraction_at

PROBE_HEIGHT = 0.5  #: probes sit this many dx above the beach (the first particle layer)
WET_ON_BED = 0.25  #: phi of a wet probe on the bed (half a support in the water)
GAP = 1.0  #: dry stretches up to this many dx in a swash tongue do not end it


def shoreline_position(pos, dx, h, bx, by, x_from):
    """x of the shoreline of one snapshot: the end of the unbroken run of wet probes that
    starts at x_from (always under water) and goes up the beach (module docstring)."""
    xs = np.arange(x_from, bx[-1], 0.5 * dx)
    probes = np.column_stack([xs, np.interp(xs, bx, by) + PROBE_HEIGHT * dx])
    wet = np.flatnonzero(fluid_fraction_at(probes, pos, dx, h) >= WET_ON_BED)
    if len(wet) == 0 or wet[0] > 0:
        return float(xs[0])
    breaks = np.flatnonzero(np.diff(wet) > GAP / 0.5 + 1)  # probes are dx/2 apart
    return float(xs[wet[breaks[0]] if len(breaks) else wet[-1]])


def rest_level(t, R, t_first):
    """The settled still water's shoreline height (R above still water, per snapshot time t):
    its median over t_first / 2 <= t <= t_first, before the first waves arrive at t_first;
    returns it and that window, or R at the first snapshot and None with fewer than three
    snapshots there (module docstring)."""
    quiet = (t >= 0.5 * t_first) & (t <= t_first)
    if np.count_nonzero(quiet) >= 3:
        return float(np.median(R[quiet])), [0.5 * t_first, t_first]
    return (float(R[0]) if len(R) else 0.0), None


def analyze_runup(run_dir, write: bool = True) -> dict:
    """The shoreline x_s(t) and run-up R(t) of every snapshot, R per wave and overall, beside
    Hunt's R = xi0 H0; writes summary["runup"] and returns it."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    dx, h = float(summary["dx"]), float(summary["h"])
    swl = float(summary["still_water_level"])
    wave, beach = summary["wave"], summary["beach"]
    T = float(wave["T"])
    H0 = float(wave.get("H0") or wave["H"])
    bx, by = bed_profile(summary)
    x_shore = shoreline(bx, by, swl)
    x_from = x_shore - H0 / float(beach["slope"])  # a wave height below still water
    entries = RunDir(run_dir).snapshot_entries(summary)
    t = np.array([e["t"] for e in entries])
    xs = np.array([shoreline_position(fluid_positions(load_snapshot(e["path"])), dx, h, bx,
                                      by, x_from) for e in entries])
    R = np.interp(xs, bx, by) - swl
    path = np.linspace(bx[0], x_shore, 200)  # the way from the paddle to the shoreline
    t_dev = float(developed_start(path, swl - np.interp(path, bx, by), wave, floor=H0)[-1])
    t_first = t_dev - (float(wave.get("ramp_periods") or 0.0) + 1.0) * T  # the ramp's front
    R_rest, rest_window = rest_level(t, R, t_first)
    R = R - R_rest
    xi0 = iribarren(float(beach["slope"]), H0, deep_water_wavelength(T))
    out = {"method": f"phi >= {WET_ON_BED} at {PROBE_HEIGHT:g} dx above the beach",
           "t": t, "x_shoreline": xs, "R_series": R, "R_rest": R_rest,
           "R_rest_window": rest_window, "R_hunt": xi0 * H0, "xi0": xi0, "H0": H0}
    if len(t) >= 3:
        spacing = max(1, int(math.ceil(0.6 * T / max(np.median(np.diff(t)), 1e-9))))
        peaks, _ = find_peaks(R, distance=spacing, prominence=0.1 * max(R.max(), dx))
        out["per_wave"] = [{"t": float(t[i]), "R": float(R[i]), "x": float(xs[i]),
                            "developed": bool(t[i] >= t_dev)} for i in peaks]
        best = [w for w in out["per_wave"] if w["developed"]] or out["per_wave"]
        if best:
            top = max(best, key=lambda w: w["R"])
            out.update(R=top["R"], x=top["x"], t_R=top["t"], R_over_H0=top["R"] / H0,
                       R_over_R_hunt=top["R"] / (xi0 * H0), developed=top["developed"],
                       t_developed=t_dev)
    if write:
        RunDir(run_dir).update_summary(runup=out)
    return out
