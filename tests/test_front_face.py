"""The front face's lean and the instant it turns vertical (analysis/front_face.py) on
synthetic particle sets, no simulation.

A wave is a lattice of particles (spacing dx = 0.01 m, centres dx/2 inside the water's edge, so
the kernel surface phi = 1/2 follows the edge) under a flat crest 0.3 m high that ends at a
straight front face, inclined at theta from the horizontal, down to a flat trough at 0.2 m:
theta < 90 deg leans back as a wave's front does, theta > 90 deg hangs over. The face's
position is read where phi crosses 1/2 along a grid row; for a staircase lattice that reading
is off the straight face by up to dx/4 each, so a lean (the difference of two readings) is
good to dx/2, the tolerance used below.
"""

import math

import numpy as np
import pytest

from taichi_sph.analysis.front_face import LEAN_SPAN, face_lean, vertical_instant

DX = 0.01
H = 1.3 * DX
CREST, TROUGH = 0.30, 0.20


def wave(theta_deg, x_face_top=0.5):
    """Particles of the wave whose face meets the crest at x_face_top (module docstring)."""
    cot = 1.0 / math.tan(math.radians(theta_deg))
    xs = np.arange(DX / 2, 1.0, DX)
    ys = np.arange(DX / 2, CREST, DX)
    X, Y = np.meshgrid(xs, ys)
    face = x_face_top + (CREST - Y) * cot  # the face's x at each height
    wet = (Y < TROUGH) | (face > X)
    return np.column_stack([X[wet], Y[wet]])


def lean(theta_deg):
    return face_lean(wave(theta_deg), DX, H, 0.4, CREST, TROUGH, 0.8)


def test_lean_follows_the_face_angle():
    """A straight face's lean over levels at least H/8 apart: for theta < 90 deg the largest
    is at the smallest separation, -(H/8 rounded up to the dx/2 grid) cot theta (60 deg:
    -0.0087 m), within dx/2; vertical, 0 within dx/2; for theta > 90 deg the face's whole
    height read times -cot theta: the levels from the trough + H/4 to the crest span 0.07 m,
    of which the kernel rounds off the top corner, where the crest's free surface is within
    2h (0.026 m), so 120 deg gives between (0.07 - 2h) and 0.07 m times 0.577."""
    span = math.ceil(LEAN_SPAN * (CREST - TROUGH) / (DX / 2) - 1e-9) * DX / 2
    assert lean(60) == pytest.approx(-span / math.tan(math.radians(60)), abs=DX / 2)
    assert abs(lean(90)) <= DX / 2
    height = CREST - 0.5 * DX / 2 - (TROUGH + 0.25 * (CREST - TROUGH))
    cot = -1.0 / math.tan(math.radians(120))
    assert (height - 2 * H) * cot <= lean(120) <= height * cot


def _instant(thetas, x_tops):
    """vertical_instant over snapshots 0.02 s apart whose faces stand at thetas, the crest
    at x_top - 0.1 m; the overturn is the last snapshot."""
    xs = np.arange(0.0, 1.0, DX)
    ts = 6.0 + 0.02 * np.arange(len(thetas))
    entries = [{"t": float(t), "pos": wave(th, xt)} for t, th, xt in zip(ts, thetas, x_tops)]
    eta = np.full((len(ts), len(xs)), TROUGH - 0.2)
    crest_of = [int(round((xt - 0.1) / DX)) for xt in x_tops]
    for k, ic in enumerate(crest_of):
        eta[k, ic] = CREST - 0.2
    depth = np.full(len(xs), 0.2)

    def crest_at(k, x_from, x_to):
        return (crest_of[k], 0) if x_from - 1e-9 <= xs[crest_of[k]] <= x_to + 1e-9 else None

    v = vertical_instant(entries, lambda e: e["pos"], crest_at, len(ts) - 1, crest_of[-1], xs,
                         eta, depth, 0.8, DX, H, 0.2)
    return v, ts


def test_vertical_instant_between_leaning_back_and_overhanging():
    """Faces at 60, 75, 105 and 120 deg, the crest advancing 2 cm a snapshot: the face turns
    vertical between the 75 and the 105 deg snapshots (the last that leans back, the first
    that hangs over), and the crest's place there lies between theirs; H_b is the crest
    minus the trough of the profile (0.1 m in every snapshot, exactly)."""
    v, ts = _instant([60, 75, 105, 120], [0.50, 0.52, 0.54, 0.56])
    assert v is not None
    assert v["t_before"] == pytest.approx(ts[1]) and v["t_after"] == pytest.approx(ts[2])
    assert ts[1] < v["t_b"] < ts[2]
    assert 0.42 - 1e-9 <= v["x_b"] <= 0.44 + 1e-9
    assert v["H_b"] == pytest.approx(CREST - TROUGH, abs=1e-12)
    assert v["lean_before"] < 0 <= v["lean_after"]


def test_vertical_face_found_at_its_snapshot():
    """A face that stands vertical in one snapshot (60, 90, 120 deg): the instant found is that
    snapshot's within a quarter of the interval between snapshots. Its lean is 0 to dx/2,
    small against the 60 and 120 deg faces' -0.009 and +0.040 m, so the interpolation
    either side of it lands near it (at most 0.2 of the interval away for the worst
    reading within dx/2)."""
    v, ts = _instant([60, 90, 120], [0.50, 0.52, 0.54])
    assert v is not None
    assert abs(v["t_b"] - ts[1]) <= 0.25 * (ts[1] - ts[0])


def test_no_vertical_instant_without_a_face_leaning_back():
    """If every snapshot within a quarter period before the overturn already hangs over,
    the instant is not known: None, and the breaker analysis leaves vertical_face null."""
    v, _ = _instant([105, 110, 120], [0.50, 0.52, 0.54])
    assert v is None
