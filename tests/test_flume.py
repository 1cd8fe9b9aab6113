"""The wave flume: the piston paddle moves as prescribed, and makes waves of its period."""

import numpy as np

from taichi_sph.rundir import load_snapshot, read_gauges
from taichi_sph.waves.wavemaker import PistonWavemaker

# A small flume that runs in about a minute: d = 0.2 m, H = 0.05 m (H/dx = 5), a gauge at
# 2.5 d from the paddle, a damping zone from 1.5 m.
FLUME = ("stokes", "numerics.dx=0.01", "geometry.water_depth=0.2", "geometry.height=0.35",
         "geometry.length=2.5", "wave.H=0.05", "wave.ramp_periods=1.0", "absorber.start=1.5",
         "gauges.x=[0.5, 1.0]", "case.t_end=3.5", "case.snapshot_every=0.5")


def test_paddle_moves_as_prescribed(run_small):
    """Every paddle particle in every snapshot sits at its rest position shifted by the
    wavemaker's X0(t) (eq. 10 with the ramp), to f32 round-off (1e-6 m)."""
    out, summary, cfg = run_small(*FLUME)
    w = summary["wave"]
    motion = PistonWavemaker(w["H"], w["T"], w["d"], ramp_periods=w["ramp_periods"],
                             order=w["order"])
    first = load_snapshot(out / summary["snapshots"][0]["file"])
    paddle0 = first["pos"][first["kind"] == 2]
    assert len(paddle0) > 10 and np.allclose(paddle0[:, 0], 0.0)
    moved = 0.0
    for s in summary["snapshots"][1:]:
        snap = load_snapshot(out / s["file"])
        paddle = snap["pos"][snap["kind"] == 2]
        np.testing.assert_allclose(paddle[:, 0], motion.position(s["t"]), atol=1e-6)
        np.testing.assert_allclose(paddle[:, 1], paddle0[:, 1], atol=1e-6)
        moved = max(moved, abs(motion.position(s["t"])))
    assert moved > 0.5 * motion.amplitude1


def test_still_water_gauge_reads_zero(run_small):
    """Before the first wave arrives the gauges read still water, eta = 0 within dx/4."""
    out, summary, cfg = run_small(*FLUME)
    t, names, eta = read_gauges(out / "gauges.csv")
    assert names == ["g1", "g2"]
    assert np.abs(eta[t < 0.1]).max() < cfg["numerics"]["dx"] / 4


def test_wave_period_matches_paddle(run_small):
    """At a gauge 2.5 d from the paddle the zero up-crossing period equals the paddle period
    T within 3 %: a linear system forced at T answers at T; 3 % allows the gauge's sampling
    (0.01 s = 1.25 % of T at each of the two crossings) and the ramp's transient."""
    out, summary, cfg = run_small(*FLUME)
    t, names, eta = read_gauges(out / "gauges.csv")
    sel = t > 1.0
    e = eta[sel, 0] - eta[sel, 0].mean()
    ts = t[sel]
    up = np.flatnonzero((e[:-1] < 0) & (e[1:] >= 0))
    t_up = ts[up] - e[up] * (ts[up + 1] - ts[up]) / (e[up + 1] - e[up])
    assert len(t_up) >= 3
    T = np.diff(t_up).mean()
    assert abs(T / summary["wave"]["T"] - 1) < 0.03, T
    assert e.max() - e.min() > 0.5 * summary["wave"]["H"]
