"""Tests for taichi_sph.wave_theory against docs/references.md sections 1.1-1.5.

Table tolerances are half a unit in the last digit the table prints: the table was
rounded from a script, so a correct computation must round to the same digits.
"""

import math

import numpy as np
import pytest

from taichi_sph.waves import theory as wt

T_PAPER = 0.8  # s, the paper's period (Table 1)

# docs/references.md 1.1 table: d, k, L, kd, H/S, k1*d, exp(-2 k1 d), exp(-3 k1 d)
TABLE_1_1 = [
    (0.30, 6.5413, 0.9605, 1.962, 1.6645, 2.494, 6.8e-3, 5.6e-4),
    (0.35, 6.4292, 0.9773, 2.250, 1.7783, 2.399, 8.2e-3, 7.5e-4),
    (0.40, 6.3657, 0.9870, 2.546, 1.8593, 2.315, 9.8e-3, 9.6e-4),
    (0.50, 6.3109, 0.9956, 3.155, 1.9481, 2.176, 1.3e-2, 1.5e-3),
]

# docs/references.md 1.4 table: d, H, Stokes a2/(H/2), Ursell
TABLE_1_4_STOKES = [
    (0.3, 0.06, 0.115, 2.05),
    (0.3, 0.10, 0.191, 3.42),
    (0.4, 0.08, 0.134, 1.22),
    (0.5, 0.10, 0.160, 0.79),
]


def _half_unit_two_sig(value):
    """Half a unit of the 2nd significant digit (the table prints e.g. 6.8e-3)."""
    return 0.5 * 10.0 ** (math.floor(math.log10(abs(value))) - 1)


@pytest.mark.parametrize("d,k,L,kd,HS,k1d,e2,e3", TABLE_1_1)
def test_dispersion_table_1_1(d, k, L, kd, HS, k1d, e2, e3):
    """k, L, kd, Biesel H/S and first evanescent k1*d (with its decay at 2d, 3d) for T = 0.8 s.

    Checks docs/references.md 1.1's table.  Tolerance: half a unit in the last printed digit
    (5e-5 for 4 decimals, 5e-4 for 3 decimals, half a unit of the 2nd significant
    digit for the exponentials), since the table is a rounded print of the same
    quantities.
    """
    k_c = wt.wavenumber(T_PAPER, d)
    assert k_c == pytest.approx(k, abs=5e-5)
    assert wt.wavelength(T_PAPER, d) == pytest.approx(L, abs=5e-5)
    assert k_c * d == pytest.approx(kd, abs=5e-4)
    assert wt.biesel_height_to_stroke(k_c, d) == pytest.approx(HS, abs=5e-5)
    k1 = wt.evanescent_wavenumber(T_PAPER, d)
    assert k1 * d == pytest.approx(k1d, abs=5e-4)
    assert math.exp(-k1 * 2 * d) == pytest.approx(e2, abs=_half_unit_two_sig(e2))
    assert math.exp(-k1 * 3 * d) == pytest.approx(e3, abs=_half_unit_two_sig(e3))


def test_deep_water_wavelength_paper_value():
    """L0 = g T^2 / (2 pi) = 0.9992 m for T = 0.8 s (docs/references.md conventions; paper's "1.0
    m").

    Tolerance 5e-5 m: half a unit of the 4th decimal printed in docs/references.md.
    """
    assert wt.deep_water_wavelength(T_PAPER) == pytest.approx(0.9992, abs=5e-5)


@pytest.mark.parametrize("T", [0.3, 0.8, 2.0, 10.0, 30.0])
@pytest.mark.parametrize("d", [1e-3, 0.05, 0.3, 1.0, 10.0, 1000.0])
def test_dispersion_residual_machine_precision(T, d):
    """sigma^2 = g k tanh(kd) holds to machine precision, from shallow (kd ~ 1e-3) to deep water.

    Relative residual |sigma^2 - g k tanh kd| / sigma^2 < 1e-14: the Newton iteration
    stops at a relative step of 1e-14 and converges quadratically, so only a few ulps
    (eps = 2.2e-16) of rounding in evaluating the residual remain.
    """
    k = wt.wavenumber(T, d)
    sigma = 2.0 * math.pi / T
    assert abs(sigma ** 2 - wt.G * k * math.tanh(k * d)) / sigma ** 2 < 1e-14


def test_hunt_start_value_accuracy():
    """Hunt's (1979) Pade approximation of k is within 1e-4 (relative) of the exact root.

    docs/references.md 1.1 reports a relative k error of at most 8e-5 for T = 0.8 s and
    d = 0.2-0.6 m and "about 1e-4 or better" in general; tolerance 1e-4 over that
    d range and a wide range of D = sigma^2 d / g (1e-4 ... 100).
    """
    for d in np.linspace(0.2, 0.6, 9):
        assert wt.wavenumber_hunt(T_PAPER, d) == pytest.approx(wt.wavenumber(T_PAPER, d), rel=1e-4)
    for D in np.logspace(-4, 2, 25):
        d = D * wt.G  # with T = 2 pi (sigma = 1), D = d / g
        x_exact = wt.wavenumber(2.0 * math.pi, d) * d
        assert wt.hunt_kd(D) == pytest.approx(x_exact, rel=1e-4)


@pytest.mark.parametrize("bad", [0.0, -1.0, float("nan"), float("inf")])
def test_dispersion_rejects_non_positive_inputs(bad):
    """Non-positive or non-finite period or depth has no physical wave: ValueError (exact check)."""
    with pytest.raises(ValueError):
        wt.wavenumber(bad, 0.3)
    with pytest.raises(ValueError):
        wt.wavenumber(0.8, bad)


def test_deep_and_shallow_limits_of_dispersion():
    """Deep water: k -> sigma^2/g, c -> g/sigma, cg -> c/2; shallow water: c, cg -> sqrt(g d).

    Deep case kd ~ 63 (tanh = 1 to double precision): relative tolerance 1e-12.
    Shallow case kd = 0.015: c = sqrt(g d) (1 - (kd)^2/6 + ...) and
    cg = sqrt(g d) (1 - (kd)^2/2 + ...), i.e. relative corrections 4e-5 and 1.1e-4;
    tolerances 1e-4 (c) and 2e-4 (cg) bound them for kd < 0.02.
    """
    T, d = 0.8, 10.0
    sigma = 2.0 * math.pi / T
    assert wt.wavenumber(T, d) == pytest.approx(sigma ** 2 / wt.G, rel=1e-12)
    assert wt.phase_speed(T, d) == pytest.approx(wt.G / sigma, rel=1e-12)
    assert wt.group_velocity(T, d) == pytest.approx(0.5 * wt.phase_speed(T, d), rel=1e-12)
    T, d = 30.0, 0.05
    assert wt.wavenumber(T, d) * d < 0.02
    assert wt.phase_speed(T, d) == pytest.approx(math.sqrt(wt.G * d), rel=1e-4)
    assert wt.group_velocity(T, d) == pytest.approx(math.sqrt(wt.G * d), rel=2e-4)
    # c = L / T identity (exact up to rounding)
    assert wt.phase_speed(0.8, 0.3) == pytest.approx(wt.wavelength(0.8, 0.3) / 0.8, rel=1e-14)


def test_biesel_limits():
    """Biesel H/S -> 2 in deep water and -> kd in shallow water (docs/references.md 1.3).

    Deep: kd = 50, H/S = 2 tanh kd / (1 + 2kd/sinh 2kd) differs from 2 by ~1e-42:
    tolerance 1e-12; also no overflow at kd = 1e4.  Shallow: H/S = kd (1 - (kd)^2/6 + ...)
    (series: 4 sinh^2 x / (sinh 2x + 2x) = x (1 + x^2/3)/(1 + x^2/3 + ...)); for
    kd = 1e-3 the relative correction is < 1e-6, tolerance 1e-6.
    Also checks the stable form against the textbook 2(cosh 2kd - 1)/(sinh 2kd + 2kd)
    at kd = 0.5, 2, 5 (relative 1e-13: cancellation-free at these kd).
    """
    assert wt.biesel_height_to_stroke(50.0, 1.0) == pytest.approx(2.0, rel=1e-12)
    assert wt.biesel_height_to_stroke(1e4, 1.0) == pytest.approx(2.0, rel=1e-12)
    assert wt.biesel_height_to_stroke(1e-3, 1.0) == pytest.approx(1e-3, rel=1e-6)
    for kd in (0.5, 2.0, 5.0):
        direct = 2.0 * (math.cosh(2 * kd) - 1.0) / (math.sinh(2 * kd) + 2 * kd)
        assert wt.biesel_height_to_stroke(kd, 1.0) == pytest.approx(direct, rel=1e-13)
    arr = wt.biesel_height_to_stroke(np.array([0.5, 2.0]), 1.0)
    assert arr.shape == (2,)


def test_hughes_m1_equals_biesel():
    """Hughes' m1 = 4 sinh^2 kd / (sinh 2kd + 2kd) equals Biesel's H/S (docs/references.md 1.3
    identity).

    Algebraic identity 4 sinh^2 x = 2 (cosh 2x - 1), so only rounding differs:
    relative tolerance 1e-13.
    """
    for kd in (0.1, 1.0, 1.962, 3.155):
        m1 = 4.0 * math.sinh(kd) ** 2 / (math.sinh(2 * kd) + 2 * kd)
        assert wt.biesel_height_to_stroke(kd, 1.0) == pytest.approx(m1, rel=1e-13)


@pytest.mark.parametrize("d,H,ratio,ursell", TABLE_1_4_STOKES)
def test_stokes2_ratio_and_ursell_table_1_4(d, H, ratio, ursell):
    """Stokes 2nd-harmonic ratio a2/(H/2) and Ursell number H L^2/d^3 for the paper's heights.

    docs/references.md 1.4 table (T = 0.8 s).  Tolerance half a unit in the last printed digit:
    5e-4 for the ratio and 5e-3 for the Ursell number.  Also a2 < a1/4, the condition
    for no secondary trough bump (docs/references.md 1.2).
    """
    a1, a2 = wt.stokes2_amplitudes(H, T_PAPER, d)
    assert a1 == 0.5 * H
    assert a2 / a1 == pytest.approx(ratio, abs=5e-4)
    assert a2 < a1 / 4.0
    assert wt.ursell_number(H, T_PAPER, d) == pytest.approx(ursell, abs=5e-3)


@pytest.mark.parametrize("d,H", [(0.3, 0.06), (0.4, 0.08), (0.5, 0.1), (2.0, 0.5)])
def test_stokes2_matches_basilisk_form(d, H):
    """eta matches basilisk's stokes.h form: a cos(theta) + (1/4) alpha (3 alpha^2 - 1) a^2 k cos(2
    theta).

    alpha = coth kd, a = H/2 (docs/references.md 1.2; the two are algebraically identical since
    cosh x (2 + cosh 2x) = sinh^3 x coth x (3 coth^2 x - 1)).  Compared on a grid of x, t
    with absolute tolerance 1e-14 * H (rounding only).
    """
    k = wt.wavenumber(T_PAPER, d)
    sigma = 2.0 * math.pi / T_PAPER
    a = 0.5 * H
    alpha = 1.0 / math.tanh(k * d)
    x = np.linspace(0.0, 3.0, 31)[:, None]
    t = np.linspace(0.0, 2.0, 17)[None, :]
    theta = k * x - sigma * t
    eta_basilisk = (a * np.cos(theta)
                    + 0.25 * alpha * (3 * alpha ** 2 - 1) * a ** 2 * k * np.cos(2 * theta))
    eta = wt.stokes2_eta(x, t, H, T_PAPER, d)
    assert eta.shape == (31, 17)
    np.testing.assert_allclose(eta, eta_basilisk, rtol=0, atol=1e-14 * H)


def test_stokes2_crest_trough_and_mean():
    """2nd-order Stokes: crest a1 + a2, trough -(a1 - a2), crest-to-trough height exactly H, zero
    mean.

    The second harmonic raises crests and flattens troughs but leaves H and the mean
    water level unchanged.  Tolerances: 1e-15 m rounding for the extrema; the mean
    over one period sampled at 64 equispaced phases is exact for harmonics 1 and 2
    (discrete orthogonality), tolerance 1e-16 m.
    """
    H, d = 0.08, 0.4
    a1, a2 = wt.stokes2_amplitudes(H, T_PAPER, d)
    crest = wt.stokes2_eta(0.0, 0.0, H, T_PAPER, d)
    trough = wt.stokes2_eta(0.0, 0.5 * T_PAPER, H, T_PAPER, d)
    assert crest == pytest.approx(a1 + a2, abs=1e-15)
    assert trough == pytest.approx(-a1 + a2, abs=1e-15)
    assert crest - trough == pytest.approx(H, abs=1e-15)
    t = np.arange(64) * T_PAPER / 64
    assert abs(np.mean(wt.stokes2_eta(0.0, t, H, T_PAPER, d))) < 1e-16


def test_shoaling_coefficient():
    """Linear shoaling Ks = sqrt(c0/(2 cg)) (docs/references.md 1.4): identity, deep limit, textbook
    minimum.

    * Ks^2 = 1 / (tanh kd (1 + 2kd / sinh 2kd)) (same formula after c = c0 tanh kd):
      relative 1e-13 (rounding).
    * Ks -> 1 in deep water (kd ~ 63): relative 1e-12.
    * Ks < 1 at the paper's kd ~ 2-3 and its minimum over depth is the textbook 0.913
      (at kd ~ 1.2): tolerance 5e-4 (half a unit of the 3rd decimal; a 500-point depth
      sweep resolves the flat minimum far better than that).
    """
    for d in (0.05, 0.3, 0.5):
        k = wt.wavenumber(T_PAPER, d)
        kd = k * d
        ks2 = 1.0 / (math.tanh(kd) * (1.0 + 2 * kd / math.sinh(2 * kd)))
        assert wt.shoaling_coefficient(T_PAPER, d) ** 2 == pytest.approx(ks2, rel=1e-13)
    assert wt.shoaling_coefficient(T_PAPER, 10.0) == pytest.approx(1.0, rel=1e-12)
    for d in (0.3, 0.35, 0.4, 0.5):
        assert wt.shoaling_coefficient(T_PAPER, d) < 1.0
    ks_min = min(wt.shoaling_coefficient(T_PAPER, d) for d in np.linspace(0.01, 0.5, 500))
    assert ks_min == pytest.approx(0.913, abs=5e-4)


def test_miche_breaking_limit():
    """Miche (1944) H_max = 0.142 L tanh kd: deep water H_max/L0 = 0.142, shallow H_max/d -> 0.892.

    Deep (d = 10 m, T = 0.8 s, tanh kd = 1): relative 1e-12.  Shallow (kd ~ 0.01):
    H_max/d = 0.142 * 2 pi * tanh(kd)/kd = 0.8922 (1 - O((kd)^2)), tolerance 1e-3
    relative.  Also the paper's heights are below the limit at d = 0.3-0.5 m.
    """
    L0 = wt.deep_water_wavelength(T_PAPER)
    assert wt.breaking_limit_height(T_PAPER, 10.0) / L0 == pytest.approx(0.142, rel=1e-12)
    d = 0.05
    assert wt.wavenumber(30.0, d) * d < 0.02
    assert wt.breaking_limit_height(30.0, d) / d == pytest.approx(0.142 * 2 * math.pi, rel=1e-3)
    for d in (0.3, 0.4, 0.5):
        assert wt.breaking_limit_height(T_PAPER, d) > 0.10


def test_evanescent_mode_root():
    """First evanescent mode satisfies sigma^2 = -g k1 tan(k1 d) with k1 d in (pi/2, pi)
    (docs/references.md 1.5).

    Relative residual < 1e-12: bisection runs to adjacent doubles; near k1 d ~ 2.3 the
    condition number of y tan y is modest (~10), so a few ulps times that remain.
    """
    for T, d in [(0.8, 0.3), (0.8, 0.5), (2.0, 1.0), (10.0, 0.2), (0.5, 5.0)]:
        k1 = wt.evanescent_wavenumber(T, d)
        y = k1 * d
        assert 0.5 * math.pi < y < math.pi
        sigma = 2.0 * math.pi / T
        assert abs(sigma ** 2 + wt.G * k1 * math.tan(y)) / sigma ** 2 < 1e-12


def test_higher_evanescent_modes():
    """The n-th evanescent mode solves sigma^2 = -g k_n tan(k_n d) with k_n d in
    ((n - 1/2) pi, n pi) (docs/references.md 1.5). Relative residual < 1e-10: near n pi the
    condition number of y tan y grows as y^2 / (sigma^2 d / g), about 100 at n = 5."""
    for T, d in [(0.8, 0.4), (2.0, 1.0)]:
        sigma = 2.0 * math.pi / T
        for n in range(1, 6):
            kn = wt.evanescent_wavenumber(T, d, n=n)
            assert (n - 0.5) * math.pi < kn * d < n * math.pi
            assert abs(sigma ** 2 + wt.G * kn * math.tan(kn * d)) / sigma ** 2 < 1e-10


def test_piston_evanescent_gain_limits():
    """The elevation of a piston's evanescent modes (docs/references.md 1.5): (1) far from the
    paddle only the first mode is left, so G(x + d/2) / G(x) = exp(-k1 d / 2) for x >= 2d,
    within 1e-3 (the second mode has decayed by exp(-(k2 - k1) 2d) = 8e-4 more there); (2) in
    shallow water the piston pushes the whole column alike and the local modes vanish:
    G(0) / m1 < (kd)^2 at kd < 0.1; (3) at the paddle and 2h in front of it (d = 0.4 m,
    T = 0.8 s, the absorber's case) G / m1 = 0.368 and 0.236, positive (the water stands up
    in front of a paddle pushed forward), the series converged to 1e-5 with 200 modes."""
    T, d = 0.8, 0.4
    k1 = wt.evanescent_wavenumber(T, d)
    for x in (2.0 * d, 2.5 * d, 3.0 * d):
        ratio = wt.piston_evanescent_gain(T, d, x + d / 2) / wt.piston_evanescent_gain(T, d, x)
        assert ratio == pytest.approx(math.exp(-k1 * d / 2), rel=1e-3)
    for T_long in (10.0, 30.0):
        kd = wt.wavenumber(T_long, 0.2) * 0.2
        m1 = wt.biesel_height_to_stroke(kd / 0.2, 0.2)
        assert kd < 0.1 and 0 < wt.piston_evanescent_gain(T_long, 0.2, 0.0) / m1 < kd ** 2
    m1 = wt.biesel_height_to_stroke(wt.wavenumber(T, d), d)
    for x, want in ((0.0, 0.368), (0.064, 0.236)):
        G = wt.piston_evanescent_gain(T, d, x)
        assert G / m1 == pytest.approx(want, abs=1e-3)
        assert abs(wt.piston_evanescent_gain(T, d, x, n_modes=400) - G) < 1e-5 * m1
    with pytest.raises(ValueError, match="x must be"):
        wt.piston_evanescent_gain(T, d, -0.1)


def test_piston_near_field_and_its_energy():
    """Linear wavemaker theory in front of a piston (docs/references.md 1.5): (1) far from the
    paddle (5 d) only the propagating wave is left: gain 1 and no lag within 1e-5, energy heights
    1 within 1e-5 and equipartition; (2) the surface's first harmonic computed two independent
    ways agrees: the closed-form mode sum (piston_near_field) and the numerical projection of
    the paddle's velocity on the depth functions (H_PE of piston_energy_heights) within 1e-5 at
    0.1-0.6 m (quadrature error of 2,001 levels: 1e-7); (3) the modes lie in quadrature with the
    wave at the paddle but turn with k x: at 0.2 m (T = 0.8 s, d = 0.4 m, k x = 1.27 rad) they
    add to it, gain 1.098, the value the Stokes case's gauge there is judged by; (4) the near
    field holds more kinetic than potential energy (its velocity decays with depth faster than a
    wave's: KE > PE at 0.1 m by over 5 %); (5) the modes' elevation in time
    (piston_evanescent_eta) added to the wave has the gain's amplitude (1e-6: sampling)."""
    T, d = 0.8, 0.4
    gain, lag = wt.piston_near_field(T, d, 5 * d)
    assert gain == pytest.approx(1.0, abs=1e-5) and abs(lag) < 1e-5
    far = wt.piston_energy_heights(T, d, [5 * d])
    assert np.allclose(far, 1.0, atol=1e-5)
    xs = [0.1, 0.2, 0.4, 0.6]
    _, H_KE, H_PE = wt.piston_energy_heights(T, d, xs)
    for x, h_pe in zip(xs, H_PE):
        assert h_pe == pytest.approx(wt.piston_near_field(T, d, x)[0], abs=1e-5)
    assert wt.piston_near_field(T, d, 0.2)[0] == pytest.approx(1.098, abs=1e-3)
    # the same modes in time (piston_evanescent_eta) added to the wave give that amplitude
    H, k, t = 0.08, wt.wavenumber(T, d), np.linspace(0.0, T, 4001)
    total = 0.5 * H * np.cos(wt.angular_frequency(T) * t - k * 0.2) \
        + wt.piston_evanescent_eta(0.2, t, H, T, d)
    assert 0.5 * (total.max() - total.min()) / (0.5 * H) == pytest.approx(
        wt.piston_near_field(T, d, 0.2)[0], rel=1e-6)
    assert H_KE[0] ** 2 > 1.05 * H_PE[0] ** 2
    with pytest.raises(ValueError, match="x must be > 0"):
        wt.piston_energy_heights(T, d, [0.0])


def test_third_order_wavenumber_limits():
    """The third-order wavenumber tends to the linear one as H -> 0 (to the bisection's
    round-off, 1e-9 relative), and in deep water (kd = 25) it solves sigma^2 = g k (1 + k^2 a^2),
    the deep-water limit alpha -> 1 of the third-order relation, found here independently by
    Newton iteration (agreement 1e-9 relative)."""
    T, d = 0.8, 0.4
    assert wt.third_order_wavenumber(1e-7, T, d) == pytest.approx(wt.wavenumber(T, d), rel=1e-9)
    a, d_deep = 0.02, 10.0
    sigma2 = wt.angular_frequency(T) ** 2
    k = sigma2 / wt.G
    for _ in range(50):
        f = wt.G * k * (1 + (k * a) ** 2) - sigma2
        k -= f / (wt.G * (1 + 3 * (k * a) ** 2))
    assert wt.third_order_wavenumber(2 * a, T, d_deep) == pytest.approx(k, rel=1e-9)
    assert wt.third_order_wavenumber(0.08, T, d) < wt.wavenumber(T, d)
