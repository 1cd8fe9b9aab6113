"""Headless rendering of a run directory: velocity frames, GIF, surface profiles, vectors.

Everything here reads only the run directory (``summary.json`` and ``snapshots/*.npz``, see
``docs/run_directory.md``), never the solver, so it can be rerun on an old run, on a machine
without a display or a GPU. It uses numpy, matplotlib (``Figure`` + ``FigureCanvasAgg``
directly: no pyplot, no global state, no display) and imageio for the GIF.

Public API
----------
``render_run(run_dir, *, zoom=None, fps=10, width=960, height=None, vmax=None, every=1,
gif=True) -> dict``
    One PNG per used snapshot, ``frames/NNNNN.png`` (NNNNN = the snapshot index), and
    ``animation.gif``. Fluid particles are square markers coloured by speed |u| on one fixed
    colour scale for the whole run (``vmax``; default the 99.5th percentile of fluid |u| over
    all used snapshots, rounded up by :func:`nice_ceil`). ``zoom = (x_min, x_max, y_min,
    y_max)`` in metres (default: the whole ``domain``); ``every`` uses every n-th snapshot.
    Returns ``{"frames", "gif", "vmax", "times", "indices", "titles", "size", "window",
    "axes_px"}``; ``axes_px = (left, top, right, bottom)`` is the plotting area in image
    pixels (origin top left), so a point (x, y) in metres is at column
    ``left + (x - x0) / (x1 - x0) * (right - left)``, row ``top + (y1 - y) / (y1 - y0) *
    (bottom - top)`` with ``window = (x0, x1, y0, y1)``.
``render_frame(snapshot, summary, path, *, vmax, zoom=None, width=960, height=None) -> dict``
    One such PNG from a loaded snapshot; returns the same per-frame information.
``FrameRenderer``
    The reusable figure behind both (built once, then only offsets/colours/title change).
``frame_title(t)``
    The time stamp text of a frame, ``"t = 1.234 s"``.
``load_summary(run_dir)``, ``load_snapshot(path)``, ``snapshot_entries(run_dir, summary)``
    Readers (``load_snapshot`` gives a dict of arrays; ``t`` is a 0-d array).
``free_surface(pos, dx, xs, *, h=None, y_bed=None) -> eta``
    Surface height at each x from particle positions: the highest y where the kernel
    fluid fraction phi = sum_j dx^2 W(r, h) crosses 0.5 (2D cubic spline, support 2h),
    searched on a vertical grid of spacing dx/8; NaN where there is no fluid.
``plot_profiles(run_dir, times, path, *, x_range=None) -> dict``
    Stacked free-surface profiles eta(x) at the snapshots nearest to ``times``, beach drawn.
``plot_velocity_vectors(run_dir, t, path, *, zoom=None, stride=1) -> dict``
    Fluid velocity vectors near time t coloured by |u|, the largest speed marked.
``make_gif(frame_paths, gif_path, fps)``
    An endlessly looping GIF of PNG frames.

Conventions: the still-water line is drawn at ``y = still_water_level`` (the geometry puts
the bed at the paddle at y = 0); the moving wall (``"moving": true``, the paddle) is drawn at
its current position, its t = 0 polyline shifted in x by the mean x of the kind-2 particles
minus the polyline's centroid x (boundary particles lie on their wall polylines).
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from matplotlib.collections import PolyCollection
from matplotlib.colors import Normalize
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.cm import ScalarMappable
from matplotlib.figure import Figure
from PIL import Image

from .gauges import free_surface
from .rundir import load_snapshot, load_summary

FLUID, WALL, PADDLE = 0, 1, 2
CMAP = "turbo"
DPI = 100
FONT = 9
WALL_FACE = "0.78"
WALL_LINE = "0.30"
BOUNDARY_COLOUR = "0.45"
# Layout of a frame in pixels (the axes box between them follows the window's aspect).
_LEFT, _RIGHT, _TOP = 64, 22, 30
_BOTTOM = 100  # x tick labels + x label, then the horizontal colour bar and its label
_CBAR_GAP, _CBAR_H = 48, 12
_NICE = (1.0, 1.2, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 6.0, 8.0, 10.0)


# ---------------------------------------------------------------------------------- readers
def snapshot_entries(run_dir, summary: dict | None = None) -> list[dict]:
    """The run's snapshots as ``[{index, t, path}]`` sorted by index.

    From ``summary["snapshots"]`` (``file`` relative to the run directory, or to its
    ``snapshots/``); if the summary lists none (a run still going), from the files present.
    """
    run_dir = Path(run_dir)
    summary = load_summary(run_dir) if summary is None else summary
    out = []
    for s in summary.get("snapshots") or []:
        p = run_dir / s["file"]
        if not p.exists() and (run_dir / "snapshots" / Path(s["file"]).name).exists():
            p = run_dir / "snapshots" / Path(s["file"]).name
        out.append({"index": int(s["index"]), "t": float(s["t"]), "path": p})
    if not out:
        for p in sorted((run_dir / "snapshots").glob("*.npz")):
            try:
                index = int(p.stem)
            except ValueError:
                continue
            out.append({"index": index, "t": float(load_snapshot(p)["t"]), "path": p})
    return sorted(out, key=lambda s: s["index"])


def _nearest(entries: list[dict], t: float) -> dict:
    if not entries:
        raise FileNotFoundError("the run directory has no snapshots")
    return min(entries, key=lambda s: abs(s["t"] - t))


# ---------------------------------------------------------------------------------- helpers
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


def _fluid_speed(snap: dict) -> np.ndarray:
    kind = snap.get("kind")
    vel = snap["vel"] if kind is None else snap["vel"][kind == FLUID]
    s = np.hypot(vel[:, 0], vel[:, 1])
    return s[np.isfinite(s)]


def auto_vmax(snapshots) -> float:
    """The run's fixed colour-scale top: ``nice_ceil`` of the 99.5th percentile of fluid |u|
    pooled over all given snapshots (dicts or npz paths); 1e-3 if all are zero."""
    speeds = [_fluid_speed(load_snapshot(s) if not isinstance(s, dict) else s)
              for s in snapshots]
    speeds = np.concatenate(speeds) if speeds else np.zeros(0)
    if speeds.size == 0:
        return nice_ceil(0.0)
    return nice_ceil(np.percentile(speeds, 99.5))


def _window(summary: dict, zoom) -> tuple[float, float, float, float]:
    if zoom is None:  # the tank: its walls, with a margin of 4 % of its length
        pts = np.concatenate([np.asarray(w["points"], float) for w in summary["walls"]])
        margin = 0.04 * (pts[:, 0].max() - pts[:, 0].min())
        zoom = (pts[:, 0].min() - margin, pts[:, 0].max() + margin,
                pts[:, 1].min() - margin, pts[:, 1].max() + margin)
    x0, x1, y0, y1 = (float(v) for v in zoom)
    if not (x1 > x0 and y1 > y0):
        raise ValueError(f"zoom/domain window {zoom} must have x_max > x_min, y_max > y_min")
    return x0, x1, y0, y1


def _even(n: float) -> int:
    n = int(math.ceil(n - 1e-9))
    return n + (n % 2)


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
    xs = snapshot["pos"][kind == PADDLE, 0]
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
    for (_, q, n0), (p, _, n1) in zip(normals[:-1], normals[1:]):
        polys.append(np.array([p, p + n0, p + n1]))
    return polys


# ---------------------------------------------------------------------------------- frames
class FrameRenderer:
    """One Agg figure for the frames of a run; ``draw(snapshot, path)`` only updates the
    particle offsets and colours, the paddle and the title, so frames are cheap: the static
    part (axes, ticks, fixed walls, colour bar) is drawn once and kept as a background, and
    each frame redraws only the changing artists onto it (blitting)."""

    def __init__(self, summary: dict, *, vmax: float, zoom=None, width: int = 960,
                 height: int | None = None, cmap: str = CMAP):
        self.summary = summary
        self.vmax = float(vmax)
        self.window = x0, x1, y0, y1 = _window(summary, zoom)
        self.dx = float(summary["dx"])
        width = int(width)
        if width < _LEFT + _RIGHT + 50:
            raise ValueError(f"width {width} px is too small for a frame")
        wx, wy = x1 - x0, y1 - y0
        avail_w = width - _LEFT - _RIGHT
        if height is None:
            ppm = avail_w / wx
            height = _even(_TOP + _BOTTOM + ppm * wy)
        else:
            height = _even(height)
            avail_h = height - _TOP - _BOTTOM
            if avail_h < 10:
                raise ValueError(f"height {height} px is too small for a frame")
            ppm = min(avail_w / wx, avail_h / wy)
        self.size = (width, height)
        ax_w, ax_h = ppm * wx, ppm * wy
        left = _LEFT + 0.5 * (avail_w - ax_w)
        top = _TOP + 0.5 * (height - _TOP - _BOTTOM - ax_h)
        bottom_px = height - top - ax_h  # from the image bottom
        # +1e-6 px so that int(inches * dpi) is exactly the requested size
        fig = Figure(figsize=((width + 1e-6) / DPI, (height + 1e-6) / DPI), dpi=DPI)
        self.fig, self.canvas = fig, FigureCanvasAgg(fig)
        fig.patch.set_facecolor("white")
        ax = fig.add_axes([left / width, bottom_px / height, ax_w / width, ax_h / height])
        self.ax = ax
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal", adjustable="box", anchor="C")
        ax.set_autoscale_on(False)
        ax.set_facecolor("white")
        ax.tick_params(labelsize=FONT - 1)
        ax.set_xlabel("x [m]", fontsize=FONT)
        ax.set_ylabel("y [m]", fontsize=FONT)
        self.ppm = ppm
        self.axes_px = (left, top, left + ax_w, top + ax_h)

        # walls: a grey band on the solid side, the polyline as a dark line
        band = max(2.0 * float(summary.get("h", 1.3 * self.dx)), 3.0 / ppm)
        fixed, self._moving = [], []
        for w in summary.get("walls", []):
            pts = np.asarray(w["points"], float)
            if w.get("moving"):
                self._moving.append((pts, wall_band(pts, band)))
            else:
                fixed.extend(wall_band(pts, band))
                ax.plot(pts[:, 0], pts[:, 1], color=WALL_LINE, lw=1.0, zorder=2.5)
        if fixed:
            ax.add_collection(PolyCollection(fixed, facecolors=WALL_FACE, edgecolors=WALL_FACE,
                                             linewidths=0.3, zorder=1))
        self._paddle_band = self._paddle_lines = None
        if self._moving:
            self._paddle_band = PolyCollection([b for _, bs in self._moving for b in bs],
                                               facecolors="0.60", edgecolors="0.60",
                                               linewidths=0.3, zorder=1.5)
            ax.add_collection(self._paddle_band)
            self._paddle_lines = [ax.plot(p[:, 0], p[:, 1], color="0.15", lw=1.4,
                                          zorder=2.6)[0] for p, _ in self._moving]
            dynamic = [self._paddle_band, *self._paddle_lines]
        else:
            dynamic = []

        swl = summary.get("still_water_level")
        if swl is not None:  # above the particles, so redrawn each frame
            dynamic.append(ax.axhline(float(swl), color="0.15", lw=0.8, ls=(0, (5, 3)),
                                      zorder=4))
            dynamic.append(ax.text(x0, float(swl), " SWL", fontsize=FONT - 2, color="0.15",
                                   va="bottom", ha="left", zorder=4))

        # particles: marker side in points = metres * pixels/metre * 72/dpi
        pt = 72.0 / DPI
        side_f = max(1.5 * self.dx * ppm, 1.5)  # 1.5 dx: no gaps between disordered particles
        side_b = max(0.5 * self.dx * ppm, 1.0)
        self.marker_px = side_f
        self.norm = Normalize(0.0, self.vmax)
        empty = np.zeros((0, 2))
        self._bnd = ax.scatter(empty[:, 0], empty[:, 1], s=(side_b * pt) ** 2, marker="s",
                               c=BOUNDARY_COLOUR, linewidths=0, rasterized=True, zorder=2)
        self._fluid = ax.scatter(empty[:, 0], empty[:, 1], c=np.zeros(0), cmap=cmap,
                                 norm=self.norm, s=(side_f * pt) ** 2, marker="s",
                                 linewidths=0, rasterized=True, zorder=3)

        case = summary.get("case")
        if case:
            ax.set_title(str(case), loc="left", fontsize=FONT)
        self._title = ax.set_title("", loc="right", fontsize=FONT + 1)

        # horizontal colour bar below the axes, at most 480 px long, right-aligned
        cb_w = min(ax_w, 480.0)
        cb_bottom = bottom_px - _CBAR_GAP - _CBAR_H
        cax = fig.add_axes([(left + ax_w - cb_w) / width, cb_bottom / height,
                            cb_w / width, _CBAR_H / height])
        sm = ScalarMappable(norm=self.norm, cmap=cmap)
        cb = fig.colorbar(sm, cax=cax, orientation="horizontal", extend="max")
        cb.set_label("|u| [m/s]", fontsize=FONT)
        cb.ax.tick_params(labelsize=FONT - 1)
        self.colorbar = cb

        self._dynamic = sorted([self._bnd, self._fluid, self._title, *dynamic],
                               key=lambda a: a.get_zorder())
        for a in self._dynamic:
            a.set_animated(True)  # left out of the full draw: the background
        self.canvas.draw()
        self._background = self.canvas.copy_from_bbox(fig.bbox)
        bb = ax.get_window_extent()  # after the draw: the box the aspect rule settled on
        self.axes_px = (bb.x0, height - bb.y1, bb.x1, height - bb.y0)

    def draw(self, snapshot: dict, path=None) -> dict:
        """Render one snapshot; write it as PNG to ``path`` if given. Returns the frame's
        ``{"path", "t", "title", "image" (H x W x 3 uint8), "size", "window", "axes_px"}``."""
        x0, x1, y0, y1 = self.window
        pos = np.asarray(snapshot["pos"], float)
        vel = np.asarray(snapshot["vel"], float)
        kind = snapshot.get("kind")
        kind = np.zeros(len(pos), int) if kind is None else np.asarray(kind)
        m = 2.0 * self.dx
        inside = ((pos[:, 0] > x0 - m) & (pos[:, 0] < x1 + m)
                  & (pos[:, 1] > y0 - m) & (pos[:, 1] < y1 + m))
        f = inside & (kind == FLUID)
        b = inside & (kind != FLUID)
        self._fluid.set_offsets(pos[f])
        self._fluid.set_array(np.hypot(vel[f, 0], vel[f, 1]))
        self._bnd.set_offsets(pos[b])
        if self._moving:
            shift = np.array([paddle_shift(snapshot, self.summary), 0.0])
            self._paddle_band.set_verts([b_ + shift for _, bs in self._moving for b_ in bs])
            for line, (pts, _) in zip(self._paddle_lines, self._moving):
                line.set_data(pts[:, 0] + shift[0], pts[:, 1])
        t = float(snapshot["t"])
        self._title.set_text(frame_title(t))
        self.canvas.restore_region(self._background)
        for a in self._dynamic:
            self.ax.draw_artist(a)
        image = np.asarray(self.canvas.buffer_rgba())[..., :3].copy()
        if path is not None:
            path = Path(path)
            path.parent.mkdir(parents=True, exist_ok=True)
            Image.fromarray(image).save(path, format="PNG", compress_level=1)
        return {"path": path, "t": t, "title": self._title.get_text(), "image": image,
                "size": self.size, "window": self.window, "axes_px": self.axes_px}


def render_frame(snapshot: dict, summary: dict, path, *, vmax: float, zoom=None,
                 width: int = 960, height: int | None = None) -> dict:
    """Write one velocity-coloured PNG of ``snapshot`` to ``path`` (see the module doc);
    returns ``{"path", "t", "title", "size", "window", "axes_px", "vmax"}``."""
    info = FrameRenderer(summary, vmax=vmax, zoom=zoom, width=width, height=height).draw(
        snapshot, path)
    info.pop("image")
    info["vmax"] = float(vmax)
    return info


def render_run(run_dir, *, zoom=None, fps: float = 10, width: int = 960,
               height: int | None = None, vmax: float | None = None, every: int = 1,
               gif: bool = True) -> dict:
    """Render every ``every``-th snapshot of a run directory to ``frames/NNNNN.png`` and
    (``gif``) ``animation.gif``, on one fixed |u| colour scale (module doc)."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    entries = snapshot_entries(run_dir, summary)[:: max(1, int(every))]
    if not entries:
        raise FileNotFoundError(f"{run_dir} has no snapshots to render")
    if vmax is None:
        vmax = auto_vmax([e["path"] for e in entries])
    vmax = float(vmax)
    renderer = FrameRenderer(summary, vmax=vmax, zoom=zoom, width=width, height=height)
    frames, titles, times, images = [], [], [], []
    for e in entries:
        info = renderer.draw(load_snapshot(e["path"]),
                             run_dir / "frames" / f"{e['index']:05d}.png")
        frames.append(info["path"])
        titles.append(info["title"])
        times.append(info["t"])
        if gif:
            images.append(info["image"])
    gif_path = None
    if gif:
        gif_path = run_dir / "animation.gif"
        _save_gif(images, gif_path, fps)
    return {"frames": frames, "gif": gif_path, "vmax": vmax, "times": times,
            "indices": [e["index"] for e in entries], "titles": titles,
            "size": renderer.size, "window": renderer.window, "axes_px": renderer.axes_px}


def _save_gif(images, gif_path, fps: float):
    import imageio.v3 as iio

    if not images:
        raise ValueError("no frames for the GIF")
    gif_path = Path(gif_path)
    gif_path.parent.mkdir(parents=True, exist_ok=True)
    duration = max(20, int(round(1000.0 / float(fps))))  # ms; GIF stores centiseconds
    iio.imwrite(gif_path, np.stack(images), extension=".gif", duration=duration, loop=0)
    return gif_path


def make_gif(frame_paths, gif_path, fps: float = 10):
    """An endlessly looping GIF of the PNG frames (all the same size) at ``fps``."""
    import imageio.v3 as iio

    images = [np.asarray(iio.imread(p))[..., :3] for p in frame_paths]
    return _save_gif(images, gif_path, fps)


def _draw_walls(ax, summary, thickness, shift=0.0, y_offset=0.0, moving=False, **kw):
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


def _save_figure(fig, path, dpi):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(fig)
    fig.savefig(path, dpi=dpi, facecolor="white")
    return path


def plot_profiles(run_dir, times, path, *, x_range=None) -> dict:
    """Free-surface profiles eta(x) at the snapshots nearest to ``times``, one stacked panel
    per time (top = earliest), with the bed/beach drawn; eta is relative to still water if
    ``still_water_level`` is set, else the surface height y. Returns ``{"path", "times",
    "indices", "x", "eta"}``."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    entries = snapshot_entries(run_dir, summary)
    times = list(np.atleast_1d(np.asarray(times, float)))
    if not times:
        raise ValueError("no times to plot")
    chosen = [_nearest(entries, t) for t in times]
    dx = float(summary["dx"])
    h = float(summary.get("h", 1.3 * dx))
    swl = summary.get("still_water_level")
    ref = 0.0 if swl is None else float(swl)
    fluid = []
    for e in chosen:
        s = load_snapshot(e["path"])
        k = s.get("kind")
        p = s["pos"] if k is None else s["pos"][k == FLUID]
        fluid.append(p[np.all(np.isfinite(p), axis=1)])
    if x_range is None:
        allx = np.concatenate([p[:, 0] for p in fluid])
        x_range = (float(allx.min()), float(allx.max())) if allx.size else \
            (summary["domain"]["x_min"], summary["domain"]["x_max"])
    xa, xb = (float(v) for v in x_range)
    xs = np.arange(xa, xb + 0.5 * dx, dx)
    etas = [free_surface(p, dx, xs, h=h) - ref for p in fluid]
    finite = np.concatenate([e[np.isfinite(e)] for e in etas])
    if finite.size:
        e_lo, e_hi = float(finite.min()), float(finite.max())
    else:
        e_lo, e_hi = -dx, dx
    e_lo, e_hi = min(e_lo, 0.0), max(e_hi, 0.0)
    span = max(e_hi - e_lo, 4 * dx)
    ylim = (e_lo - 0.6 * span, e_hi + 0.35 * span)

    n = len(chosen)
    fig = Figure(figsize=(10.0, 0.9 + 1.45 * n), dpi=120)
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    fig.subplots_adjust(left=0.08, right=0.98, top=1 - 0.45 / (0.9 + 1.45 * n),
                        bottom=0.5 / (0.9 + 1.45 * n), hspace=0.08)
    ylabel = "η [m]" if swl is not None else "y [m]"
    for ax, e, eta in zip(axes, chosen, etas):
        _draw_walls(ax, summary, thickness=10 * (ylim[1] - ylim[0] + (xb - xa)),
                    y_offset=ref)
        if swl is not None:
            ax.axhline(0.0, color="0.3", lw=0.7, ls=(0, (5, 3)))
        ax.plot(xs, eta, color="C0", lw=1.3)
        ax.set_xlim(xa, xb)
        ax.set_ylim(*ylim)
        ax.set_ylabel(ylabel, fontsize=9)
        ax.tick_params(labelsize=8)
        ax.text(0.01, 0.93, frame_title(e["t"]), transform=ax.transAxes, fontsize=9,
                va="top", ha="left",
                bbox=dict(boxstyle="round,pad=0.2", fc="white", ec="none", alpha=0.8))
    axes[-1].set_xlabel("x [m]", fontsize=9)
    axes[0].set_title(f"{summary.get('case', '')}: free-surface profiles", fontsize=10,
                      loc="left")
    _save_figure(fig, path, 120)
    return {"path": Path(path), "times": [e["t"] for e in chosen],
            "indices": [e["index"] for e in chosen], "x": xs, "eta": etas}


# ---------------------------------------------------------------------------------- vectors
def plot_velocity_vectors(run_dir, t: float, path, *, zoom=None, stride: int = 1) -> dict:
    """Velocity vectors of the fluid particles in ``zoom`` at the snapshot nearest to ``t``
    (every ``stride``-th particle), coloured by |u|, with the fastest particle in the window
    circled and annotated. Returns ``{"path", "t", "index", "max_speed", "max_pos"}``."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    e = _nearest(snapshot_entries(run_dir, summary), float(t))
    snap = load_snapshot(e["path"])
    x0, x1, y0, y1 = _window(summary, zoom)
    dx = float(summary["dx"])
    pos, vel = np.asarray(snap["pos"], float), np.asarray(snap["vel"], float)
    kind = snap.get("kind")
    kind = np.zeros(len(pos), int) if kind is None else np.asarray(kind)
    inside = ((pos[:, 0] >= x0) & (pos[:, 0] <= x1) & (pos[:, 1] >= y0) & (pos[:, 1] <= y1)
              & np.all(np.isfinite(pos), axis=1) & np.all(np.isfinite(vel), axis=1))
    fl = np.nonzero(inside & (kind == FLUID))[0]
    speed = np.hypot(vel[:, 0], vel[:, 1])

    wx, wy = x1 - x0, y1 - y0
    left_in, ax_w, cb_gap, cb_w, right_in = 0.8, 8.2, 0.12, 0.14, 0.6
    w_in = left_in + ax_w + cb_gap + cb_w + right_in
    ax_h = min(max(ax_w * wy / wx, 0.8), 9.0)
    bot_in, top_in = 0.55, 0.5
    h_in = bot_in + ax_h + top_in
    fig = Figure(figsize=(w_in, h_in), dpi=120)
    ax = fig.add_axes([left_in / w_in, bot_in / h_in, ax_w / w_in, ax_h / h_in])
    cax = fig.add_axes([(left_in + ax_w + cb_gap) / w_in, bot_in / h_in, cb_w / w_in,
                        ax_h / h_in])
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)
    ax.set_aspect("equal", adjustable="datalim", anchor="C")
    _draw_walls(ax, summary, thickness=max(2 * float(summary.get("h", 1.3 * dx)), wx / 200))
    _draw_walls(ax, summary, thickness=max(2 * float(summary.get("h", 1.3 * dx)), wx / 200),
                shift=paddle_shift(snap, summary), moving=True, face="0.6")
    swl = summary.get("still_water_level")
    if swl is not None:
        ax.axhline(float(swl), color="0.3", lw=0.7, ls=(0, (5, 3)))
    # faint particles for context
    ax.scatter(pos[fl, 0], pos[fl, 1], s=1.0, c="0.85", linewidths=0, rasterized=True,
               zorder=1.2)
    result = {"path": Path(path), "t": e["t"], "index": e["index"], "max_speed": 0.0,
              "max_pos": None}
    if fl.size:
        umax = float(speed[fl].max())
        imax = fl[np.argmax(speed[fl])]
        scale_top = nice_ceil(umax)
        sub = fl[:: max(1, int(stride))]
        length = max(3.0 * dx * math.sqrt(max(1, int(stride))), 0.02 * wx)  # m for scale_top
        q = ax.quiver(pos[sub, 0], pos[sub, 1], vel[sub, 0], vel[sub, 1], speed[sub],
                      cmap=CMAP, norm=Normalize(0.0, scale_top), angles="xy",
                      scale_units="xy", scale=scale_top / length, width=0.0018,
                      headwidth=3.5, headlength=4, zorder=3)
        cb = fig.colorbar(q, cax=cax, orientation="vertical")
        cb.set_label("|u| [m/s]", fontsize=9)
        ax.quiverkey(q, 0.5, 1.035, scale_top / 2, f"{scale_top / 2:g} m/s", labelpos="E",
                     coordinates="axes", fontproperties={"size": 8})
        mx, my = pos[imax]
        ax.plot([mx], [my], "o", mfc="none", mec="k", ms=11, mew=1.5, zorder=5)
        dxo = -40 if mx > x0 + 0.6 * wx else 40
        dyo = -30 if my > y0 + 0.6 * wy else 30
        ax.annotate(f"max |u| = {umax:.3g} m/s\nat ({mx:.3f}, {my:.3f}) m", xy=(mx, my),
                    xytext=(dxo, dyo), textcoords="offset points", fontsize=8,
                    ha="right" if dxo < 0 else "left", va="center", zorder=6,
                    bbox=dict(boxstyle="round,pad=0.25", fc="white", ec="0.3", alpha=0.9),
                    arrowprops=dict(arrowstyle="->", color="k", lw=1.0))
        result.update(max_speed=umax, max_pos=(float(mx), float(my)))
    else:
        cax.set_visible(False)
    ax.set_xlabel("x [m]", fontsize=9)
    ax.set_ylabel("y [m]", fontsize=9)
    ax.tick_params(labelsize=8)
    ax.set_title(frame_title(e["t"]), loc="right", fontsize=10)
    ax.set_title(f"{summary.get('case', '')}: velocity vectors", loc="left", fontsize=10)
    _save_figure(fig, path, 120)
    return result
