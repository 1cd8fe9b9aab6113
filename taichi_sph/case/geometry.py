"""Tank geometry and initial particles (plain numpy): walls as polylines, the fluid lattice.

Three builders, picked by ``case.geometry``::

    dambreak                      tank                         flume
    |                 |           |                 |          ||paddle            _/ beach
    |####             |           |#################|          ||################_/
    |####  column     |           |#################|          ||############_/
    |####             |           |#################|          ||#########_/
    +-----------------+           +-----------------+       ===++---------+  toe
    0    a            length                                   x = 0 (paddle at rest)

Each wall is a polyline with the fluid on the left of its direction of travel; it carries
boundary particles every ``spacing_over_dx * dx`` (these exert the Lennard-Jones force) and
is one mirror group for the ghost particles. Fluid particles sit on a lattice of spacing dx,
at least half a spacing from every wall. In a tank or flume the rows are ``row_spacing`` apart,
dx stretched or squeezed (by at most dx / 2 over the depth) so that whole rows fill the
still-water depth d: with rows dx apart, d = 0.4 m at dx = 0.011 m would hold 0.396 m of water.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..sph.kinds import Kind
from ..waves.theory import G, standing_wave_frequency, standing_wave_velocity
from .wave import paddle_travel


@dataclass
class Wall:
    """A solid boundary: a polyline (fluid on its left), fixed or moving with the paddle."""

    name: str
    points: np.ndarray
    moving: bool = False

    @property
    def kind(self) -> int:
        return Kind.PADDLE if self.moving else Kind.WALL


@dataclass
class Setup:
    """Everything the solver needs to start: particles, walls, domain and reference values."""

    fluid_pos: np.ndarray
    walls: list[Wall]
    dx: float
    domain: tuple[float, float, float, float]
    surface_level: float
    still_water_level: float | None
    u_ref: float
    depth: float
    row_spacing: float  # the lattice's rows: dx, or what fills the depth (``row_spacing``)
    fluid_vel: np.ndarray | None = None  # initial velocity (None: at rest)
    standing_wave: dict | None = None  # a, k, sigma of a tank's initial standing wave
    boundary_pos: np.ndarray = field(init=False)
    boundary_kind: np.ndarray = field(init=False)
    spacing_over_dx: float = 0.5

    @property
    def particle_area(self) -> float:
        """A fluid particle's volume per metre of span: dx times the rows' spacing."""
        return self.dx * self.row_spacing

    def __post_init__(self):
        pos, kind = [], []
        for wall in self.walls:
            p = sample_polyline(wall.points, self.spacing_over_dx * self.dx)
            pos.append(p)
            kind.append(np.full(len(p), wall.kind, dtype=np.int32))
        self.boundary_pos = np.concatenate(pos)
        self.boundary_kind = np.concatenate(kind)

    def segments(self):
        """Wall segments as arrays (a, b, group, moving) for the solver."""
        a, b, group, moving = [], [], [], []
        for g, wall in enumerate(self.walls):
            for p, q in zip(wall.points[:-1], wall.points[1:]):
                a.append(p)
                b.append(q)
                group.append(g)
                moving.append(int(wall.moving))
        return np.array(a), np.array(b), np.array(group, np.int32), np.array(moving, np.int32)


def sample_polyline(points: np.ndarray, spacing: float) -> np.ndarray:
    """Points along a polyline at (at most) ``spacing`` apart, vertices included once."""
    points = np.asarray(points, float)
    out = [points[:1]]
    for p, q in zip(points[:-1], points[1:]):
        n = max(1, int(np.ceil(np.linalg.norm(q - p) / spacing - 1e-9)))
        s = np.arange(1, n + 1)[:, None] / n
        out.append(p + s * (q - p))
    return np.concatenate(out)


def distance_to_polyline(pos: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Distance from each position to the polyline, and the signed normal distance to the
    nearest segment (positive on the fluid side, the left of the direction of travel)."""
    best = np.full(len(pos), np.inf)
    signed = np.zeros(len(pos))
    for p, q in zip(points[:-1], points[1:]):
        t = q - p
        length = np.linalg.norm(t)
        t = t / length
        n = np.array([-t[1], t[0]])
        rel = pos - p
        s = np.clip(rel @ t, 0.0, length)
        dist = np.linalg.norm(rel - s[:, None] * t, axis=1)
        closer = dist < best
        best[closer] = dist[closer]
        signed[closer] = (rel @ n)[closer]
    return best, signed


def row_spacing(d: float, dx: float) -> float:
    """The spacing of the rows that fills depth d with whole rows closest to dx apart."""
    rows = max(round(d / dx), 1)
    return dx if abs(rows * dx - d) < 1e-9 * d else d / rows


def lattice(x0, x1, y0, y1, dx, dy=None) -> np.ndarray:
    """Lattice of columns dx and rows dy (default dx) apart filling [x0, x1] x [y0, y1],
    cell-centred."""
    dy = dx if dy is None else dy
    xs = np.arange(x0 + dx / 2, x1 - 1e-9 * dx, dx)
    ys = np.arange(y0 + dy / 2, y1 - 1e-9 * dy, dy)
    X, Y = np.meshgrid(xs, ys)
    return np.column_stack([X.ravel(), Y.ravel()])


def keep_inside(pos: np.ndarray, walls: list[Wall], spacing: float) -> np.ndarray:
    """Lattice points on the fluid side of every wall and at least spacing/2 from it."""
    keep = np.ones(len(pos), bool)
    for wall in walls:
        dist, signed = distance_to_polyline(pos, wall.points)
        keep &= (dist >= 0.5 * spacing - 1e-9 * spacing) & (signed > 0)
    return pos[keep]


def _box_walls(length, height):
    return [
        Wall("left wall", np.array([[0.0, height], [0.0, 0.0]])),
        Wall("bed", np.array([[0.0, 0.0], [length, 0.0]])),
        Wall("right wall", np.array([[length, 0.0], [length, height]])),
    ]


def _domain(walls, h, height):
    pts = np.concatenate([w.points for w in walls])
    margin = 4 * h
    return (pts[:, 0].min() - margin, pts[:, 0].max() + margin, -margin, 2.0 * height)


def build(cfg: dict) -> Setup:
    """Build the walls and fluid particles of a validated case config. The bed of a flume
    extends behind x = 0 as far as the paddle travels (plus a margin), so that the paddle
    always stands on it."""
    geo, num = cfg["geometry"], cfg["numerics"]
    dx = num["dx"]
    h = num["h_over_dx"] * dx
    kind = cfg["case"]["geometry"]
    height, d = geo["height"], geo["water_depth"]
    velocity = standing = None
    dy = dx if kind == "dambreak" else row_spacing(d, dx)
    # An end wall stands dx/2 beyond the last lattice column, as the bed below the first row:
    # the length is rounded down to whole dx (by less than dx), else a gap of up to 1.5 dx
    # between the water and the wall's ghosts would make the water slump into it at the start.
    length = dx * np.floor(geo["length"] / dx + 1e-6)
    if kind == "dambreak":
        walls = _box_walls(length, height)
        fluid = lattice(0.0, geo["column_width"], 0.0, geo["column_height"], dx)
        surface, swl, depth = geo["column_height"], None, geo["column_height"]
        u_ref = np.sqrt(2 * G * depth)
    elif kind == "tank":
        walls = _box_walls(length, height)
        fluid = lattice(0.0, length, 0.0, d, dx, dy)
        surface, swl, depth, u_ref = d, d, d, np.sqrt(G * d)
        sw = cfg["standing_wave"]
        if sw["amplitude"] > 0:
            k = sw["half_wavelengths"] * np.pi / length
            standing = {"a": sw["amplitude"], "k": k, "sigma": standing_wave_frequency(k, d),
                        "half_wavelengths": sw["half_wavelengths"], "length": length}
            velocity = standing_wave_velocity(fluid, sw["amplitude"], k, d)
    else:
        back = paddle_travel(cfg) + 4 * h
        paddle_top = geo["paddle_height"] or height
        walls = [Wall("paddle", np.array([[0.0, paddle_top], [0.0, 0.0]]), moving=True)]
        m, toe = geo["beach_slope"], geo["beach_toe"]
        if m > 0:
            top = np.array([toe + height / m, height])
            walls.append(Wall("bed and beach", np.array([[-back, 0.0], [toe, 0.0], top])))
            length = top[0]
        else:
            walls.append(Wall("bed", np.array([[-back, 0.0], [length, 0.0]])))
            walls.append(Wall("right wall", np.array([[length, 0.0], [length, height]])))
        fluid = keep_inside(lattice(0.0, length, 0.0, d, dx, dy), walls, min(dx, dy))
        surface, swl, depth, u_ref = d, d, d, np.sqrt(G * d)
    if num["u_ref"] > 0:
        u_ref = num["u_ref"]
    return Setup(fluid_pos=fluid, walls=walls, dx=dx, domain=_domain(walls, h, height),
                 surface_level=surface, still_water_level=swl, u_ref=float(u_ref),
                 depth=depth, spacing_over_dx=cfg["boundary"]["spacing_over_dx"],
                 row_spacing=dy, fluid_vel=velocity, standing_wave=standing)
