"""The kernels of ``kernel.py`` in plain numpy, for code that runs without Taichi (the
free-surface gauges and profiles, the artificial-pressure reference value W(dx)).

Monaghan's cubic spline in 2D (docs/references.md 4.1), q = r/h, sigma = 10 / (7 pi h^2):

    W(r, h) = sigma (1 - 1.5 q^2 + 0.75 q^3)   0 <= q < 1
            = sigma / 4 (2 - q)^3             1 <= q < 2
            = 0                                q >= 2

The Wendland C2 kernel in 2D (Wendland 1995; docs/references.md 4.11), sigma = 7 / (4 pi h^2):

    W(r, h) = sigma (1 - q/2)^4 (2 q + 1)      0 <= q < 2,   0 beyond
"""

import math

import numpy as np

KAPPA = 2.0  #: support radius in units of h


def cubic_spline(r, h):
    """Cubic spline W(r, h), vectorised over r, as sigma/4 ((2 - q)+^3 - 4 (1 - q)+^3): the
    two pieces above in one expression without a branch (the analyses evaluate it ~1e8 times
    a run). In float32 for a float32 array r (twice as fast), else in float64."""
    r = np.asarray(r)
    q = (r if r.dtype == np.float32 else r.astype(float)) / h
    a = np.maximum(2.0 - q, 0.0)
    b = np.maximum(1.0 - q, 0.0)
    return (2.5 / (7.0 * math.pi * h * h)) * (a * a * a - 4.0 * (b * b * b))


def wendland_c2(r, h):
    """Wendland C2 W(r, h), vectorised over r."""
    q = np.asarray(r, float) / h
    return 7.0 / (4.0 * math.pi * h * h) * np.clip(1 - 0.5 * q, 0.0, None) ** 4 * (2 * q + 1)


KERNELS = {"cubic": cubic_spline, "wendland": wendland_c2}
