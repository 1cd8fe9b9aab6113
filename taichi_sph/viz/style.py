"""What every picture of a run shares: the colour map and fonts, nice colour-scale limits,
the time stamp, walls drawn as bands on their solid side with the paddle where it stands,
and saving a figure atomically."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.collections import PolyCollection

from ..rundir import atomic_write
from ..sph.kinds import Kind

CMAP = "turbo"
FONT = 9
WALL_FACE = "0.78"
WALL_LINE = "0.30"
_NICE = (1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0)


def frame_title(t: float) -> str:
    """The time stamp of a frame: ``"t = 1.234 s"``."""
    return f"t = {float(t):.3f} s"


def nice_ceil(v: float, floor: float = 1e-3) -> float:
    """Smallest number of the form {1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8} x 10^k that is >= v;
    ``floor`` if v is not positive (or not finite)."""
    v = float(v)
    if not math.isfinite(v) or v <= 0.0:
        return floor
    e = math.floor(math.log10(v))
    m = v / 10.0**e
    for n in _NICE:
        if n >= m * (1.0 - 1e-12):
            return float(f"{n * 10.0**e:.12g}")
    return float(f"{10.0 ** (e + 1):.12g}")


def _polyline_centroid_x(points: np.ndarray) -> float:
    seg = np.diff(points, axis=0)
    length = np.hypot(seg[:, 0], seg[:, 1])
    if points.shape[0] < 2 or length.sum() == 0:
        return float(points[:, 0].mean())
    mid = 0.5 * (points[:-1, 0] + points[1:, 0])
    return float((mid * length).sum() / length.sum())


def paddle_shift(snapshot: dict, summary: dict) -> float:
    """How far (m, in x) the moving wall stands from its t = 0 polyline in this snapshot:
    mean x of the kind-2 particles minus the centroid x of the moving polylines."""
    kind = snapshot.get("kind")
    moving = [np.asarray(w["points"], float) for w in summary.get("walls", [])
              if w.get("moving")]
    if kind is None or not moving:
        return 0.0
    xs = snapshot["pos"][kind == Kind.PADDLE, 0]
    xs = xs[np.isfinite(xs)]
    if xs.size == 0:
        return 0.0
    return float(xs.mean() - np.mean([_polyline_centroid_x(p) for p in moving]))


def wall_band(points, thickness: float) -> list[np.ndarray]:
    """Polygons filling a band of ``thickness`` on the solid side (the right of the direction
    of travel) of a wall polyline: one quad per segment plus a wedge at each vertex."""
    pts = np.asarray(points, float)
    polys, normals = [], []
    for p, q in zip(pts[:-1], pts[1:]):
        t = q - p
        n = np.hypot(*t)
        if n == 0:
            continue
        nr = np.array([t[1], -t[0]]) / n * thickness
        polys.append(np.array([p, q, q + nr, p + nr]))
        normals.append((p, q, nr))
    for (_, _, n0), (p, _, n1) in zip(normals[:-1], normals[1:]):
        polys.append(np.array([p, p + n0, p + n1]))
    return polys


def draw_walls(ax, summary, thickness, shift=0.0, y_offset=0.0, moving=False, **kw):
    polys = []
    for w in summary.get("walls", []):
        if bool(w.get("moving")) != moving:
            continue
        pts = np.asarray(w["points"], float) + np.array([shift, -y_offset])
        polys.extend(wall_band(pts, thickness))
        ax.plot(pts[:, 0], pts[:, 1], color=WALL_LINE, lw=1.0, zorder=2.5)
    if polys:
        ax.add_collection(PolyCollection(polys, facecolors=kw.get("face", WALL_FACE),
                                         edgecolors=kw.get("face", WALL_FACE),
                                         linewidths=0.3, zorder=1))


def save_figure(fig, path, dpi) -> Path:
    """Write a matplotlib Figure (no pyplot) as PNG to path, atomically; returns the path."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(fig)
    atomic_write(path, lambda f: fig.savefig(f, format="png", dpi=dpi, facecolor="white"))
    return path
