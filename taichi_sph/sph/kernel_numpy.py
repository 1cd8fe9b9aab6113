"""The cubic spline of ``kernel.py`` in plain numpy, for code that runs without Taichi (the
free-surface gauges and profiles, the artificial-pressure reference value W(dx)).

    W(r, h) = sigma (1 - 1.5 q^2 + 0.75 q^3)   0 <= q < 1
            = sigma / 4 (2 - q)^3             1 <= q < 2
            = 0                                q >= 2,      q = r/h, sigma = 10 / (7 pi h^2)

(Monaghan's cubic spline in 2D; docs/references.md 4.1.)
"""

import math

import numpy as np

KAPPA = 2.0  #: support radius in units of h


def cubic_spline(r, h):
    """W(r, h), vectorised over r."""
    q = np.asarray(r, float) / h
    sigma = 10.0 / (7.0 * math.pi * h * h)
    return sigma * np.where(q < 1, 1 - 1.5 * q**2 + 0.75 * q**3,
                            0.25 * np.clip(2 - q, 0.0, None) ** 3)
