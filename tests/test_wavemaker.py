"""Tests for taichi_sph.wavemaker (paper eq. 10, Hughes 1993 piston; docs/references.md 1.3-1.4)."""

import math

import numpy as np
import pytest

from taichi_sph.waves import theory as wt
from taichi_sph.waves.wavemaker import (
    PistonWavemaker,
    first_order_amplitude,
    ramp,
    second_order_amplitude,
)

T_PAPER = 0.8  # s
EPS = np.finfo(float).eps

# docs/references.md 1.4 table: d [m], H [m], m1, 1st-order amplitude [cm], 2nd-order amplitude [cm]
TABLE_1_4 = [
    (0.3, 0.06, 1.6645, 1.802, -0.035),
    (0.3, 0.10, 1.6645, 3.004, -0.098),
    (0.4, 0.08, 1.8593, 2.151, -0.050),
    (0.5, 0.10, 1.9481, 2.567, -0.063),
]


@pytest.mark.parametrize("d,H,m1,amp1_cm,amp2_cm", TABLE_1_4)
def test_amplitudes_table_1_4(d, H, m1, amp1_cm, amp2_cm):
    """m1 and the 1st/2nd-order paddle amplitudes of eq. 10 for the paper's cases (T = 0.8 s).

    docs/references.md 1.4 table.  Tolerance half a unit in the last printed digit: 5e-5 for m1,
    5e-6 m (0.0005 cm) for the amplitudes.  The 2nd-order term is negative (anti-phase)
    at these kd ~ 2-3, as docs/references.md 1.4 notes.
    """
    wm = PistonWavemaker(H, T_PAPER, d)
    assert wm.m1 == pytest.approx(m1, abs=5e-5)
    assert wm.amplitude1 == pytest.approx(amp1_cm / 100.0, abs=5e-6)
    assert wm.amplitude2 == pytest.approx(amp2_cm / 100.0, abs=5e-6)
    assert wm.amplitude2 < 0.0
    assert wm.k == pytest.approx(wt.wavenumber(T_PAPER, d), rel=1e-15)
    assert wm.sigma == pytest.approx(2 * math.pi / T_PAPER, rel=1e-15)


@pytest.mark.parametrize("kd", [0.02, 0.05])
def test_second_order_shallow_water_limit(kd):
    """As kd -> 0 the 2nd-harmonic paddle amplitude tends to 3 H^2 / (32 k^3 d^4)
    (docs/references.md 1.4 check 1).

    That is the long-wave piston stroke that generates the Stokes bound harmonic.
    Series expansion of eq. 10's bracket gives ratio = 1 - (2/3)(kd)^2 + O((kd)^4);
    docs/references.md prints 0.9997 (kd = 0.02) and 0.998 (kd = 0.05).  Tolerances: |ratio - 1|
    below (kd)^2 (bounds the leading correction), ratio within (kd)^4 of the two-term
    series, and matching the printed value to half a unit of its last digit.
    """
    d, H = 0.3, 0.01
    k = kd / d
    ratio = second_order_amplitude(H, k, d) / (3.0 * H ** 2 / (32.0 * k ** 3 * d ** 4))
    assert abs(ratio - 1.0) < kd ** 2
    assert ratio == pytest.approx(1.0 - (2.0 / 3.0) * kd ** 2, abs=kd ** 4)
    printed = {0.02: (0.9997, 5e-5), 0.05: (0.998, 5e-4)}[kd]
    assert ratio == pytest.approx(printed[0], abs=printed[1])


def test_second_order_deep_water_limit_and_sign_change():
    """Bracket of eq. 10 changes sign at kd = 1.157 (docs/references.md 1.4); deep water amplitude
    -> -H^2/(32 d).

    Sign check at kd = 1.15 / 1.165 (straddling the printed 1.157, printed to 3 decimals).
    Deep water (kd = 40): 3 cosh/sinh^3 ~ e^-80 and m1 = 2 to 1e-30, so the amplitude is
    H^2/(32 d) (0 - 2/2) = -H^2/(32 d); tolerance 1e-12 relative.  NOTE: docs/references.md 1.4
    states
    "-H^2/(16 d)", which would need m1 -> 1 (the wrong pysurf deep limit quoted in 1.3);
    with the correct Biesel limit m1 -> 2 the value is -H^2/(32 d).
    """
    d, H = 1.0, 0.1
    assert second_order_amplitude(H, 1.15, d) > 0.0
    assert second_order_amplitude(H, 1.165, d) < 0.0
    assert second_order_amplitude(H, 40.0, d) == pytest.approx(-H ** 2 / (32.0 * d), rel=1e-12)


def _fd_bounds(wm, power):
    """Bound on |d^power X / dt^power| for X = r X0, via the product rule (see tests below).

    |r| <= 1, |r^(j)| <= (pi / t_ramp)^j / 2 and |X0^(i)| <= sum_n |A_n| (n sigma)^i give
    |X^(p)| <= sum_n |A_n| (n sigma + pi / t_ramp)^p.
    """
    w = math.pi / wm.t_ramp if wm.t_ramp > 0 else 0.0
    return sum(abs(a) * (n * wm.sigma + w) ** power
               for n, a in ((1, wm.amplitude1), (2, wm.amplitude2)))


@pytest.mark.parametrize("ramp_periods", [3.0, 1.0, 0.0])
def test_velocity_acceleration_match_finite_differences(ramp_periods):
    """U and A are exact derivatives of X: compared with central finite differences.

    Central differences with step h have truncation error h^2/6 |X'''| (U from X),
    h^2/6 |X''''| (A from U) and h^2/12 |X''''| (A from the second difference of X);
    these are bounded with the product-rule bound of ``_fd_bounds``, plus a rounding
    allowance of 10 eps max|X| / h (or / h^2).  Sample times avoid t = 0 and t = t_ramp,
    where r'' (hence A) jumps, by more than 2h.
    """
    wm = PistonWavemaker(0.08, T_PAPER, 0.4, ramp_periods=ramp_periods)
    h = 1e-4
    t = np.linspace(0.01, 5.0 * T_PAPER, 397)
    t = t[(np.abs(t - wm.t_ramp) > 2 * h)]
    xmax = abs(wm.amplitude1) + abs(wm.amplitude2)
    umax = _fd_bounds(wm, 1)

    fd_u = (wm.position(t + h) - wm.position(t - h)) / (2 * h)
    tol_u = h ** 2 / 6 * _fd_bounds(wm, 3) + 10 * EPS * xmax / h
    assert np.max(np.abs(wm.velocity(t) - fd_u)) < tol_u

    fd_a = (wm.velocity(t + h) - wm.velocity(t - h)) / (2 * h)
    tol_a = h ** 2 / 6 * _fd_bounds(wm, 4) + 10 * EPS * umax / h
    assert np.max(np.abs(wm.acceleration(t) - fd_a)) < tol_a

    h2 = 1e-3
    t2 = t[(np.abs(t - wm.t_ramp) > 2 * h2) & (t > 2 * h2)]
    fd_a2 = (wm.position(t2 + h2) - 2 * wm.position(t2) + wm.position(t2 - h2)) / h2 ** 2
    tol_a2 = h2 ** 2 / 12 * _fd_bounds(wm, 4) + 10 * EPS * xmax / h2 ** 2
    assert np.max(np.abs(wm.acceleration(t2) - fd_a2)) < tol_a2


def test_ramp_starts_at_rest_and_is_c1():
    """The paddle starts at rest: X(0) = U(0) = 0 (and stays at X = 0 for t < 0); X, U continuous at
    t_ramp.

    X(0) = 0 and U(0) = 0 hold exactly (r(0) = r'(0) = 0); A(0) = r''(0) X0(0) = 0 too
    since X0(0) = sin 0 = 0.  Continuity at t_ramp is checked over +-1e-9 s: X and U may
    change by at most |U| 2e-9 and |A| 2e-9 (<= 1e-9 m, 1e-7 m/s here), tolerance 1e-8.
    After the ramp, X equals the steady eq. 10 motion exactly (r = 1).
    """
    wm = PistonWavemaker(0.1, T_PAPER, 0.3)
    assert wm.position(0.0) == 0.0
    assert wm.velocity(0.0) == 0.0
    assert wm.acceleration(0.0) == 0.0
    t_neg = np.array([-1.0, -1e-3])
    assert np.all(wm.position(t_neg) == 0.0) and np.all(wm.velocity(t_neg) == 0.0)
    tr, e = wm.t_ramp, 1e-9
    assert tr == pytest.approx(3.0 * T_PAPER, rel=1e-15)
    assert wm.position(tr + e) == pytest.approx(wm.position(tr - e), abs=1e-8)
    assert wm.velocity(tr + e) == pytest.approx(wm.velocity(tr - e), abs=1e-8)
    t_after = np.linspace(tr, tr + 2 * T_PAPER, 11)
    np.testing.assert_array_equal(wm.position(t_after), wm.steady_position(t_after))
    r, dr, d2r = ramp(np.array([0.0, 0.5 * tr, tr]), tr)
    np.testing.assert_allclose(r, [0.0, 0.5, 1.0], atol=1e-15)
    np.testing.assert_allclose(dr, [0.0, 0.5 * math.pi / tr, 0.0], atol=1e-15)


def test_steady_motion_is_eq10():
    """Without a ramp, X(t) is exactly eq. 10: A1 sin(sigma t) + A2 sin(2 sigma t).

    Independent re-evaluation of the formula with m1 written as 4 sinh^2 kd/(sinh 2kd + 2kd);
    tolerance 1e-15 m (rounding of ~1e-2 m quantities).
    """
    H, d = 0.06, 0.3
    wm = PistonWavemaker(H, T_PAPER, d, ramp_periods=0.0)
    k, s = wt.wavenumber(T_PAPER, d), 2 * math.pi / T_PAPER
    kd = k * d
    m1 = 4 * math.sinh(kd) ** 2 / (math.sinh(2 * kd) + 2 * kd)
    t = np.linspace(0.0, 2.0, 41)
    expected = H / (2 * m1) * np.sin(s * t) \
        + H ** 2 / (32 * d) * (3 * math.cosh(kd) / math.sinh(kd) ** 3 - 2 / m1) * np.sin(2 * s * t)
    np.testing.assert_allclose(wm.position(t), expected, rtol=0, atol=1e-15)


def test_order1_stroke_is_biesel():
    """order=1 drops the 2nd harmonic; its stroke is the Biesel stroke S = H / m1
    (docs/references.md 1.3).

    The stroke is measured from 20000 samples per period; the sampled maximum of a sine
    is low by at most 1 - cos(pi/N) ~ 1.2e-8 relative, tolerance 1e-7 relative.
    first_order_amplitude = H/(2 m1) exactly.
    """
    H, d = 0.08, 0.4
    wm = PistonWavemaker(H, T_PAPER, d, order=1)
    assert wm.amplitude2 == 0.0
    assert wm.amplitude1 == first_order_amplitude(H, wm.m1)
    assert wm.stroke == pytest.approx(H / wt.biesel_height_to_stroke(wm.k, d), rel=1e-7)
    t = np.linspace(0.0, 10.0, 101)
    np.testing.assert_allclose(wm.position(t),
                               ramp(t, wm.t_ramp)[0] * wm.amplitude1 * np.sin(wm.sigma * t),
                               rtol=0, atol=1e-15)


def test_order2_stroke_matches_refined_extremum():
    """order=2 stroke = 2 max X0 (X0 is odd in t, so min = -max), found here by Newton on U0 = 0.

    With A2 < 0 the extremum shifts off sigma t = pi/2 and the stroke is slightly above 2 A1.
    Newton on dX0/dt from sigma t = pi/2 converges to machine precision; the sampled stroke
    is within the sampling error (<= 1.2e-8 relative of the amplitude), tolerance 1e-7 relative.
    """
    wm = PistonWavemaker(0.1, T_PAPER, 0.3)
    a1, a2 = wm.amplitude1, wm.amplitude2
    phi = 0.5 * math.pi
    for _ in range(20):
        f = a1 * math.cos(phi) + 2 * a2 * math.cos(2 * phi)
        df = -a1 * math.sin(phi) - 4 * a2 * math.sin(2 * phi)
        phi -= f / df
    xmax = a1 * math.sin(phi) + a2 * math.sin(2 * phi)
    assert wm.stroke == pytest.approx(2 * xmax, rel=1e-7)
    assert wm.stroke > 2 * a1


def test_vectorised_and_scalar_outputs():
    """position/velocity/acceleration accept scalars (return float) and arrays (same shape); exact
    check."""
    wm = PistonWavemaker(0.06, T_PAPER, 0.3)
    assert isinstance(wm.position(1.0), float)
    assert isinstance(wm.velocity(1.0), float)
    assert isinstance(wm.acceleration(1.0), float)
    t = np.linspace(0, 3, 12).reshape(3, 4)
    for f in (wm.position, wm.velocity, wm.acceleration):
        out = f(t)
        assert out.shape == (3, 4)
        assert out[1, 2] == f(float(t[1, 2]))


def test_invalid_arguments():
    """Non-physical inputs (H, T, d <= 0), an unknown order or a negative ramp raise ValueError
    (exact)."""
    for args in ((0.0, 0.8, 0.3), (0.1, -0.8, 0.3), (0.1, 0.8, 0.0)):
        with pytest.raises(ValueError):
            PistonWavemaker(*args)
    with pytest.raises(ValueError):
        PistonWavemaker(0.1, 0.8, 0.3, order=3)
    with pytest.raises(ValueError):
        PistonWavemaker(0.1, 0.8, 0.3, ramp_periods=-1.0)
