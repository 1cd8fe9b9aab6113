"""Wave statistics at every gauge of a wave run: zero up-crossing heights and periods, the
mean water level and the mean crest and trough, from a run directory.

The physical quantities: how high and how long the waves are at each gauge (shoaling over a
beach raises H, breaking lowers it), and where the mean water surface stands against still
water, the set-down seaward of the break point and the set-up shoreward of it that the
radiation stress of the waves drives (Longuet-Higgins & Stewart 1964). Reads only the run
directory (docs/run_directory.md): summary.json (wave, gauges, still_water_level, walls,
beach) and gauges.csv; the result goes into summary.json's ``wave_statistics``.

Window (``stokes.analysis_window``, the same rule as the Stokes check): from the time the
developed waves reach the gauge, ramp_periods T + x / c_g + 2 T with c_g the linear group
velocity at the paddle depth d, to the last sample, trimmed to a whole number of periods (the
last ones); fewer than 2 (``stokes.MIN_PERIODS``) give a note instead of numbers. Over a beach
the waves slow down only near the shoreline, within the 2 T allowed for transients.

Dry samples. A gauge over a beach goes dry (NaN in gauges.csv) when a trough uncovers the
bed. ``dry_fraction`` is the fraction of the window's samples that are dry. With more than
half dry (``MOSTLY_DRY``) the record says too little about the waves and the statistics are
left out (a note). Otherwise a dry sample is taken to have its water surface at the bed, the
lowest it can be (eta = bed(x) - still-water level, ``surf_profiles.bed_profile``; the usual
convention for the mean water level in a swash zone): the troughs of such waves are the bed,
and the mean level includes the dry times.

Statistics of the filled window record eta(t):

    mean_level  = (1 / (t_b - t_a)) integral eta dt   (trapezoidal rule over the samples, exact
                  for a periodic record sampled evenly over whole periods); set-up if > 0,
    zero up-crossing waves of eta - mean_level (``stokes.zero_upcrossing_extremes``, with the
    Stokes check's hysteresis of 0.1 x the fitted 1st-harmonic amplitude): per wave the
    period (the up-crossings' spacing), the crest (max) and the trough (min), the height
    crest - trough; reported n_waves, H_mean, H_max, T_mean and the mean crest and trough
    elevation above still water (crest_mean, trough_mean, the mean level added back).

For a 2nd-order Stokes wave, eta = (H/2) cos theta + a2 cos 2 theta, this gives mean_level 0,
H_mean = H, T_mean = T, crest_mean = H/2 + a2 and trough_mean = -H/2 + a2 (a2 < H/8).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..rundir import RunDir, json_safe, load_summary, read_gauges
from ..waves.theory import angular_frequency
from .stokes import (
    HYSTERESIS,
    MIN_PERIODS,
    analysis_window,
    fit_harmonics,
    zero_upcrossing_extremes,
)
from .surf_profiles import bed_profile

#: Above this fraction of dry samples in the window the statistics are left out.
MOSTLY_DRY = 0.5


def time_mean(t, eta):
    """Trapezoidal time mean of eta(t) [m] over [t[0], t[-1]] [s]."""
    t = np.asarray(t, float)
    eta = np.asarray(eta, float)
    if len(t) < 2 or t[-1] <= t[0]:
        return float(np.mean(eta)) if len(eta) else math.nan
    return float(np.sum(0.5 * (eta[1:] + eta[:-1]) * np.diff(t)) / (t[-1] - t[0]))


def record_statistics(t, eta, T, eta_bed=None):
    """Statistics of one window record eta(t) [m] of waves of period T [s].

    eta_bed [m above still water]: the bed at the gauge, the surface of a dry (NaN) sample;
    None leaves dry samples out of the mean and the waves. Returns {n_waves, H_mean, H_max,
    T_mean, mean_level, crest_mean, trough_mean, dry_fraction} in m, s (module docstring), or
    {dry_fraction, note} for a mostly dry record.
    """
    t = np.asarray(t, float)
    eta = np.asarray(eta, float)
    dry = ~np.isfinite(eta)
    dry_fraction = float(dry.mean()) if len(eta) else 1.0
    if dry_fraction > MOSTLY_DRY:
        return {"dry_fraction": dry_fraction,
                "note": f"mostly dry: {100 * dry_fraction:.0f} % of the window's samples"}
    if eta_bed is not None:
        eta = np.where(dry, float(eta_bed), eta)
    else:
        t, eta = t[~dry], eta[~dry]
    mean_level = time_mean(t, eta)
    A1 = fit_harmonics(t, eta, angular_frequency(T))[1]
    crests, troughs, periods = zero_upcrossing_extremes(t, eta - mean_level,
                                                        threshold=HYSTERESIS * A1)
    out = {"n_waves": len(periods), "H_mean": math.nan, "H_max": math.nan,
           "T_mean": math.nan, "mean_level": mean_level, "crest_mean": math.nan,
           "trough_mean": math.nan, "dry_fraction": dry_fraction}
    if len(periods):
        heights = crests - troughs
        out.update(H_mean=float(np.mean(heights)), H_max=float(np.max(heights)),
                   T_mean=float(np.mean(periods)),
                   crest_mean=float(np.mean(crests)) + mean_level,
                   trough_mean=float(np.mean(troughs)) + mean_level)
    else:
        out["note"] = "no whole zero up-crossing wave in the window"
    return out


def analyze_wave_statistics(run_dir) -> dict:
    """Wave statistics at every gauge of a wave run; write summary "wave_statistics".

    Reads summary.json (wave, gauges, still_water_level, walls, beach) and gauges.csv.
    Returns the ``wave_statistics`` dict stored in summary.json: per gauge name {x, window,
    n_waves, H_mean, H_max, T_mean, mean_level, crest_mean, trough_mean, dry_fraction} in m, s
    (and eta_bed [m], the level dry samples were given, when there were any), or {x, note}
    (with window and dry_fraction when known) where there are no statistics. Raises
    ValueError for a run without waves.
    """
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    wave = summary.get("wave")
    if not wave:
        raise ValueError(f"{run_dir}: summary.json has no 'wave': not a wave run")
    T = float(wave["T"])
    swl = summary.get("still_water_level")
    swl = float(wave["d"] if swl is None else swl)
    bx, by = bed_profile(summary)
    t, names, eta = read_gauges(run_dir / "gauges.csv")
    column = {name: i for i, name in enumerate(names)}
    t_last = float(t[-1]) if len(t) else 0.0
    stats = {}
    for g in summary.get("gauges", []):
        name, x = g["name"], float(g["x"])
        if name not in column:
            stats[name] = {"x": x, "note": "not in gauges.csv"}
            continue
        t0, t1, n = analysis_window(x, wave, t_last)
        if n < MIN_PERIODS:
            stats[name] = {"x": x, "note": "window too short"}
            continue
        inside = (t >= t0 - 1e-6 * T) & (t <= t1 + 1e-6 * T)
        e = eta[inside, column[name]]
        eta_bed = float(np.interp(x, bx, by)) - swl
        res = {"x": x, "window": [t0, t1]} | record_statistics(t[inside], e, T, eta_bed)
        if not np.all(np.isfinite(e)) and "n_waves" in res:
            res["eta_bed"] = eta_bed
        stats[name] = res
    stats = json_safe(stats)
    RunDir(run_dir).update_summary(wave_statistics=stats)
    return stats
