"""Monaghan's cubic spline kernel in 2D, support 2h (paper section 2; docs/references.md 4.1):
the formula and its numpy twin are in ``kernel_numpy.py``; tests/test_kernel.py checks that
the two agree."""

import math

import taichi as ti

from .kernel_numpy import KAPPA  # noqa: F401  (support radius 2h)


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
