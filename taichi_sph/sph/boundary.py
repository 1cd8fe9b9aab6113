"""Solid boundaries as the paper has them (section 2, Fig. 1): boundary particles that repel
fluid with a Lennard-Jones force (Monaghan 1994), plus ghost particles mirrored across each
wall for every fluid particle within kappa h = 2h of it.

Lennard-Jones (docs/references.md 4.6), an acceleration on fluid particle i from boundary particle
j:

    F_ij = D [(r0 / r)^p1 - (r0 / r)^p2] r_ij / r^2    for r < r0, else 0

or, with ``boundary.lj_from = "wall_line"`` (an option the paper does not have), the same
formula at the particle's distance from the wall line, along its normal: a wall without the
bumps that discrete boundary particles make (``line_force``). That is the largest of the
bumps, 2-3.5 times their average (docs/numerics.md); ``boundary.lj_from = "smeared"`` takes
their average instead, the pair force integrated along the line over the particles' spacing
s, at normal distance d (with xi = d tan(theta) along the line):

    F = (D / s) [(r0/d)^p1 I_p1 - (r0/d)^p2 I_p2],  I_p = integral of cos^p(theta) over
                                                          |theta| < arccos(d / r0)

Ghosts: the mirror image x_g = x_i - 2 d_n n of fluid particle i across the nearest segment of
each wall (d_n its distance, n the wall normal), with the fluid particle's mass and density.
Their velocity relative to the wall is the fluid particle's with the normal component reversed,
u_g = u_i - 2 ((u_i - u_wall) . n) n, so the wall is impermeable. The paper reverses the
tangential component too (u_g = 2 u_wall - u_i, a no-slip wall); with ``boundary.no_slip`` the
viscous term sees that velocity (as Adami et al. 2012 split it), while the continuity equation
and XSPH always see the first, since a reversed tangential velocity makes a spurious expansion
wherever the ghosts are one-sided, as at a dam-break front (docs/numerics.md gives the
measurements behind both choices). The paper gives the ghost the fluid particle's own pressure
(``ghost_pressure = "copy"``); by default we add the hydrostatic difference between the two
points, p_g = p_i + rho_i (g - a_wall) . (x_g - x_i) (Adami et al. 2012), so that still water
is in equilibrium next to the bed. Walls are segments of any orientation; the paddle is a wall
whose segments move with the wavemaker, not a special case of the force loop.

The ghosts of a step are made in one kernel at its start and packed after the boundary
particles in the order of their fluid particles (one serial pass over the fluid packs them,
so the packing is the same on every run); ``ghost_state`` then gives them the density
and pressure of their fluid particle, before each pass that needs them.
"""

import numpy as np
import taichi as ti

from . import eos
from .kinds import Kind

ghost_density = ti.func(eos.density)


@ti.func
def lennard_jones(r_ij, r, D, r0, p1: ti.template(), p2: ti.template()):
    """Repulsive Lennard-Jones acceleration on a fluid particle at r_ij from a wall particle."""
    f = ti.Vector([0.0, 0.0])
    if r < r0:
        f = D * ((r0 / r) ** p1 - (r0 / r) ** p2) / (r * r) * r_ij
    return f


# Gauss-Legendre nodes and weights on [-1, 1]: 8 points give I_p to 1e-7 for p <= 12
N_GAUSS = 8
GAUSS_X, GAUSS_W = (tuple(float(v) for v in a) for a in np.polynomial.legendre.leggauss(N_GAUSS))


@ti.func
def smeared_lennard_jones(d, D, r0, s, p1: ti.template(), p2: ti.template()):
    """The normal Lennard-Jones acceleration at distance d from a wall line whose boundary
    particles, s apart, are smeared along it (module docstring), for 0 < d; 0 beyond r0."""
    f = 0.0
    if d < r0:
        theta_a = ti.acos(d / r0)
        I_p1, I_p2 = 0.0, 0.0
        for q in ti.static(range(N_GAUSS)):  # I_p = theta_a sum_q w_q cos^p(theta_q)
            c = ti.cos(0.5 * theta_a * (GAUSS_X[q] + 1.0))
            I_p1 += GAUSS_W[q] * c**p1
            I_p2 += GAUSS_W[q] * c**p2
        f = D / s * theta_a * ((r0 / d) ** p1 * I_p1 - (r0 / d) ** p2 * I_p2)
    return f


@ti.data_oriented
class Walls:
    def __init__(self, ps, seg_a, seg_b, seg_group, seg_moving, real, *, h, rho0, B, g,
                 hydrostatic_ghosts: bool, no_slip: bool):
        self.ps = ps
        self.n_seg = len(seg_a)
        self.n_groups = int(seg_group.max()) + 1
        self.h, self.rho0, self.B, self.g = h, rho0, B, g
        self.hydrostatic, self.no_slip = hydrostatic_ghosts, no_slip
        vec = ti.types.vector(2, real)
        real_np = np.float32 if real == ti.f32 else np.float64
        t = (seg_b - seg_a) / np.linalg.norm(seg_b - seg_a, axis=1)[:, None]
        self.a = ti.field(vec, self.n_seg)       # start point at rest
        self.t = ti.field(vec, self.n_seg)       # unit tangent
        self.length = ti.field(real, self.n_seg)
        self.moving = ti.field(ti.i32, self.n_seg)
        self.a.from_numpy(seg_a.astype(real_np))
        self.t.from_numpy(t.astype(real_np))
        self.length.from_numpy(np.linalg.norm(seg_b - seg_a, axis=1).astype(real_np))
        self.moving.from_numpy(seg_moving)
        # the segments of group g are [first_seg[g], first_seg[g + 1]) (walls come in order)
        assert np.all(np.diff(seg_group) >= 0)
        self.first_seg = ti.field(ti.i32, self.n_groups + 1)
        self.first_seg.from_numpy(np.searchsorted(seg_group, np.arange(self.n_groups + 1))
                                  .astype(np.int32))
        nf = ps.n_fluid
        self.mirror = ti.field(ti.i32, (nf, self.n_groups))  # segment fluid i is mirrored across
        self.ghost_of = ti.field(ti.i32, ps.max_ghosts)     # the fluid particle of each ghost
        self.ghost_seg = ti.field(ti.i32, ps.max_ghosts)    # the segment it is mirrored across
        self.u_noslip = ti.field(vec, ps.max_ghosts if no_slip else 1)  # for the viscous term
        self.paddle_x = ti.field(real, ())  # paddle displacement X0(t) [m] at this step

    @ti.func
    def segment(self, s):
        """Start point of segment s at the current time, unit tangent and fluid-side normal."""
        t = self.t[s]
        return self.a[s] + ti.Vector([self.paddle_x[None] * self.moving[s], 0.0]), t, \
            ti.Vector([-t[1], t[0]])

    @ti.func
    def nearest(self, x, g):
        """Nearest segment of wall group g to x: (index, signed normal distance, projection
        inside the segment)."""
        best, dist2, d_n, inside = -1, 1e30, 0.0, 0
        for s in range(self.first_seg[g], self.first_seg[g + 1]):
            a, t, n = self.segment(s)
            proj = (x - a).dot(t)
            d2 = (x - a - ti.math.clamp(proj, 0.0, self.length[s]) * t).norm_sqr()
            if d2 < dist2:
                best, dist2, d_n, inside = s, d2, (x - a).dot(n), 0.0 <= proj <= self.length[s]
        return best, d_n, inside

    @ti.func
    def find_mirrors(self, i):
        """Which walls mirror fluid particle i: per wall group, its nearest segment if the
        particle lies within 2h of it, over it, on the fluid side; else -1."""
        for g in range(self.n_groups):
            s, d_n, inside = self.nearest(self.ps.x[i], g)
            self.mirror[i, g] = s if inside and 0.0 < d_n < 2.0 * self.h else -1

    @ti.kernel
    def make_ghosts(self, X: float, U: float, A: float):
        """Move the paddle to X (velocity U, acceleration A), then mirror every fluid particle
        within 2h of a wall group across that group's nearest segment (paper Fig. 1). Only
        the search for the nearest segments runs in parallel: the other loops take less on
        one core than a parallel loop's dispatch (docs/performance.md, "Launches")."""
        self.paddle_x[None] = X
        for i in range(self.ps.n_fluid):
            self.find_mirrors(i)
        self._place_ghosts(U, A)

    @ti.kernel
    def place_ghosts(self, U: float, A: float):
        """``make_ghosts`` for a step whose particle loop has already moved the paddle
        (``paddle_x``) and found the mirrors (``find_mirrors``): saves a parallel loop."""
        self._place_ghosts(U, A)

    @ti.func
    def _place_ghosts(self, U, A):
        """The paddle's particles to paddle_x, the ghosts of the mirrors found, packed in the
        order of the fluid, and their state."""
        ps = self.ps
        ti.loop_config(serialize=True)
        for k in range(ps.n_boundary):  # the paddle's boundary particles follow X0(t)
            i = ps.n_fluid + k
            if ps.kind[i] == Kind.PADDLE:
                ps.x[i] = ps.x_rest[k] + ti.Vector([self.paddle_x[None], 0.0])
                ps.u[i] = ti.Vector([U, 0.0])
        slot = 0
        ti.loop_config(serialize=True)
        for i in range(ps.n_fluid):  # their ghosts, packed in the order of the fluid
            for g in range(self.n_groups):
                s = self.mirror[i, g]
                if s >= 0:
                    self._mirror(i, slot, s, U)
                    slot += 1
        ps.n_ghost[None] = slot
        self.ghost_state(A)

    @ti.func
    def _mirror(self, i, slot, s, U):
        """Ghost ``slot`` of fluid particle i across segment s: position and velocity."""
        ps = self.ps
        k = ps.n_real + slot
        a, _, n = self.segment(s)
        d_n = (ps.x[i] - a).dot(n)
        u_wall = ti.Vector([U * self.moving[s], 0.0])
        ps.x[k] = ps.x[i] - 2.0 * d_n * n
        u_rel = ps.u[i] - u_wall
        ps.u[k] = ps.u[i] - 2.0 * u_rel.dot(n) * n
        if ti.static(self.no_slip):
            self.u_noslip[slot] = u_wall - u_rel
        ps.m[k] = ps.m[i]
        ps.kind[k] = Kind.GHOST
        self.ghost_of[slot] = i
        self.ghost_seg[slot] = s

    @ti.func
    def line_force(self, i, D, r0, s, smeared: ti.template(), p1: ti.template(),
                   p2: ti.template()):
        """The Lennard-Jones force on fluid particle i from the lines of the walls that
        mirror it this step, along each wall's normal, from the particle's normal distance
        d_n: the pair formula at d_n (``boundary.lj_from = "wall_line"``), or the boundary
        particles' force (spacing s) averaged along the line (``"smeared"``), so that a
        particle sliding along a wall feels no bumps."""
        f = ti.Vector([0.0, 0.0])
        for g in range(self.n_groups):
            w = self.mirror[i, g]
            if w >= 0:
                a, _, n = self.segment(w)
                d_n = (self.ps.x[i] - a).dot(n)
                if ti.static(smeared):
                    f += smeared_lennard_jones(d_n, D, r0, s, p1, p2) * n
                else:
                    f += lennard_jones(d_n * n, d_n, D, r0, p1, p2)
        return f

    @ti.func
    def wall_normal(self, i):
        """How many walls mirror fluid particle i this step, and the normal of one of them."""
        count, normal = 0, ti.Vector([0.0, 0.0])
        for g in range(self.n_groups):
            s = self.mirror[i, g]
            if s >= 0:
                _, _, normal = self.segment(s)
                count += 1
        return count, normal

    @ti.func
    def ghost_state(self, A):
        """Density and pressure of the live ghosts from their fluid particle (the paddle's
        acceleration A enters the hydrostatic difference)."""
        ps = self.ps
        ti.loop_config(serialize=True)  # a few thousand ghosts: less than a dispatch
        for slot in range(ps.n_ghost[None]):
            k, i, s = ps.n_real + slot, self.ghost_of[slot], self.ghost_seg[slot]
            p = ps.p[i]
            if ti.static(self.hydrostatic):
                a_wall = ti.Vector([A * self.moving[s], 0.0])
                p += ps.rho[i] * (ti.Vector([0.0, -self.g]) - a_wall).dot(ps.x[k] - ps.x[i])
            ps.p[k] = p
            ps.rho[k] = ghost_density(p, self.rho0, self.B)
            ps.P[k] = p / ps.rho[k] ** 2
            ps.V[k] = ps.m[k] / ps.rho[k]

    @ti.kernel
    def first_crossing(self) -> ti.i32:
        """The lowest-numbered fluid particle on the solid side of a wall, or -1 (none)."""
        ps = self.ps
        first = ps.n_fluid
        for i in range(ps.n_fluid):
            for g in range(self.n_groups):
                _, d_n, _ = self.nearest(ps.x[i], g)
                if d_n < 0.0:
                    ti.atomic_min(first, ps.id[i])
        return first if first < ps.n_fluid else -1
