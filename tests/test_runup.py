"""The run-up analysis (analysis/runup.py) on synthetic snapshots of a 1/10 beach whose swash
tongue reaches a known height: the shoreline it finds, the run-up per wave and overall, and
Hunt's value beside them. No simulation."""

import math

import numpy as np
import pytest

from taichi_sph.analysis.runup import analyze_runup
from taichi_sph.rundir import RunDir
from taichi_sph.viz.runup_plot import plot_runup
from taichi_sph.waves.theory import deep_water_wavelength

DX, SWL, TOE, M, T, H0 = 0.01, 0.2, 0.3, 0.1, 0.8, 0.05
X_SHORE = TOE + SWL / M  # 2.3 m
A_RUN = [0.02, 0.035, 0.045, 0.04]  # run-up height of each wave above still water [m]


def bed(x):
    return np.maximum(0.0, M * (x - TOE))


def particles(x_tip):
    """Water at rest up to the still-water line, and a one-layer tongue on the beach (its
    particles dx/2 above the bed, dx apart along it) up to x_tip; nothing closer than dx/2
    to the bed, as the solver places them."""
    cols = []
    for x in np.arange(DX / 2, x_tip, DX):
        b = bed(x)
        ys = np.arange(b + DX / 2, SWL - DX / 2 + 1e-9, DX)
        cols.append(np.column_stack([np.full(len(ys), x), ys]) if len(ys)
                    else np.array([[x, b + DX / 2]]))
    return np.concatenate(cols)


SETTLE = 1.0  # [s] the still water's edge rises from one spacing below still water to it


def make_run(path, t_from=0.0):
    """Snapshots every 0.05 s from t_from; the still water's edge starts DX below still
    water (the solver's lattice) and slides up to it by t = SETTLE; wave n's tongue rises to
    A_RUN[n] above still water at t = 6 + n T and falls back, x_tip following
    bed(x_tip) = SWL + A sin^2 (within a wave)."""
    rd = RunDir(path)
    rd.create()
    top = [TOE + 0.4 / M, 0.4]
    snaps = []
    times = np.round(np.arange(t_from, 6.0 + len(A_RUN) * T, 0.05), 10)
    for i, t in enumerate(times):
        n = int((t - 6.0 + T / 2) // T)
        rise = -DX * max(0.0, 1.0 - t / SETTLE)
        if t >= 6.0 - T / 2 and n < len(A_RUN):
            rise = A_RUN[n] * math.cos(math.pi * (t - 6.0 - n * T) / T) ** 2
        pos = particles(TOE + (SWL + rise) / M)
        state = {"pos": pos, "vel": np.zeros_like(pos), "rho": np.full(len(pos), 1000.0),
                 "p": np.zeros(len(pos)), "kind": np.zeros(len(pos), int)}
        snaps.append({"index": i, "t": float(t), "file": rd.write_snapshot(i, t, state)})
    rd.write_summary({
        "case": "synthetic", "dx": DX, "h": 1.3 * DX, "still_water_level": SWL,
        "beach": {"toe": TOE, "slope": M}, "snapshots": snaps,
        "walls": [{"name": "bed and beach", "points": [[-0.1, 0.0], [TOE, 0.0], top],
                   "moving": False}],
        "domain": {"x_min": -0.1, "x_max": top[0], "y_min": -0.05, "y_max": 0.6},
        "wave": {"H": H0, "H0": H0, "T": T, "d": SWL, "ramp_periods": 0.0}})
    return rd


@pytest.fixture(scope="module")
def runup(tmp_path_factory):
    path = tmp_path_factory.mktemp("runup")
    make_run(path)
    return path, analyze_runup(path)


TIP = 1.5 * DX * M + 1e-9  # probes are dx/2 apart along the beach and the tip particle's
# own support reaches dx/2 beyond it: a shoreline height is known to dx M + dx/2 M = 1.5 mm


def test_shoreline_follows_the_tongue(runup):
    """The shoreline found is the tongue's tip: its height above the settled still water
    equals the tongue's within TIP; the rest level is the settled water's (the quiet interval
    lies after the edge has risen and before the first wave), not the first snapshot's, whose
    edge lies one spacing lower."""
    _, r = runup
    t, R = np.asarray(r["t"]), np.asarray(r["R_series"])
    t0, t1 = r["R_rest_window"]
    assert SETTLE < t0 < t1 < 6.0 - T / 2
    assert abs(r["R_rest"]) < TIP and R[0] == pytest.approx(-DX, abs=TIP)
    peaks = [R[np.argmin(abs(t - (6.0 + n * T)))] for n in range(len(A_RUN))]
    np.testing.assert_allclose(peaks, A_RUN, atol=TIP)


def test_rest_level_falls_back_to_the_first_snapshot(tmp_path):
    """A record that starts after the quiet interval (a run resumed at 4 s) has no settled
    water to measure: the rest level is its first snapshot's, and the summary says so."""
    make_run(tmp_path, t_from=4.0)
    r = analyze_runup(tmp_path, write=False)
    assert r["R_rest_window"] is None and r["R_series"][0] == 0.0


def test_runup_per_wave_and_overall(runup):
    """One maximum per wave, at its time (to the snapshot spacing), and the overall run-up is
    the largest, 4.5 cm at the third wave, with Hunt's R = xi0 H0 beside it (exact)."""
    _, r = runup
    waves = r["per_wave"]
    assert [round(w["t"], 2) for w in waves] == [6.0 + n * T for n in range(len(A_RUN))]
    assert r["R"] == pytest.approx(max(A_RUN), abs=TIP)
    assert r["t_R"] == pytest.approx(6.0 + 2 * T)
    xi0 = M / math.sqrt(H0 / deep_water_wavelength(T))
    assert r["R_hunt"] == pytest.approx(xi0 * H0, rel=1e-12)
    assert r["R_over_R_hunt"] == pytest.approx(r["R"] / (xi0 * H0), rel=1e-12)


def test_runup_plot(runup):
    """runup.png is written: a PNG of some size."""
    path, _ = runup
    data = plot_runup(path).read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000
