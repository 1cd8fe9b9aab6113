"""The cubic spline of kernel.py in plain numpy, for analysis code that runs without Taichi
(gauges, surface profiles, the artificial-pressure reference value W(dx))."""

import math

import numpy as np

KAPPA = 2.0  # support radius in units of h


def cubic_spline(r, h):
    """W(r, h) of Monaghan's cubic spline in 2D (REFERENCE 4.1), vectorised over r."""
    q = np.asarray(r, float) / h
    sigma = 10.0 / (7.0 * math.pi * h * h)
    return sigma * np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3,
                            0.25 * np.clip(2 - q, 0.0, None) ** 3)
