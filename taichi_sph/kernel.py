"""Monaghan's cubic spline kernel in 2D, support 2h (paper section 2; REFERENCE 4.1).

    W(r, h) = sigma (1 - 1.5 q^2 + 0.75 q^3)   0 <= q < 1
            = sigma / 4 (2 - q)^3             1 <= q < 2
            = 0                                q >= 2,      q = r/h, sigma = 10 / (7 pi h^2)
"""

import math

import taichi as ti

from .smoothing_kernel import KAPPA  # noqa: F401  (support radius 2h)


@ti.func
def W(r, h):
    """Kernel value at distance r."""
    q = r / h
    sigma = 10.0 / (7.0 * math.pi * h * h)
    w = 0.0
    if q < 1.0:
        w = sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
    elif q < 2.0:
        w = sigma * 0.25 * (2.0 - q) ** 3
    return w


@ti.func
def W_and_grad_W(r_ij, r, h):
    """W(r) and its gradient with respect to x_i, for r_ij = x_i - x_j, r = |r_ij| > 0."""
    q = r / h
    sigma = 10.0 / (7.0 * math.pi * h * h)
    w, dw_dr = 0.0, 0.0
    if q < 1.0:
        w = sigma * (1.0 - 1.5 * q * q + 0.75 * q * q * q)
        dw_dr = sigma / h * (-3.0 * q + 2.25 * q * q)
    elif q < 2.0:
        w = sigma * 0.25 * (2.0 - q) ** 3
        dw_dr = -sigma / h * 0.75 * (2.0 - q) ** 2
    return w, dw_dr / r * r_ij


@ti.func
def grad_W(r_ij, r, h):
    """Gradient of W with respect to x_i, for r_ij = x_i - x_j and r = |r_ij| > 0."""
    q = r / h
    sigma = 10.0 / (7.0 * math.pi * h * h)
    dw_dr = 0.0
    if q < 1.0:
        dw_dr = sigma / h * (-3.0 * q + 2.25 * q * q)
    elif q < 2.0:
        dw_dr = -sigma / h * 0.75 * (2.0 - q) ** 2
    return dw_dr / r * r_ij
