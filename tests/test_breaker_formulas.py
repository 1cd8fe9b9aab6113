"""Tests for taichi_sph.breaker_formulas against docs/references.md sections 2 and 3."""

import math

import pytest

from taichi_sph.waves import breaker_formulas as bf
from taichi_sph.waves.theory import G, deep_water_wavelength

T_PAPER = 0.8  # s
L0 = deep_water_wavelength(T_PAPER)  # 0.9992 m, as used by docs/references.md 2.8

# docs/references.md 2.8: slope m, H0 [m], xi0, class, Omega_b Munk, Omega_b K&G, Weggel a, b,
# gamma_b Weggel (Hb = Munk Hb), gamma_b Weggel (Hb = K&G Hb)
TABLE_2_8 = [
    (1 / 5, 0.06, 0.816, "plunging", 0.774, 0.983, 42.82, 1.529, 1.212, 1.127),
    (1 / 5, 0.10, 0.632, "plunging", 0.653, 0.887, 42.82, 1.529, 1.084, 0.924),
    (1 / 10, 0.08, 0.353, "spilling", 0.703, 0.928, 37.25, 1.366, 1.032, 0.925),
]


@pytest.mark.parametrize("m,H0,xi0,cls,munk,kg,a,b,g_munk,g_kg", TABLE_2_8)
def test_table_2_8(m, H0, xi0, cls, munk, kg, a, b, g_munk, g_kg):
    """Iribarren xi0, Battjes class, Munk and Komar-Gaughan Omega_b, Weggel a, b and gamma_b
    for the paper's three cases (T = 0.8 s, L0 = 0.9992 m).

    docs/references.md 2.8 table.  Tolerance half a unit in the last printed digit: 5e-4 for
    3-decimal columns, 5e-3 for Weggel's a (2 decimals).  gamma_b uses Hb = Omega_b H0
    from Munk and from Komar & Gaughan, as the table's column headers say.
    """
    xi = bf.iribarren(m, H0, L0)
    assert xi == pytest.approx(xi0, abs=5e-4)
    assert bf.classify_breaker(xi, at="offshore") == cls
    om_munk = bf.munk_omega_b(H0, L0)
    om_kg = bf.komar_gaughan_omega_b(H0, L0)
    assert om_munk == pytest.approx(munk, abs=5e-4)
    assert om_kg == pytest.approx(kg, abs=5e-4)
    a_c, b_c = bf.weggel_ab(m)
    assert a_c == pytest.approx(a, abs=5e-3)
    assert b_c == pytest.approx(b, abs=5e-4)
    assert bf.weggel_gamma_b(om_munk * H0, T_PAPER, m) == pytest.approx(g_munk, abs=5e-4)
    assert bf.weggel_gamma_b(om_kg * H0, T_PAPER, m) == pytest.approx(g_kg, abs=5e-4)


@pytest.mark.parametrize("m,H0,xi0_paper",
                         [(1 / 5, 0.06, 0.816), (1 / 5, 0.10, 0.632), (1 / 10, 0.08, 0.354)])
def test_paper_table_1_iribarren_with_L0_1m(m, H0, xi0_paper):
    """The paper's Table 1 xi0 values follow from L0 = 1.000 m (its rounded L0).

    Tolerance 5e-4 (3 printed decimals).  Case 3 gives 0.354 with L0 = 1.000 m but
    0.353 with the exact L0 = 0.9992 m (docs/references.md 2.8); both classify as spilling.
    """
    assert bf.iribarren(m, H0, 1.0) == pytest.approx(xi0_paper, abs=5e-4)


def test_weggel_limits_and_inverse():
    """Weggel: a -> 0, b -> 0.78 (McCowan) on a flat bed; a -> 43.8, b -> 1.56 on steep slopes;
    the inverse Hb = b hb / (1 + a hb/(g T^2)) reproduces gamma_b = Hb/hb.

    Flat bed m = 0 is exact (a = 0, b = 1.56/2 = 0.78): tolerance 1e-15.  Steep m = 2:
    exp(-38) ~ 3e-17, tolerance 1e-12 relative.  Inverse: algebraic, relative 1e-13.
    """
    a, b = bf.weggel_ab(0.0)
    assert a == pytest.approx(0.0, abs=1e-15)
    assert b == pytest.approx(0.78, abs=1e-15)
    a, b = bf.weggel_ab(2.0)
    assert a == pytest.approx(43.8, rel=1e-12)
    assert b == pytest.approx(1.56, rel=1e-12)
    for m in (0.02, 0.1, 0.2):
        for hb in (0.05, 0.1, 0.2):
            Hb = bf.weggel_breaker_height(hb, T_PAPER, m)
            assert bf.weggel_gamma_b(Hb, T_PAPER, m) == pytest.approx(Hb / hb, rel=1e-13)


def test_weggel_si_coefficient_matches_spm_us_units():
    """Weggel's SI a = 43.8 (1 - e^{-19m}) is SPM's 1.36 g (1 - e^{-19m}) with g in ft/s^2
    (docs/references.md 2.1).

    1.36 * 32.17 = 43.75 vs 43.8: agreement to the 3 significant figures of 43.8, so
    relative tolerance 2e-3 (the rounding of 43.8 and 1.36).
    """
    a, _ = bf.weggel_ab(0.1)
    assert a == pytest.approx(1.36 * 32.17 * (1 - math.exp(-1.9)), rel=2e-3)


def test_komar_gaughan_dimensional_form():
    """Komar & Gaughan: Omega_b = 0.56 (H0/L0)^{-1/5} is Hb = 0.388 g^{1/5} (T H0^2)^{2/5}
    (docs/references.md 2.3).

    Exact algebra with coefficient 0.56 (2 pi)^{-1/5} = 0.38803; checked against the
    printed 0.388, so tolerance 1.3e-3 relative (half a unit of the 3rd decimal).
    """
    for T, H0 in ((0.8, 0.06), (8.0, 2.0)):
        L0_ = G * T ** 2 / (2 * math.pi)
        Hb = bf.komar_gaughan_omega_b(H0, L0_) * H0
        assert Hb == pytest.approx(0.388 * G ** 0.2 * (T * H0 ** 2) ** 0.4, rel=1.3e-3)


def test_munk_value():
    """Munk Omega_b = 1/(3.3 (H0/L0)^{1/3}): at H0/L0 = 1/27 it is exactly 3/3.3 = 0.90909 (rel
    1e-14)."""
    assert bf.munk_omega_b(1.0, 27.0) == pytest.approx(3.0 / 3.3, rel=1e-14)


def test_goda_limits():
    """Goda: deep water Hb -> A L0 = 0.17 L0; shallow flat bed gamma_b -> 0.17 * 1.5 pi = 0.801
    (~McCowan 0.78).

    Deep (hb = 10 L0): exp(-47) ~ 4e-21, relative 1e-12.  Shallow (hb/L0 = 1e-6, m = 0):
    1 - e^{-x} = x (1 - x/2), x ~ 5e-6, so relative 1e-5.  The Goda (2010) revision
    (coeff 11) lowers Hb on a slope (strict inequality); on a flat bed both forms agree exactly.
    """
    assert bf.goda_breaker_height(10.0 * L0, L0, 0.1) == pytest.approx(0.17 * L0, rel=1e-12)
    hb = 1e-6 * L0
    assert bf.goda_breaker_height(hb, L0, 0.0) / hb == pytest.approx(0.17 * 1.5 * math.pi, rel=1e-5)
    assert bf.goda_breaker_height(0.1, L0, 0.2, coeff=11.0) < bf.goda_breaker_height(0.1, L0, 0.2)
    assert bf.goda_breaker_height(0.1, L0, 0.0, coeff=11.0) == bf.goda_breaker_height(0.1, L0, 0.0)


def test_battjes_classification_thresholds():
    """Battjes (1974) classes: offshore 0.5 / 3.3, at breaking 0.4 / 2.0 (docs/references.md 3).
    Exact string checks."""
    assert bf.classify_breaker(0.49) == "spilling"
    assert bf.classify_breaker(0.51) == "plunging"
    assert bf.classify_breaker(3.29) == "plunging"
    assert bf.classify_breaker(3.31) == "surging/collapsing"
    assert bf.classify_breaker(0.39, at="breaking") == "spilling"
    assert bf.classify_breaker(0.45, at="breaking") == "plunging"
    assert bf.classify_breaker(1.99, at="breaking") == "plunging"
    assert bf.classify_breaker(2.01, at="breaking") == "surging/collapsing"
    # 0.45 is plunging at the break point but spilling offshore: the two scales differ
    assert bf.classify_breaker(0.45, at="offshore") == "spilling"
    with pytest.raises(ValueError):
        bf.classify_breaker(1.0, at="nearshore")


def test_galvin_threshold_mapping():
    """Galvin's H0/(L0 m^2) = 1/xi0^2, so his thresholds 4.8 and 0.09 map to xi0 = 0.456 and 3.33
    (docs/references.md 3).

    Identity exact up to rounding (rel 1e-14); mapped values to the 3 printed decimals (5e-4, 5e-3).
    """
    m, H0 = 0.1, 0.08
    assert bf.iribarren(m, H0, L0) == pytest.approx(1.0 / math.sqrt(H0 / (L0 * m ** 2)), rel=1e-14)
    assert 1.0 / math.sqrt(4.8) == pytest.approx(0.456, abs=5e-4)
    assert 1.0 / math.sqrt(0.09) == pytest.approx(3.33, abs=5e-3)
