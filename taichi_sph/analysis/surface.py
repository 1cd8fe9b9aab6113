"""Where the water is: the kernel fluid fraction of the particles, and the free-surface
elevation it gives, robust to spray (plain numpy and scipy).

At a horizontal position x the surface is where the kernel-weighted fluid fraction

    phi(x, y) = sum_j V_j W(|(x, y) - x_j|, h),   V_j = dx^2,

falls below 1/2, going up from the first wet level (phi >= 1/2) of the column: the top of the
water that is connected to the bed. A lone drop of spray has phi = V W(0) = 0.27 < 1/2 and is not
seen; a plunging jet over an air pocket is seen at the pocket's lower edge, as a resistance
gauge that is wetted from below would see it.
"""

import numpy as np
from scipy.spatial import cKDTree

from ..sph.kernel_numpy import KAPPA, cubic_spline

#: Most grid points of one fluid-fraction evaluation in ``free_surface`` (bounds its memory).
CHUNK_POINTS = 40_000


def free_surface(pos: np.ndarray, dx: float, xs, *, h: float) -> np.ndarray:
    """Height y of the free surface above each x in xs [m]; NaN where the column is dry.

    The columns are scanned at dy = dx/2 (phi varies on the kernel's scale 2h), all at once on
    one grid per chunk of columns; then each crossing is resolved at dx/16 inside its
    bracketing step and interpolated linearly.
    """
    pos = np.asarray(pos, float).reshape(-1, 2)
    pos = pos[np.isfinite(pos).all(axis=1)]
    xs = np.atleast_1d(np.asarray(xs, float))
    out = np.full(len(xs), np.nan)
    if not len(pos) or not len(xs):
        return out
    coarse, fine, R = dx / 2, dx / 16, KAPPA * h
    order = np.argsort(xs)
    ys_all = np.arange(pos[:, 1].min(), pos[:, 1].max() + R + coarse, coarse)
    per_chunk = max(1, CHUNK_POINTS // len(ys_all))
    for start in range(0, len(xs), per_chunk):
        cols = order[start:start + per_chunk]
        xc = xs[cols]
        near = pos[(pos[:, 0] >= xc.min() - R) & (pos[:, 0] <= xc.max() + R)]
        if not len(near):
            continue
        ys = ys_all[(ys_all >= near[:, 1].min() - coarse)
                    & (ys_all <= near[:, 1].max() + R + coarse)]
        phi = fluid_fraction(near, dx, h, xc, ys)  # [len(ys), len(xc)]
        wet = phi >= 0.5
        first_wet = np.argmax(wet, axis=0)
        above = ~wet & (np.arange(len(ys))[:, None] > first_wet[None, :])
        k = np.argmax(above, axis=0)  # first dry level above the connected column
        ok = wet.any(axis=0) & above.any(axis=0)
        if not ok.any():
            continue
        y_lo = ys[k[ok] - 1]
        yf = y_lo[None, :] + fine * np.arange(9)[:, None]  # [9, n]: the bracketing step
        pts = np.column_stack([np.broadcast_to(xc[ok], yf.shape).ravel(), yf.ravel()])
        pf = fluid_fraction_at(pts, near, dx, h).reshape(yf.shape)
        j = np.maximum(np.argmax(pf < 0.5, axis=0), 1)
        n = np.arange(pf.shape[1])
        p0, p1 = pf[j - 1, n], pf[j, n]
        out[cols[ok]] = yf[j - 1, n] + fine * (p0 - 0.5) / (p0 - p1)
    return out


def fluid_fraction(pos, dx, h, xs, ys):
    """Kernel fluid fraction phi(x, y) = sum_j dx^2 W(|(x, y) - x_j|, h) on the grid xs x ys.

    pos: (N, 2) particle positions [m]; dx: particle spacing (V_j = dx^2); h: smoothing
    length [m]; xs, ys: grid coordinates (any order). Returns phi[len(ys), len(xs)]; ~1 inside
    the water, 1/2 at its surface, 0 further than 2h from every particle.
    """
    xs = np.atleast_1d(np.asarray(xs, float))
    ys = np.atleast_1d(np.asarray(ys, float))
    X, Y = np.meshgrid(xs, ys)
    return fluid_fraction_at(np.column_stack([X.ravel(), Y.ravel()]), pos, dx, h).reshape(
        len(ys), len(xs))


def fluid_fraction_at(points, pos, dx, h):
    """The fluid fraction phi at each of the (M, 2) ``points``; the pairs within 2h come from
    two k-d trees (scipy.spatial.cKDTree.sparse_distance_matrix)."""
    points = np.asarray(points, float).reshape(-1, 2)
    phi = np.zeros(len(points))
    pos = np.asarray(pos, float).reshape(-1, 2)
    pos = pos[np.isfinite(pos).all(axis=1)]
    R = KAPPA * h
    if len(points) and len(pos):
        lo, hi = points.min(axis=0) - R, points.max(axis=0) + R
        pos = pos[np.all((pos >= lo) & (pos <= hi), axis=1)]
        if len(pos):
            pairs = cKDTree(points).sparse_distance_matrix(cKDTree(pos), R,
                                                           output_type="coo_matrix")
            phi = dx * dx * np.bincount(pairs.row, weights=cubic_spline(pairs.data, h),
                                        minlength=len(points))
    return phi


def wall_force(pos, p, dx, h, x_wall, *, dy=None):
    """Horizontal pressure force per metre of span [N/m] on a vertical wall at x = x_wall with
    the fluid on its +x side: F = integral of p(x_wall, y) dy up the wetted wall, the pressure
    at points dy (dx/2) apart interpolated from the fluid particles within 2h by a Shepard
    (normalised) kernel sum, which extrapolates across the wall's one-sided support. A point
    counts as wetted where the fluid fraction there is at least 1/4 (half the value at a flat
    wall, as 1/2 of the free surface is half the bulk's 1)."""
    pos, p = np.asarray(pos, float), np.asarray(p, float)
    R = KAPPA * h
    near = (pos[:, 0] >= x_wall - R) & (pos[:, 0] <= x_wall + R)
    q, pq = pos[near], p[near]
    if len(q) == 0:
        return 0.0
    dy = 0.5 * dx if dy is None else dy
    ys = np.arange(0.5 * dy, q[:, 1].max() + R, dy)
    w = cubic_spline(np.hypot(x_wall - q[None, :, 0], ys[:, None] - q[None, :, 1]), h)
    phi = dx * dx * w.sum(axis=1)
    wet = phi >= 0.25
    p_wall = (w * pq[None, :]).sum(axis=1) / np.where(wet, w.sum(axis=1), 1.0)
    return float(np.sum(p_wall[wet]) * dy)
