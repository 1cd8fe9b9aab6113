"""The velocity field under the waves, from the particles of a flume run: how large the
orbital velocities are against theory, and how noisy the particles are about them.

Within a window of the flume, x0 <= x < x1, over the snapshots in which the waves there are
developed and not yet disturbed by reflections, the velocities (u, v) of the fluid particles
below the troughs (y < d - H/2 - 2h: clear of the free surface, where linear theory and the
kernel both change character) are fitted by least squares with the velocity field of a
linear progressive wave of free amplitude a and phase phi (docs/references.md 1.2),

    u = a sigma cosh(k y) / sinh(k d) cos(k x - sigma t + phi)
    v = a sigma sinh(k y) / sinh(k d) sin(k x - sigma t + phi)

(y from the bed, k from the dispersion relation at depth d). u and v share a and phi, so the
fit is linear in (a cos phi, a sin phi). Two numbers come out per window:

* ``amplitude_ratio`` = a / (H/2): the orbital velocity against that of the target wave (at
  second order the bound harmonic adds to u only near the surface, above the fitted layer);
* ``noise`` = rms |u_particle - u_fit| / U, U = (H/2) sigma coth(kd) the orbital velocity
  amplitude of the target wave at the still-water level: the scatter of the particles about
  the fitted wave (0 for a perfectly smooth field);

and one number of the particle arrangement, the disorder the noise comes with:

* ``nn_spread`` = std / mean of each fitted particle's distance to its nearest fluid
  neighbour (0 on the initial square lattice; 0.52 for points thrown at random, whose
  nearest-neighbour distance is Rayleigh-distributed, sqrt(4 / pi - 1); a liquid-like SPH
  arrangement lies in between); ``nn_min`` the smallest such distance over dx (clumping).

The time window of a flume window [x0, x1) starts when developed waves reach x1 (the ramp, the
travel at the group velocity and two periods of transients: ``stokes.analysis_window``'s
rule) and ends when waves reflected at the damping zone (or the end wall) reach x1, or at the
last snapshot; ``stokes.reflection_free_end`` gives that time.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.spatial import cKDTree

from ..rundir import RunDir, load_snapshot, load_summary
from ..sph.kinds import Kind
from ..waves.theory import angular_frequency, wavenumber
from .stokes import developed_start, reflection_free_end

MIN_SNAPSHOTS = 4  #: fewest snapshots a window's fit is made from
MIN_PARTICLES = 50  #: fewest particles a snapshot must put in the fitted layer


def fit_orbital_velocity(x, y, t, u, v, k, sigma, d):
    """Least-squares (a, phi, rms residual) of the linear wave velocity field above to
    particle velocities (u, v) at positions (x, y) and times t (arrays of one length)."""
    theta = k * x - sigma * t
    ch = sigma * np.cosh(k * y) / np.sinh(k * d)
    sh = sigma * np.sinh(k * y) / np.sinh(k * d)
    # u = ch (c cos th - s sin th), v = sh (c sin th + s cos th), c = a cos phi, s = a sin phi
    A = np.block([[(ch * np.cos(theta))[:, None], (-ch * np.sin(theta))[:, None]],
                  [(sh * np.sin(theta))[:, None], (sh * np.cos(theta))[:, None]]])
    b = np.concatenate([u, v])
    (c, s), *_ = np.linalg.lstsq(A, b, rcond=None)
    fit = A @ np.array([c, s])
    n = len(u)
    res = np.hypot(b[:n] - fit[:n], b[n:] - fit[n:])
    return math.hypot(c, s), math.atan2(s, c), math.sqrt(np.mean(res**2))


def nearest_neighbour_distances(fluid, chosen):
    """Distance from each point of ``chosen`` (a subset of ``fluid``) to its nearest other
    point of ``fluid``."""
    dist, _ = cKDTree(fluid).query(chosen, k=2)
    return dist[:, 1]


def analyze_velocity_field(run_dir, windows=None) -> dict:
    """Fit the orbital velocities in each 1-m window of a flume run (or the given
    [(x0, x1), ...]); writes summary["velocity_field"] and returns it: per window
    {x, t, n_snapshots, n_samples, amplitude, amplitude_ratio, phase, noise, nn_spread, nn_min}
    or {x, note}."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    wave = summary["wave"]
    T, d, H = float(wave["T"]), float(wave["d"]), float(wave["H"])
    k, sigma = wavenumber(T, d), angular_frequency(T)
    U = 0.5 * H * sigma / math.tanh(k * d)  # orbital velocity amplitude at the surface
    h, dx = float(summary["h"]), float(summary["dx"])
    y_top = d - H / 2 - 2 * h
    if windows is None:
        end = (summary.get("beach") or {}).get("toe") or (summary.get("absorber") or {}).get(
            "start") or float(summary["domain"]["x_max"])
        windows = [(float(x0), float(x0) + 1.0) for x0 in range(1, int(end))]
    entries = RunDir(run_dir).snapshot_entries(summary)
    out = {}
    for x0, x1 in windows:
        t0 = developed_start(x1, wave)
        t1 = min(reflection_free_end(x1, summary), entries[-1]["t"] if entries else 0.0)
        chosen = [e for e in entries if t0 - 1e-9 <= e["t"] <= t1 + 1e-9]
        key = f"{x0:g}-{x1:g} m"
        if len(chosen) < MIN_SNAPSHOTS:
            out[key] = {"x": [x0, x1], "t": [t0, t1], "note": "too few snapshots of "
                        "developed, unreflected waves"}
            continue
        cols = []
        for e in chosen:
            s = load_snapshot(e["path"])
            fluid = s["kind"] == Kind.FLUID
            pos, vel = s["pos"][fluid], s["vel"][fluid]
            sel = (pos[:, 0] >= x0) & (pos[:, 0] < x1) & (pos[:, 1] < y_top)
            if sel.sum() >= MIN_PARTICLES:
                p, w = pos[sel], vel[sel]
                cols.append((p[:, 0], p[:, 1], np.full(sel.sum(), e["t"]), w[:, 0], w[:, 1],
                             nearest_neighbour_distances(pos, p)))
        if len(cols) < MIN_SNAPSHOTS:
            out[key] = {"x": [x0, x1], "t": [t0, t1], "note": "too few particles below "
                        "the troughs"}
            continue
        x, y, t, u, v, nn = (np.concatenate(c) for c in zip(*cols))
        a, phi, rms = fit_orbital_velocity(x, y, t, u, v, k, sigma, d)
        out[key] = {"x": [x0, x1], "t": [t0, t1], "n_snapshots": len(cols),
                    "n_samples": int(len(u)), "amplitude": a, "amplitude_ratio": a / (H / 2),
                    "phase": phi, "rms_residual": rms, "noise": rms / U,
                    "nn_spread": float(nn.std() / nn.mean()), "nn_min": float(nn.min() / dx)}
    RunDir(run_dir).update_summary(velocity_field=out)
    return out
