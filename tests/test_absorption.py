"""The absorbing paddle (waves/absorption.py): its correction against the piston's linear
transfer, without Taichi; then a short run of a closed flume with it (no leak, stable)."""

import math

import numpy as np
import pytest

from taichi_sph.waves.absorption import AbsorbingPaddle
from taichi_sph.waves.wavemaker import PistonWavemaker

DT = 0.01  # the gauges' sampling interval, at which the paddle gets its measurements


def paddle(t_learn=(3.2, 7.2)):
    return AbsorbingPaddle(PistonWavemaker(0.08, 0.8, 0.4, ramp_periods=3.0), t_learn, DT)


def made_here(t):
    """What the paddle's own waves look like 2h in front of it (any periodic signal)."""
    s = 2 * math.pi / 0.8
    return 0.037 * np.cos(s * t - 0.2) + 0.004 * np.cos(2 * s * t + 0.5)


def test_no_correction_before_it_has_learned():
    """Up to the end of the learning window the paddle moves exactly as its target."""
    p = paddle()
    for t in np.arange(0.0, 7.2, DT):
        p.feedback(t, made_here(t) + 0.01)
        for tq in (t, t + 0.3 * DT):
            assert p.position(tq) == pytest.approx(p.target.position(tq), abs=1e-15)
            assert p.velocity(tq) == pytest.approx(p.target.velocity(tq), abs=1e-15)
    assert p.learned


def test_correction_cancels_a_returning_wave():
    """After learning, a returning wave eta_R = a cos(sigma t + phi) on top of the learned
    signal (and a 3 mm set-down, which must not move the paddle) makes the paddle add
    U_c = -(sigma / m1) eta_R: the piston's transfer for a wave it sends out, so the sum
    cancels the reflection of eta_R. After 10 periods the velocity it applies once the
    one-sample hold is over matches that within 5 % of its amplitude: the drift term
    -X_c / (5 T), with X_c of amplitude a / m1, adds 1 / (5 sigma T) = 1 / (10 pi) = 3.2 % of
    it. The accumulated displacement stays within twice its amplitude a / m1, plus 10 %:
    starting at an arbitrary phase offsets the integral of U_c by up to a / m1, which the
    drift term then pulls back."""
    p = paddle()
    s, a = 2 * math.pi / 0.8, 0.01
    for t in np.arange(0.0, 7.2, DT):
        p.feedback(t, made_here(t))
    ts = np.arange(7.2, 16.0, DT)
    got, X = [], []
    for t in ts:
        p.feedback(t, made_here(t) + a * math.cos(s * t + 0.7) - 0.003)
        got.append(p.velocity(t + DT) - p.target.velocity(t + DT))  # once the hold is over
        X.append(p.position(t) - p.target.position(t))
    amplitude = p.target.sigma / p.target.m1 * a
    late = ts > 15.2
    want = -amplitude * np.cos(s * ts + 0.7)
    assert np.abs(np.array(got)[late] - want[late]).max() < 0.05 * amplitude
    assert np.abs(X).max() < 2.2 * a / p.target.m1


def test_state_round_trip():
    """A checkpoint of the correction restores it exactly: a resumed run goes on as if it had
    never stopped."""
    p, q = paddle(), paddle()
    s = 2 * math.pi / 0.8
    for t in np.arange(0.0, 9.0, DT):
        p.feedback(t, made_here(t) + (0.01 * math.cos(s * t) if t > 7.2 else 0.0))
    q.restore(p.state())
    for t in (9.0, 9.003, 9.011):
        assert q.position(t) == p.position(t) and q.velocity(t) == p.velocity(t)
        assert q.acceleration(t) == p.acceleration(t)


# A closed flume 1.1 m long (d = 0.25 m, H = 0.05 m, T = 0.8 s, dx = 0.01 m) with the absorbing
# paddle: it learns from 1.6 s until the wall's reflection comes back at 3.5 s and corrects
# from a period later; run to 5 s.
CLOSED = ("reflecting_wall", "numerics.dx=0.01", "geometry.water_depth=0.25",
          "geometry.height=0.4", "geometry.length=1.1", "wave.H=0.05", "wave.ramp_periods=1.0",
          "gauges.x=[0.3, 0.5, 0.7]", "reflection.gauges=[]", "case.t_end=5.0",
          "case.snapshot_every=0.5")


def test_correction_meets_the_wave_at_the_paddle():
    """Measured s = 0.064 m in front of the paddle (2h at dx = 0.016 m), a returning wave
    passes there s / c = 0.052 s (k s = 0.41 rad) before it reaches the paddle: the velocity
    the paddle adds is -(sigma / m1) eta_R delayed by s / c, within 5 % of its amplitude after
    10 periods (the drift term's 3.2 %, previous test), and not the undelayed one, which is
    2 sin(0.41 / 2) = 41 % of the amplitude away."""
    p = AbsorbingPaddle(PistonWavemaker(0.08, 0.8, 0.4, ramp_periods=3.0), (3.2, 7.2), DT,
                        ahead=0.064)
    delay = 0.064 * p.target.k / p.target.sigma
    assert delay == pytest.approx(0.0518, abs=5e-4)
    s, a = 2 * math.pi / 0.8, 0.01
    for t in np.arange(0.0, 7.2 + 0.5 * DT, DT):  # the learning window, its end included
        p.feedback(t, made_here(t))
    ts = np.arange(7.2 + DT, 16.0, DT)
    got = []
    for t in ts:
        p.feedback(t, made_here(t) + a * math.cos(s * t + 0.7))
        got.append(p.velocity(t + DT) - p.target.velocity(t + DT))
    amplitude = p.target.sigma / p.target.m1 * a
    late = ts > 15.2
    delayed = -amplitude * np.cos(s * (ts - delay) + 0.7)
    at_once = -amplitude * np.cos(s * ts + 0.7)
    assert np.abs(np.array(got)[late] - delayed[late]).max() < 0.05 * amplitude
    assert np.abs(np.array(got)[late] - at_once[late]).max() > 0.3 * amplitude


def test_absorbing_paddle_in_a_closed_flume(run_small):
    """With the correction on, the run stays healthy (no particle through the paddle or the
    walls, no NaN: the health check would have stopped it), and the paddle has moved off its
    target path by a fraction of its stroke to absorb the returning waves: more than 1 %
    of the stroke (it acts) and less than the stroke (it is not running away)."""
    out, summary, cfg = run_small(*CLOSED)
    assert summary["status"] == "completed" and summary["fluid_particles_lost"] == 0
    from taichi_sph.rundir import read_gauges
    from taichi_sph.waves.wavemaker import PistonWavemaker as P

    t, _, rec = read_gauges(out / "paddle.csv")
    w = summary["wave"]
    target = P(w["H"], w["T"], w["d"], ramp_periods=w["ramp_periods"], order=w["order"])
    off = np.abs(rec[:, 0] - target.position(t))
    learn_end = w["learning_window"][1]
    assert off[t <= learn_end].max() < 1e-6
    assert 0.01 * w["stroke"] < off[t > learn_end].max() < w["stroke"]
