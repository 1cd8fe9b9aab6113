"""Empirical breaker indices and the surf-similarity (Iribarren) classification.

Plain numpy/math, no Taichi.  SI units (m, s).  These are the curves the paper
(Kim, Lee & Jeong 2010, Figs. 9-10; docs/references.md 0) compares its SPH
breaker depth index gamma_b = Hb/hb and breaker height index Omega_b = Hb/H0
against.

Notation: Hb, hb wave height and still-water depth at breaking [m]; H0 deep-water
height [m] (in a 2D flume the unrefracted H0' = H0); L0 = g T^2/(2 pi) deep-water
wavelength [m]; T period [s]; m = tan(beta) beach slope [-].

Sources (sections of docs/references.md):

* Weggel (1972), SPM eqs. 2-93/2-94: gamma_b = b - a Hb/(g T^2),
  a = 43.8 (1 - exp(-19 m)), b = 1.56 / (1 + exp(-19.5 m))  (docs/references.md 2.1;
  "19" in a and "19.5" in b as in the majority of sources).
* Munk (1949): Omega_b = 1 / (3.3 (H0/L0)^(1/3))  (docs/references.md 2.2, code-only).
* Komar & Gaughan (1972): Omega_b = 0.56 (H0/L0)^(-1/5)  (docs/references.md 2.3).
* Goda (1970/2000): Hb = A L0 {1 - exp[-1.5 pi (hb/L0)(1 + 15 m^(4/3))]}, A = 0.17;
  Goda (2010) revises 15 -> 11  (docs/references.md 2.4, code-only).
* Iribarren / surf-similarity xi = m / sqrt(H/L0) and Battjes (1974) breaker-type
  thresholds: offshore xi0 0.5 / 3.3, at breaking xib 0.4 / 2.0  (docs/references.md 3).
"""

from __future__ import annotations

import math

from .theory import G


def weggel_ab(m):
    """Weggel (1972) coefficients (a [-], b [-]) for beach slope m = tan(beta) [-].

    a = 43.8 (1 - exp(-19 m)),  b = 1.56 / (1 + exp(-19.5 m))   (docs/references.md 2.1).
    a is the SI form of SPM's 1.36 g with g in ft/s^2 folded in; b -> 0.78 for
    m -> 0 (McCowan) and -> 1.56 for steep slopes.
    """
    m = float(m)
    a = 43.8 * (1.0 - math.exp(-19.0 * m))
    b = 1.56 / (1.0 + math.exp(-19.5 * m))
    return a, b


def weggel_gamma_b(Hb, T, m, g=G):
    """Weggel (1972) breaker depth index gamma_b = Hb / hb = b - a Hb/(g T^2) [-].

    Hb: breaker height [m], T: period [s], m: beach slope [-] (docs/references.md 2.1).
    """
    a, b = weggel_ab(m)
    return b - a * float(Hb) / (g * float(T) ** 2)


def weggel_breaker_height(hb, T, m, g=G):
    """Breaker height Hb [m] at still-water depth hb [m] from Weggel's gamma_b, inverted.

    Hb = b hb / (1 + a hb / (g T^2))   (docs/references.md 2.1, CoastalSEA ``hb_break.m``);
    the exact inverse of :func:`weggel_gamma_b` (Hb = gamma_b(Hb) * hb).
    T [s], m [-].
    """
    a, b = weggel_ab(m)
    return b * float(hb) / (1.0 + a * float(hb) / (g * float(T) ** 2))


def munk_omega_b(H0, L0):
    """Munk (1949) breaker height index Omega_b = Hb/H0 = 1 / (3.3 (H0/L0)^(1/3)) [-].

    H0: deep-water height [m], L0: deep-water wavelength [m] (docs/references.md 2.2).
    """
    return 1.0 / (3.3 * (float(H0) / float(L0)) ** (1.0 / 3.0))


def komar_gaughan_omega_b(H0, L0):
    """Komar & Gaughan (1972) breaker height index Omega_b = 0.56 (H0/L0)^(-1/5) [-].

    H0 [m], L0 [m] (docs/references.md 2.3).
    """
    return 0.56 * (float(H0) / float(L0)) ** (-0.2)


def goda_breaker_height(hb, L0, m, A=0.17, coeff=15.0):
    """Goda breaker height Hb = A L0 {1 - exp[-1.5 pi (hb/L0)(1 + coeff m^(4/3))]} [m].

    hb: still-water depth at breaking [m], L0: deep-water wavelength [m], m: beach
    slope [-].  A = 0.17 and coeff = 15 are Goda (1970/2000); Goda (2010) uses
    coeff = 11 (docs/references.md 2.4, code-only).  gamma_b = Hb / hb follows directly.
    """
    hb, L0, m = float(hb), float(L0), float(m)
    return A * L0 * (1.0 - math.exp(-1.5 * math.pi * (hb / L0) * (1.0 + coeff * m ** (4.0 / 3.0))))


def iribarren(m, H, L0):
    """Surf-similarity (Iribarren) number xi = m / sqrt(H / L0) [-] (docs/references.md 3).

    m: beach slope [-]; H: wave height [m] (H0 gives the offshore xi0, Hb the
    breaking xib); L0: deep-water wavelength g T^2/(2 pi) [m].
    """
    return float(m) / math.sqrt(float(H) / float(L0))


#: Battjes (1974) thresholds (spilling/plunging, plunging/surging) (docs/references.md 3).
BATTJES_THRESHOLDS = {"offshore": (0.5, 3.3), "breaking": (0.4, 2.0)}


def classify_breaker(xi, at="offshore"):
    """Breaker type from the surf-similarity number, Battjes (1974) (docs/references.md 3).

    at="offshore": xi = xi0 (H = H0), thresholds 0.5 and 3.3;
    at="breaking": xi = xib (H = Hb), thresholds 0.4 and 2.0.
    Returns "spilling" (xi < lower), "plunging" (lower <= xi <= upper) or
    "surging/collapsing" (xi > upper).
    """
    if at not in BATTJES_THRESHOLDS:
        raise ValueError(f"at must be 'offshore' or 'breaking', got {at!r}")
    lower, upper = BATTJES_THRESHOLDS[at]
    xi = float(xi)
    if xi < lower:
        return "spilling"
    if xi <= upper:
        return "plunging"
    return "surging/collapsing"
