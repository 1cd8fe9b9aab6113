"""The absorbing paddle (waves/absorption.py): its correction against the piston's linear
transfer, without Taichi; then a short run of a closed flume with it (no leak, stable)."""

import math

import numpy as np
import pytest

from taichi_sph.waves.absorption import AbsorbingPaddle
from taichi_sph.waves.theory import piston_evanescent_gain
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


def in_front_of_the_paddle(p, s_gauge, t_end, a=0.01, phi=0.7, set_down=0.003, b=0.0):
    """The paddle p in a linear model of the water in front of it, fed back as in a run.

    A returning wave eta_in(0, t) = a cos(sigma t + phi) comes in; the paddle, a wall that
    also moves by its correction (X_c, U_c), sends back the residual R(0, t) = eta_in(0, t) +
    (m1 / sigma) U_c(t) (its linear transfer, docs/references.md 1.3), which would be 0 for a
    perfect absorber. At the measuring point s_gauge the paddle sees its own learned waves,
    the returning wave s / c before it reaches the paddle, the residual s / c after it left,
    the evanescent modes of its correction G(s) X_c (docs/references.md 1.5), a set-down and
    a second harmonic b cos(2 sigma t) bound to neither wave (as incident and reflected waves
    make together). Returns the times after learning and the residual R(0, t) there."""
    tg = p.target
    c = tg.sigma / tg.k
    G = piston_evanescent_gain(tg.T, tg.d, s_gauge)
    for t in np.arange(0.0, p.t_learn[1] + 0.5 * DT, DT):
        p.feedback(t, made_here(t))
    ts = np.arange(p.t_learn[1] + DT, t_end, DT)
    eta_in = a * np.cos(tg.sigma * ts + phi)
    R = []
    for i, t in enumerate(ts):
        R_s = np.interp(t - s_gauge / c, ts[:i], R) if i else 0.0
        eta_in_s = a * math.cos(tg.sigma * (t + s_gauge / c) + phi)
        X_c = p.position(t) - tg.position(t)
        p.feedback(t, made_here(t) + eta_in_s + R_s + G * X_c - set_down
                   + b * math.cos(2.0 * tg.sigma * t))
        U_c = p.velocity(t) - tg.velocity(t)
        R.append(eta_in[i] + tg.m1 / tg.sigma * U_c)
    return ts, np.array(R)


def residual_amplitude(ts, R, t_from, harmonic=1):
    """Amplitude [m] of the first (or another) harmonic of R over t >= t_from."""
    late = ts >= t_from
    return 2.0 * abs(np.mean(R[late] * np.exp(1j * harmonic * 2 * math.pi / 0.8 * ts[late])))


def test_correction_cancels_a_returning_wave():
    """After learning, a returning wave of amplitude a at the paddle (with a 3 mm set-down,
    which must not move the paddle) is absorbed: after 10 periods less than 5 % of it goes
    back into the flume. In this loop the residual is half the drift term -X_c / (5 T), which
    is 1 / (5 sigma T) = 1 / (10 pi) = 3.2 % of the correction. The paddle's accumulated
    displacement stays within twice the amplitude a / m1 of the correction, plus 10 %:
    starting at an arbitrary phase offsets the integral of U_c by up to a / m1, which the
    drift term then pulls back."""
    p, a = paddle(), 0.01
    ts, R = in_front_of_the_paddle(p, 0.0, 16.0, a=a)
    assert residual_amplitude(ts, R, 15.2) < 0.05 * a
    X = [p.position(t) - p.target.position(t) for t in ts[-80:]]
    assert np.abs(X).max() < 2.2 * a / p.target.m1


def test_correction_ignores_a_second_harmonic():
    """A second harmonic at the measuring point that belongs to no returning wave (in front of
    a wall, incident and reflected waves make one together; here 6 mm, 0.6 of the returning
    wave) is not answered: the half-period comb passes the paddle's frequency and removes the
    even harmonics, so the paddle sends out less than 5 % of it while it still absorbs the
    returning wave to 5 %. (With the mean over the last period removed, the filter before the
    comb, the paddle sent out half of it, 0.50 b, measured with this test.)"""
    p, a, b = paddle(), 0.01, 0.006
    ts, R = in_front_of_the_paddle(p, 0.0, 16.0, a=a, b=b)
    assert residual_amplitude(ts, R, 15.2) < 0.05 * a
    assert residual_amplitude(ts, R, 15.2, harmonic=2) < 0.05 * b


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


def test_correction_meets_the_wave_at_the_paddle():
    """Measured s = 0.064 m in front of the paddle (2h at dx = 0.016 m), the paddle absorbs a
    returning wave to within 5 % of it after 10 periods (3 % in this model, mostly the drift
    term, previous test) because it delays what it measures by s / c = 0.052 s (k s =
    0.41 rad) and subtracts its correction's evanescent modes G(s) X_c (G / m1 = 0.24 there).
    Each part is needed: without the delay this model keeps 15-18 % of the wave, without the
    evanescent term 9-10 % (about G / (2 m1), as the loop sees its own residual too); each is
    checked to leave more than 7 %."""
    def ahead():
        return AbsorbingPaddle(PistonWavemaker(0.08, 0.8, 0.4, ramp_periods=3.0), (3.2, 7.2),
                               DT, ahead=0.064)
    p, a = ahead(), 0.01
    assert p.delay == pytest.approx(0.0518, abs=5e-4)
    assert p.evanescent / p.target.m1 == pytest.approx(0.236, abs=0.005)
    assert residual_amplitude(*in_front_of_the_paddle(p, 0.064, 16.0, a=a), 15.2) < 0.05 * a
    for part in ("delay", "evanescent"):
        q = ahead()
        setattr(q, part, 0.0)
        assert residual_amplitude(*in_front_of_the_paddle(q, 0.064, 16.0, a=a), 15.2) > 0.07 * a


# A closed flume 1.1 m long (d = 0.25 m, H = 0.05 m, T = 0.8 s, dx = 0.01 m) with the absorbing
# paddle: it learns from 1.6 s until the wall's reflection comes back at 3.5 s and corrects
# from a period later; run to 5 s.
CLOSED = ("reflecting_wall", "numerics.dx=0.01", "geometry.water_depth=0.25",
          "geometry.height=0.4", "geometry.length=1.1", "wave.H=0.05", "wave.ramp_periods=1.0",
          "gauges.x=[0.3, 0.5, 0.7]", "reflection.gauges=[]", "case.t_end=5.0",
          "case.snapshot_every=0.5")


def test_absorbing_paddle_in_a_closed_flume(run_small):
    """With the correction on, the run stays healthy (no particle through the paddle or the
    walls, no NaN: the health check would have stopped it), and the paddle has moved off its
    target path by a fraction of its stroke to absorb the returning waves: more than 1 %
    of the stroke (it acts) and less than the stroke (it is not running away). paddle.csv
    holds what it measured in front of itself and, once it corrects, the returning wave it
    cancels, smaller than the wave height (the wall sends back at most what arrives)."""
    out, summary, cfg = run_small(*CLOSED)
    assert summary["status"] == "completed" and summary["fluid_particles_lost"] == 0
    from taichi_sph.rundir import read_gauges
    from taichi_sph.waves.wavemaker import PistonWavemaker as P

    t, names, rec = read_gauges(out / "paddle.csv")
    assert names == ["X", "U", "F", "eta_s", "eta_R"]
    w = summary["wave"]
    target = P(w["H"], w["T"], w["d"], ramp_periods=w["ramp_periods"], order=w["order"])
    off = np.abs(rec[:, 0] - target.position(t))
    learn_end = w["learning_window"][1]
    assert off[t <= learn_end].max() < 1e-6
    assert 0.01 * w["stroke"] < off[t > learn_end].max() < w["stroke"]
    # what the paddle measured and the returning wave it cancelled (from its first correction)
    assert np.all(np.isfinite(rec[:, 3])) and np.all(np.isnan(rec[t <= learn_end, 4]))
    acting = t > learn_end + w["T"] + 0.02
    assert np.all(np.isfinite(rec[acting, 4])) and np.abs(rec[acting, 4]).max() < w["H"]
