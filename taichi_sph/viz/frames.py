"""Velocity-coloured frames and GIFs of a run directory, headless.

Everything here reads only the run directory (``summary.json`` and ``snapshots/*.npz``, see
``docs/run_directory.md``), never the solver, so it can be rerun on an old run, on a machine
without a display or a GPU. It uses numpy, matplotlib (``Figure`` + ``FigureCanvasAgg``
directly: no pyplot, no global state, no display) and Pillow for the GIF (the writer imageio
would call: each frame's 256-colour palette is made by the process that drew it, so the
frames of a run are drawn and reduced on all cores, ``workers.map_blocks``).

``render_run(run_dir, *, zoom=None, fps=10, width=960, height=None, vmax=None, every=1,
gif=True, t_range=None, name="frames", workers=None) -> dict``
    One PNG per used snapshot, ``frames/NNNNN.png`` (NNNNN = the snapshot index), and
    ``animation.gif``. Fluid particles are square markers coloured by speed |u| on one fixed
    colour scale for the whole run (``vmax``; default the 99.5th percentile of fluid |u| over
    all used snapshots, rounded up by :func:`style.nice_ceil`). ``zoom = (x_min, x_max,
    y_min, y_max)`` in metres (default: the whole tank); ``every`` uses every n-th snapshot.
    Returns ``{"frames", "gif", "vmax", "times", "indices", "titles", "size", "window",
    "axes_px"}``; ``axes_px = (left, top, right, bottom)`` is the plotting area in image
    pixels (origin top left), so a point (x, y) in metres is at column
    ``left + (x - x0) / (x1 - x0) * (right - left)``, row ``top + (y1 - y) / (y1 - y0) *
    (bottom - top)`` with ``window = (x0, x1, y0, y1)``.
``render_frame(snapshot, summary, path, *, vmax, zoom=None, width=960, height=None) -> dict``
    One such PNG from a loaded snapshot; returns the same per-frame information.
``FrameRenderer``
    The reusable figure behind both (built once, then only offsets/colours/title change).
``make_gif(frame_paths, gif_path, fps)``
    An endlessly looping GIF of PNG frames.

Conventions: the still-water line is drawn at ``y = still_water_level`` (the geometry puts
the bed at the paddle at y = 0); the moving wall (the paddle) is drawn where it stands
(``style.paddle_shift``).
"""

from __future__ import annotations

import math
from functools import partial
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.cm import ScalarMappable
from matplotlib.collections import PolyCollection
from matplotlib.colors import Normalize
from matplotlib.figure import Figure
from PIL import Image

from ..rundir import RunDir, load_snapshot, load_summary
from ..sph.kinds import Kind
from ..workers import map_blocks
from .style import CMAP, FONT, WALL_FACE, WALL_LINE, frame_title, nice_ceil, paddle_shift, wall_band

DPI = 100
BOUNDARY_COLOUR = "0.45"
# Layout of a frame in pixels (the axes box between them follows the window's aspect).
_LEFT, _RIGHT, _TOP = 64, 22, 30
_BOTTOM = 100  # x tick labels + x label, then the horizontal colour bar and its label
_CBAR_GAP, _CBAR_H = 48, 12


def _fluid_speed(snap: dict) -> np.ndarray:
    kind = snap.get("kind")
    vel = snap["vel"] if kind is None else snap["vel"][kind == Kind.FLUID]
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


def plot_window(summary: dict, zoom) -> tuple[float, float, float, float]:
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
        self.window = x0, x1, y0, y1 = plot_window(summary, zoom)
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
        f = inside & (kind == Kind.FLUID)
        b = inside & (kind != Kind.FLUID)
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
               gif: bool = True, t_range=None, name: str = "frames",
               workers: int | None = None) -> dict:
    """Render every ``every``-th snapshot of a run directory (those with t in ``t_range``, if
    given) to ``<name>/NNNNN.png`` and (``gif``) a GIF, ``animation.gif`` for the default
    name and ``<name>.gif`` otherwise, on one fixed |u| colour scale (module doc); the frames
    are drawn on ``workers`` processes (default one per core; ``workers.map_blocks``)."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    entries = RunDir(run_dir).snapshot_entries(summary)
    if t_range is not None:
        entries = [e for e in entries if t_range[0] - 1e-9 <= e["t"] <= t_range[1] + 1e-9]
    entries = entries[:: max(1, int(every))]
    if not entries:
        raise FileNotFoundError(f"{run_dir} has no snapshots to render")
    if vmax is None:
        vmax = auto_vmax([e["path"] for e in entries])
    layout = dict(summary=summary, vmax=float(vmax), zoom=zoom, width=width, height=height)
    renderer = FrameRenderer(**layout)  # here for the frames' size and axes, as every block's
    drawn = map_blocks(partial(_draw_block, layout=layout, out_dir=run_dir / name, gif=gif),
                       entries, workers)
    gif_path = None
    if gif:
        gif_path = run_dir / ("animation.gif" if name == "frames" else f"{name}.gif")
        _save_gif([d["gif_frame"] for d in drawn], gif_path, fps)
    return {"frames": [d["path"] for d in drawn], "gif": gif_path, "vmax": float(vmax),
            "times": [d["t"] for d in drawn], "indices": [e["index"] for e in entries],
            "titles": [d["title"] for d in drawn], "size": renderer.size,
            "window": renderer.window, "axes_px": renderer.axes_px}


def _draw_block(entries, *, layout, out_dir, gif) -> list[dict]:
    """The frames of a block of snapshot entries (one renderer for the block); with ``gif``
    each frame also in the GIF's 256-colour form (what the GIF writer would make of it)."""
    renderer = FrameRenderer(**layout)
    out = []
    for e in entries:
        info = renderer.draw(load_snapshot(e["path"]), out_dir / f"{e['index']:05d}.png")
        out.append({"path": info["path"], "t": info["t"], "title": info["title"],
                    "gif_frame": _gif_frame(info["image"]) if gif else None})
    return out


def _gif_frame(image: np.ndarray) -> Image.Image:
    """An RGB frame as the GIF stores it: 256 colours, its own adaptive palette."""
    return Image.fromarray(image).convert("P", palette=Image.Palette.ADAPTIVE)


def _save_gif(frames, gif_path, fps: float):
    """An endlessly looping GIF of 256-colour frames (``_gif_frame``) at ``fps``."""
    if not frames:
        raise ValueError("no frames for the GIF")
    gif_path = Path(gif_path)
    gif_path.parent.mkdir(parents=True, exist_ok=True)
    duration = max(20, int(round(1000.0 / float(fps))))  # ms; GIF stores centiseconds
    frames[0].save(gif_path, format="GIF", save_all=True, append_images=frames[1:],
                   duration=duration, loop=0)
    return gif_path


def make_gif(frame_paths, gif_path, fps: float = 10):
    """An endlessly looping GIF of the PNG frames (all the same size) at ``fps``."""
    frames = [_gif_frame(np.asarray(Image.open(p).convert("RGB"))) for p in frame_paths]
    return _save_gif(frames, gif_path, fps)
