"""When a breaker's front face turns vertical: the break point as Smith & Kraus (1990) define
it (docs/references.md 2.7, as recalled: where the crest's front face first becomes vertical).

Plain numpy. The overturn that ``breaking.py`` calls incipient is seen only once a jet stands
over an air gap of 0.1 H0; on a steep beach the crest has by then run several centimetres
shoreward of where its face first stood vertical, into water a centimetre shallower (on a 1/5
slope 5 cm of travel is 1 cm of depth, 10-15 % of h_b). This module goes back from that
overturn, snapshot by snapshot, to the instant the face turned vertical.

The face's **lean**: on a fluid-fraction grid (spacing dx/2, ``surface.fluid_fraction``)
around the crest, at each level from the trough + H/4 up to the crest, the face is where
phi first falls below 1/2 shoreward of the crest column (interpolated between grid points).
The lean is the largest amount by which the face at one level stands shoreward of the face at
a level at least H/8 lower: negative while the face leans back as a wave's front does, zero
when some stretch of it H/8 tall is vertical, positive once its upper part hangs over
its lower part. The face turns vertical between the last snapshot whose lean is negative and
the next; the time, the crest's place and height are interpolated linearly in the lean
between the two.
"""

from __future__ import annotations

import math

import numpy as np

from ..waves.theory import wavelength
from .surface import fluid_fraction

FACE_FROM = 0.25  #: the face is read from the trough + this many H up to the crest
LEAN_SPAN = 0.125  #: levels compared are at least this many H apart (a face H/8 tall)
LOOK_BACK = 0.25  #: how far back from the overturn to look for the face leaning back [T]


def face_lean(pos, dx, h, x_crest, crest_y, trough_y, x_to):
    """Lean [m] of the front face shoreward of a crest at x_crest (module docstring).

    pos: fluid particle positions (N, 2) [m]; dx, h [m]; crest_y, trough_y: heights of the
    crest and of the trough of its wave [m]; x_to: the face is looked for up to here [m].
    NaN where fewer than two levels of the face are found.
    """
    sp = 0.5 * dx
    H = crest_y - trough_y
    xs = np.arange(x_crest - 2 * sp, x_to + 0.5 * sp, sp)
    ys = np.arange(trough_y + FACE_FROM * H, crest_y - 0.5 * sp, sp)
    if len(xs) < 4 or len(ys) < 2:
        return math.nan
    near = ((pos[:, 0] > xs[0] - 2 * h) & (pos[:, 0] < xs[-1] + 2 * h)
            & (pos[:, 1] > ys[0] - 2 * h) & (pos[:, 1] < ys[-1] + 2 * h))
    phi = fluid_fraction(pos[near], dx, h, xs, ys)
    ic = 2  # the crest's column
    x_face = np.full(len(ys), np.nan)
    for k in range(len(ys)):
        dry = np.flatnonzero(phi[k, ic:] < 0.5)
        if len(dry) == 0 or dry[0] == 0:
            continue
        j = ic + int(dry[0])
        a, b = phi[k, j - 1], phi[k, j]
        x_face[k] = xs[j - 1] + (a - 0.5) / (a - b) * sp
    span = max(1, math.ceil(LEAN_SPAN * H / sp - 1e-9))
    leans = [np.nanmax(x_face[k + span:]) - x_face[k] for k in range(len(ys) - span)
             if np.isfinite(x_face[k]) and np.isfinite(x_face[k + span:]).any()]
    return float(max(leans)) if leans else math.nan


def vertical_instant(entries, load, crest_at, n, ic, xs, eta, depth, T, dx, h, swl):
    """The instant the face of the wave that overturns in snapshot n (crest at xs[ic]) turned
    vertical, or None if no snapshot within LOOK_BACK T before n shows it leaning back.

    entries: the snapshots as ``[{t, path}]`` in the order of eta's rows; load(entry): its
    fluid positions; crest_at(k, x_from, x_to): (crest index, trough index) of snapshot k's
    profile eta[k] between x_from and x_to, or None. Returns {t_b, x_b, H_b, h_b, lean_before,
    lean_after, t_before, t_after}: t_b, x_b (the crest) and H_b (crest - trough of the
    profile) interpolated linearly in the lean between the two snapshots that bracket lean 0,
    h_b the still-water depth at x_b.
    """
    def measure(k, i_c, i_t):
        crest_y, trough_y = swl + eta[k][i_c], swl + eta[k][i_t]
        x_to = xs[i_c] + 2.0 * (crest_y - trough_y)
        return face_lean(load(entries[k]), dx, h, float(xs[i_c]), crest_y, trough_y, x_to)

    ct = crest_at(n, xs[ic] - 2 * dx, xs[ic] + 2 * dx)
    if ct is None:
        return None
    after = (n, *ct, measure(n, *ct))  # the earliest snapshot seen whose face is vertical
    if not after[3] >= 0:
        return None
    k = n - 1
    while k >= 0 and entries[n]["t"] - entries[k]["t"] <= LOOK_BACK * T + 1e-9:
        x_prev = xs[after[1]]  # a step back, the crest is at most a quarter wave seaward
        ct = crest_at(k, x_prev - 0.25 * wavelength(T, max(depth[after[1]], dx)),
                      x_prev + 2 * dx)
        if ct is None:
            return None
        lean = measure(k, *ct)
        if lean < 0:
            break
        if lean >= 0:  # NaN: the face not found in this snapshot, look further back
            after = (k, *ct, lean)
        k -= 1
    else:
        return None
    before = (k, *ct, lean)
    f = before[3] / (before[3] - after[3])

    def lerp(a, b):
        return float(a + f * (b - a))

    x_b = lerp(xs[before[1]], xs[after[1]])
    H = [eta[s][i_c] - eta[s][i_t] for s, i_c, i_t, _ in (before, after)]
    return {"t_b": lerp(entries[k]["t"], entries[after[0]]["t"]), "x_b": x_b,
            "H_b": lerp(*H), "h_b": float(np.interp(x_b, xs, depth)),
            "lean_before": float(before[3]), "lean_after": float(after[3]),
            "t_before": float(entries[k]["t"]), "t_after": float(entries[after[0]]["t"])}
