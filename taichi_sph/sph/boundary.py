"""Solid boundaries as the paper has them (section 2, Fig. 1): boundary particles that repel
fluid with a Lennard-Jones force (Monaghan 1994), plus ghost particles mirrored across each
wall for every fluid particle within kappa h = 2h of it.

Lennard-Jones (docs/references.md 4.6), an acceleration on fluid particle i from boundary particle
j:

    F_ij = D [(r0 / r)^p1 - (r0 / r)^p2] r_ij / r^2    for r < r0, else 0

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
        self.a = ti.field(vec, self.n_seg)
        self.b = ti.field(vec, self.n_seg)
        self.group = ti.field(ti.i32, self.n_seg)
        self.moving = ti.field(ti.i32, self.n_seg)
        real_np = np.float32 if real == ti.f32 else np.float64
        self.a.from_numpy(seg_a.astype(real_np))
        self.b.from_numpy(seg_b.astype(real_np))
        self.group.from_numpy(seg_group)
        self.moving.from_numpy(seg_moving)
        n_slots = ps.n_fluid * self.n_groups
        self.ghost_seg = ti.field(ti.i32, n_slots)  # segment each ghost is mirrored across
        self.u_noslip = ti.field(vec, n_slots if no_slip else 1)  # for the viscous term
        self.paddle_x = ti.field(real, ())  # paddle displacement X0(t) [m]
        self.paddle_u = ti.field(real, ())  # paddle velocity [m/s]
        self.paddle_a = ti.field(real, ())  # paddle acceleration [m/s^2]

    def set_paddle(self, x: float, u: float, a: float):
        self.paddle_x[None], self.paddle_u[None], self.paddle_a[None] = x, u, a

    @ti.func
    def segment(self, s):
        """End points of segment s at the current time, unit tangent and fluid-side normal."""
        shift = ti.Vector([self.paddle_x[None] * self.moving[s], 0.0])
        a, b = self.a[s] + shift, self.b[s] + shift
        t = (b - a).normalized()
        return a, b, t, ti.Vector([-t[1], t[0]])

    @ti.func
    def nearest(self, x, g):
        """Nearest segment of wall group g to x: (index, distance, signed normal distance,
        projection inside the segment)."""
        best, dist, d_n, inside = -1, 1e30, 0.0, 0
        for s in range(self.n_seg):
            if self.group[s] == g:
                a, b, t, n = self.segment(s)
                length = (b - a).norm()
                proj = (x - a).dot(t)
                d = (x - a - ti.math.clamp(proj, 0.0, length) * t).norm()
                if d < dist:
                    best, dist, d_n, inside = s, d, (x - a).dot(n), 0.0 <= proj <= length
        return best, dist, d_n, inside

    @ti.kernel
    def move_paddle(self):
        """Boundary particles of the paddle follow X0(t)."""
        ps = self.ps
        for k in range(ps.n_boundary):
            i = ps.n_fluid + k
            if ps.kind[i] == Kind.PADDLE:
                ps.x[i] = ps.x_rest[k] + ti.Vector([self.paddle_x[None], 0.0])
                ps.u[i] = ti.Vector([self.paddle_u[None], 0.0])

    @ti.kernel
    def make_ghosts(self):
        """Mirror every fluid particle within 2h of a wall group across that group's nearest
        segment (paper Fig. 1); slot (i, g) stays inactive otherwise."""
        ps = self.ps
        for slot in range(ps.n_fluid * self.n_groups):
            i, g = slot // self.n_groups, slot % self.n_groups
            k = ps.n_real + slot
            ps.kind[k] = Kind.INACTIVE
            if ps.kind[i] == Kind.FLUID:
                s, dist, d_n, inside = self.nearest(ps.x[i], g)
                if inside and 0.0 < d_n < 2.0 * self.h:
                    _, _, _, n = self.segment(s)
                    u_wall = ti.Vector([self.paddle_u[None] * self.moving[s], 0.0])
                    ps.x[k] = ps.x[i] - 2.0 * d_n * n
                    u_rel = ps.u[i] - u_wall
                    ps.u[k] = ps.u[i] - 2.0 * u_rel.dot(n) * n
                    if ti.static(self.no_slip):
                        self.u_noslip[slot] = u_wall - u_rel
                    ps.m[k] = ps.m[i]
                    ps.kind[k] = Kind.GHOST
                    self.ghost_seg[slot] = s

    @ti.kernel
    def ghost_state(self):
        """Density and pressure of the active ghosts from their fluid particle."""
        ps = self.ps
        for slot in range(ps.n_fluid * self.n_groups):
            k = ps.n_real + slot
            if ps.kind[k] == Kind.GHOST:
                i = slot // self.n_groups
                p = ps.p[i]
                if ti.static(self.hydrostatic):
                    s = self.ghost_seg[slot]
                    a_wall = ti.Vector([self.paddle_a[None] * self.moving[s], 0.0])
                    g_vec = ti.Vector([0.0, -self.g])
                    p += ps.rho[i] * (g_vec - a_wall).dot(ps.x[k] - ps.x[i])
                ps.p[k] = p
                ps.rho[k] = ghost_density(p, self.rho0, self.B)
                ps.P[k] = p / ps.rho[k] ** 2

    @ti.kernel
    def first_crossing(self) -> ti.i32:
        """The lowest-numbered fluid particle on the solid side of a wall, or -1 (none)."""
        ps = self.ps
        first = ps.n_fluid
        for i in range(ps.n_fluid):
            if ps.kind[i] == Kind.FLUID:
                for g in range(self.n_groups):
                    s, dist, d_n, inside = self.nearest(ps.x[i], g)
                    if d_n < 0.0:
                        ti.atomic_min(first, i)
        return first if first < ps.n_fluid else -1
