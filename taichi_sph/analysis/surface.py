"""Where the water is: the kernel fluid fraction of the particles, and the free-surface
elevation it gives, robust to spray (plain numpy and scipy).

At a horizontal position x the surface is where the kernel-weighted fluid fraction

    phi(x, y) = sum_j V_j W(|(x, y) - x_j|, h),   V_j = dx^2,

falls below 1/2, going up from the first wet level (phi >= 1/2) of the column: the top of the
water that is connected to the bed. A lone drop of spray has phi = V W(0) = 0.27 < 1/2 and is not
seen; a plunging jet over an air pocket is seen at the pocket's lower edge, as a resistance
gauge that is wetted from below would see it.
"""

import math

import numpy as np
from scipy.spatial import cKDTree

from ..sph.kernel_numpy import KAPPA, cubic_spline

#: Most (particle, level) terms that ``column_fraction`` holds at once (bounds its memory).
PAIR_LEVELS_PER_CHUNK = 100_000


def free_surface(pos: np.ndarray, dx: float, xs, *, h: float) -> np.ndarray:
    """Height y of the free surface above each x in xs [m]; NaN where the column is dry.

    The columns are scanned at dy = dx/2 (phi varies on the kernel's scale 2h), all at once,
    from the lowest particle to 2h above the highest; then each crossing is resolved at dx/16
    inside its bracketing step and interpolated linearly.
    """
    pos = np.asarray(pos, float).reshape(-1, 2)
    pos = pos[np.isfinite(pos).all(axis=1)]
    xs = np.atleast_1d(np.asarray(xs, float))
    out = np.full(len(xs), np.nan)
    if not len(pos) or not len(xs):
        return out
    coarse, fine, R = dx / 2, dx / 16, KAPPA * h
    ys = np.arange(pos[:, 1].min(), pos[:, 1].max() + R + coarse, coarse)
    sorted_xy = _by_x(pos)
    wet = _column_fraction(sorted_xy, dx, h, xs, ys[0], coarse, len(ys)) >= 0.5  # [ys, xs]
    first_wet = np.argmax(wet, axis=0)
    above = ~wet & (np.arange(len(ys))[:, None] > first_wet[None, :])
    k = np.argmax(above, axis=0)  # first dry level above the connected column
    ok = wet.any(axis=0) & above.any(axis=0)
    if not ok.any():
        return out
    y_lo = ys[k[ok] - 1]
    pf = _column_fraction(sorted_xy, dx, h, xs[ok], y_lo, fine, 9)  # [9, n]: the bracketing step
    j = np.maximum(np.argmax(pf < 0.5, axis=0), 1)
    n = np.arange(pf.shape[1])
    p0, p1 = pf[j - 1, n], pf[j, n]
    out[ok] = y_lo + fine * (j - 1) + fine * (p0 - 0.5) / (p0 - p1)
    return out


def fluid_fraction(pos, dx, h, xs, ys):
    """Kernel fluid fraction phi(x, y) = sum_j dx^2 W(|(x, y) - x_j|, h) on the grid xs x ys.

    pos: (N, 2) particle positions [m]; dx: particle spacing (V_j = dx^2); h: smoothing
    length [m]; xs: column positions (any order); ys: evenly spaced increasing levels (as
    np.arange gives). Returns phi[len(ys), len(xs)]; ~1 inside the water, 1/2 at its
    surface, 0 further than 2h from every particle.
    """
    ys = np.atleast_1d(np.asarray(ys, float))
    dy = float(ys[1] - ys[0]) if len(ys) > 1 else 1.0
    if dy <= 0 or (len(ys) > 2 and not np.allclose(np.diff(ys), dy, rtol=1e-9, atol=0.0)):
        raise ValueError("fluid_fraction: ys must be evenly spaced and increasing")
    return column_fraction(pos, dx, h, xs, ys[0], dy, len(ys))


def column_fraction(pos, dx, h, xc, y0, dy, n):
    """The fluid fraction phi at n evenly spaced levels of each column: at the points
    (xc[c], y0[c] + k dy), k = 0 .. n-1 (y0 one value or one per column). Returns
    phi[n, len(xc)].

    The sum is taken from the particles' side: the particles within 2h of a column in x
    (one sort, one binary search per column), each adding dx^2 W to the levels of the column
    that it reaches (at most 4h / dy + 1): the sum of ``fluid_fraction_at`` over the same
    points without a search per point.
    """
    pos = np.asarray(pos, float).reshape(-1, 2)
    return _column_fraction(_by_x(pos[np.isfinite(pos).all(axis=1)]), dx, h, xc, y0, dy, n)


def _by_x(pos):
    """x and y of the particles, sorted by x."""
    order = np.argsort(pos[:, 0], kind="stable")
    return pos[order, 0], pos[order, 1]


def _column_fraction(sorted_xy, dx, h, xc, y0, dy, n):
    px, py = sorted_xy
    xc = np.atleast_1d(np.asarray(xc, float))
    y0 = np.broadcast_to(np.asarray(y0, float), xc.shape)
    ncol, R = len(xc), KAPPA * h
    phi = np.zeros(n * ncol)
    if not len(px) or not ncol or n < 1:
        return phi.reshape(n, ncol)
    lo = np.searchsorted(px, xc - R, "left")
    count = np.searchsorted(px, xc + R, "right") - lo
    K = min(int(math.floor(2 * R / dy)) + 1, n)  # the most levels one particle reaches
    o = np.arange(K)[:, None]
    o_dy = (dy * o).astype(np.float32)
    chunks = max(1, int(math.ceil(int(count.sum()) * K / PAIR_LEVELS_PER_CHUNK)))
    for cols in np.array_split(np.arange(ncol), min(chunks, ncol)):
        c = np.repeat(cols, count[cols])  # (column, particle) pairs within 2h in x
        first = np.cumsum(count[cols]) - count[cols]
        j = np.repeat(lo[cols] - first, count[cols]) + np.arange(len(c))
        rx2 = ((px[j] - xc[c]) ** 2).astype(np.float32)
        yrel = py[j] - y0[c]
        kmin = np.maximum(np.ceil((yrel - R) / dy), 0).astype(np.int64)
        span = np.minimum(np.floor((yrel + R) / dy), n - 1).astype(np.int64) - kmin
        # [K, pairs]: to the levels kmin + o a particle reaches, in float32 from here (half
        # the time; a surface height moves by 2e-9 m)
        d = (yrel - dy * kmin).astype(np.float32) - o_dy
        w = cubic_spline(np.sqrt(rx2 + d * d), h) * (o <= span)
        cell = np.minimum(kmin * ncol + c + ncol * o, n * ncol - 1)  # (a weight 0 if clipped)
        phi += np.bincount(cell.ravel(), weights=w.ravel(), minlength=n * ncol)
    return dx * dx * phi.reshape(n, ncol)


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
