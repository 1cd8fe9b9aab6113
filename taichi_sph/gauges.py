"""Free-surface elevation from the particles, robust to spray (plain numpy).

At a horizontal position x the surface is where the kernel-weighted fluid fraction

    phi(x, y) = sum_j V_j W(|(x, y) - x_j|, h),   V_j = dx^2,

falls below 1/2, going up from the first wet level (phi >= 1/2) of the column: the top of the
water that is connected to the bed. A lone drop of spray has phi = V W(0) = 0.27 < 1/2 and is not
seen; a plunging jet over an air pocket is seen at the pocket's lower edge, as a resistance
gauge that is wetted from below would see it.
"""

import numpy as np

from .smoothing_kernel import cubic_spline


def _phi(x, ys, near, dx, h):
    """Fluid fraction at (x, y) for each y in ys, from the particles ``near`` x."""
    r = np.hypot(x - near[:, 0][None, :], ys[:, None] - near[:, 1][None, :])
    return dx * dx * cubic_spline(r, h).sum(axis=1)


def free_surface(pos: np.ndarray, dx: float, xs, *, h: float) -> np.ndarray:
    """Height y of the free surface above each x in xs [m]; NaN where the column is dry.

    The column is scanned at dy = dx/2 (phi varies on the kernel's scale 2h = 2.6 dx), then
    the crossing is resolved at dx/16 inside the bracketing step and interpolated linearly.
    """
    pos = pos[np.isfinite(pos).all(axis=1)]
    xs = np.atleast_1d(np.asarray(xs, float))
    out = np.full(len(xs), np.nan)
    coarse, fine = dx / 2, dx / 16
    order = np.argsort(pos[:, 0])
    px = pos[order, 0]
    for n, x in enumerate(xs):
        lo, hi = np.searchsorted(px, [x - 2 * h, x + 2 * h])
        near = pos[order[lo:hi]]
        if len(near) == 0:
            continue
        ys = np.arange(near[:, 1].min(), near[:, 1].max() + 2 * h + coarse, coarse)
        phi = _phi(x, ys, near, dx, h)
        wet = np.flatnonzero(phi >= 0.5)
        if len(wet) == 0:
            continue
        below = wet[0] + np.flatnonzero(phi[wet[0]:] < 0.5)
        if len(below) == 0:
            continue
        k = below[0]  # first dry level above the connected column: refine the crossing
        yf = ys[k - 1] + fine * np.arange(9)
        pf = _phi(x, yf, near, dx, h)
        j = max(int(np.argmax(pf < 0.5)), 1)
        out[n] = yf[j - 1] + fine * (pf[j - 1] - 0.5) / (pf[j - 1] - pf[j])
    return out


class GaugeWriter:
    """Appends eta(t) at the gauges to gauges.csv as the run goes."""

    def __init__(self, path, names, xs, still_water_level, dx, h, append=False):
        self.path, self.xs, self.swl, self.dx, self.h = path, np.asarray(xs), still_water_level, dx, h
        if not append:
            path.write_text("t," + ",".join(names) + "\n")

    def sample(self, t: float, fluid_pos: np.ndarray) -> np.ndarray:
        eta = free_surface(fluid_pos, self.dx, self.xs, h=self.h) - self.swl
        with open(self.path, "a") as f:
            f.write(f"{t:.6f}," + ",".join(f"{e:.6f}" for e in eta) + "\n")
        return eta


def read_gauges(path) -> tuple[np.ndarray, list[str], np.ndarray]:
    """gauges.csv as (t, names, eta[n_samples, n_gauges])."""
    with open(path) as f:
        names = f.readline().strip().split(",")[1:]
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return data[:, 0], names, data[:, 1:]
