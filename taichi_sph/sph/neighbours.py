"""Neighbour search on a uniform cell grid, rebuilt every step.

The grid covers only the box around the fluid (its extent plus a support 2h on each side),
so its size follows the water, not the tank. A counting sort in three serial passes puts the
active particles (fluid, boundary, live ghosts) in cell order: count the particles of each
cell, prefix-sum the counts into cell starts, scatter particle indices into ``order`` in
index order (and their positions into ``x_sorted``). Serial passes make the order inside a
cell, and with it every neighbour sum, the same on every run and for every thread count:
same input, same output bits. Particles outside the box (walls far from the water) go to an
extra last cell that no search visits, and so do all the boundary particles when nothing
reads them (``boundary_particles = False``: the walls' Lennard-Jones force is taken from the
wall lines, so the boundary particles would only be candidates to test and skip).

Cells are h wide (``CELLS_PER_SUPPORT`` = 2 across the support 2h): a search visits the 5x5
cells around a particle, 42 candidates on the initial lattice for its 21 neighbours, where
3x3 cells of 2h give 61. Cells are numbered column by column, bottom to top, so the cells of
one column of that block are consecutive in ``order``: a search reads five contiguous
ranges. The fluid particles themselves are put in cell order every ``REORDER_EVERY`` steps
(``sort_fluid``), so that neighbours are also neighbours in memory as the flow mixes: a
particle's neighbours lie within two columns of it, a few hundred particles away.

Two ways through the pairs. ``for_neighbours`` gathers: each fluid particle visits all its
neighbours, so every pair is found and evaluated twice, once from each side.
``for_pairs_in_strip`` finds each pair once (symmetric_pass.py): the grid's columns are cut
into strips ``STRIP_COLUMNS`` wide, and a strip's pairs are those whose first particle lies
in it and whose second lies after it in the same cell, in the two cells above it, or in the
two columns to its right. A strip's pairs touch only its own columns and the two beyond, so the
strips of one parity (every second strip) share no particle and run in parallel without
atomics, and each particle's sums are added up in the same order whatever the thread count.
Column by column, a strip's particles are one contiguous range of ``order``, counted in O(1)
(``strip_particles``), so the strips can be shared among the threads by their particles
(symmetric_pass.py ``_strips``; docs/performance.md "Cells column by column").
"""

import taichi as ti

from .kinds import Kind

REORDER_EVERY = 20  # steps between reorderings of the fluid particles by cell
CELLS_PER_SUPPORT = 2  # cells across the kernel support 2h: a search visits (2 C + 1)^2 cells
STRIP_COLUMNS = CELLS_PER_SUPPORT  # the narrowest strip whose pairs miss the next strip but one


@ti.data_oriented
class NeighbourGrid:
    def __init__(self, ps, domain, support: float, real, boundary_particles: bool = True):
        self.ps = ps
        self.boundary_particles = boundary_particles  # do searches find the boundary particles
        x_min, x_max, y_min, y_max = domain
        self.support = support
        self.cell_size = support / CELLS_PER_SUPPORT
        m = 2 * CELLS_PER_SUPPORT + 2
        self.max_cells = ((int((x_max - x_min) / self.cell_size) + m)
                          * (int((y_max - y_min) / self.cell_size) + m))
        self.cell = ti.field(ti.i32, ps.n)                # cell of each particle
        self.start = ti.field(ti.i32, self.max_cells + 2)  # first entry of each cell in order
        self.cursor = ti.field(ti.i32, self.max_cells + 1)
        self.order = ti.field(ti.i32, ps.n)               # particle indices sorted by cell
        self.lo = ti.Vector.field(2, real, ())            # lower corner of the grid
        self.hi = ti.Vector.field(2, real, ())            # upper corner of the fluid
        self.nx = ti.field(ti.i32, ())  # cells across the box
        self.ny = ti.field(ti.i32, ())  # cells up the box
        self.x_sorted = ti.Vector.field(2, real, ps.n)    # positions in the order of order

    @ti.func
    def cell_coords(self, x):
        return ti.floor((x - self.lo[None]) / self.cell_size, ti.i32)

    @ti.func
    def cell_index(self, cx, cy):
        """Number of the cell in column cx, row cy: column by column."""
        return cx * self.ny[None] + cy

    @ti.kernel
    def build(self):
        """Sort the active particles into the cells of the box around the fluid. The loops
        are serial: a parallel loop costs 0.1-0.2 ms to dispatch on the CPU backend, more than
        all of these take on one core (docs/performance.md, "Launches")."""
        ps, big = self.ps, 1e30
        self.lo[None] = ti.Vector([big, big])
        self.hi[None] = ti.Vector([-big, -big])
        ti.loop_config(serialize=True)
        for i in range(ps.n_fluid):  # the fluid's extent
            self.lo[None] = ti.min(self.lo[None], ps.x[i])
            self.hi[None] = ti.max(self.hi[None], ps.x[i])
        self.lo[None] -= CELLS_PER_SUPPORT * ti.Vector([self.cell_size, self.cell_size])
        nxy = self.cell_coords(self.hi[None]) + CELLS_PER_SUPPORT + 1
        self.nx[None] = nxy[0]
        self.ny[None] = ti.min(nxy[1], self.max_cells // nxy[0])
        n, nx, ny = ps.n_active(), self.nx[None], self.ny[None]
        n_cells = nx * ny
        ti.loop_config(serialize=True)
        for c in range(n_cells + 2):
            self.start[c] = 0
        ti.loop_config(serialize=True)
        for i in range(n):  # cell of each particle, particles per cell
            c = self.cell_coords(ps.x[i])
            cell = n_cells
            if 0 <= c[0] < nx and 0 <= c[1] < ny:
                cell = self.cell_index(c[0], c[1])
            if ti.static(not self.boundary_particles):  # noqa: SIM102 (a compile-time if)
                if ps.n_fluid <= i < ps.n_real:
                    cell = n_cells
            self.cell[i] = cell
            self.start[cell + 1] += 1
        ti.loop_config(serialize=True)
        for c in range(n_cells + 1):  # prefix sum
            self.start[c + 1] += self.start[c]
            self.cursor[c] = self.start[c]
        ti.loop_config(serialize=True)
        for i in range(n):  # stable scatter, positions too (for searches that stream them)
            k = self.cursor[self.cell[i]]
            self.order[k] = i
            self.x_sorted[k] = ps.x[i]
            self.cursor[self.cell[i]] += 1

    @ti.kernel
    def fluid_order(self):
        """The fluid particles in cell order, into ps.perm (after a build)."""
        k = 0
        ti.loop_config(serialize=True)
        for e in range(self.ps.n_active()):
            i = self.order[e]
            if self.ps.kind[i] == Kind.FLUID:
                self.ps.perm[k] = i
                k += 1

    def sort_fluid(self):
        """Reorder the fluid particles by cell (before the ghosts of a step are made)."""
        self.ps.n_ghost[None] = 0
        self.build()
        self.fluid_order()
        self.ps.permute()

    @ti.func
    def for_neighbours(self, i, task: ti.template(), acc: ti.template()):
        """Call task(i, j, r_ij, r2, acc) for every particle j within 2h of fluid particle i:
        the columns of cells around it, each a contiguous range of ``order`` (and of
        ``x_sorted``, so the candidates are read in sequence); returns how many there were.
        A fluid particle's cell is at least C cells inside the grid (build)."""
        C = ti.static(CELLS_PER_SUPPORT)
        x_i = self.ps.x[i]
        c = self.cell_coords(x_i)
        n = 0
        for dx in ti.static(range(-C, C + 1)):
            column = self.cell_index(c[0] + dx, c[1])
            for k in range(self.start[column - C], self.start[column + C + 1]):
                r_ij = x_i - self.x_sorted[k]
                r2 = r_ij.norm_sqr()
                if 0.0 < r2 < self.support**2:
                    n += 1
                    task(i, self.order[k], r_ij, r2, acc)
        return n

    @ti.func
    def n_strips(self):
        """Strips of STRIP_COLUMNS columns across the grid (after a build)."""
        return (self.nx[None] + STRIP_COLUMNS - 1) // STRIP_COLUMNS

    @ti.func
    def strip_particles(self, k):
        """Particles in column strip k (after a build): its cells are one range of order."""
        return (self.start[self.cell_index(ti.min((k + 1) * STRIP_COLUMNS, self.nx[None]), 0)]
                - self.start[self.cell_index(k * STRIP_COLUMNS, 0)])

    @ti.func
    def for_pairs_in_strip(self, k, task: ti.template()):
        """Call task(i, j, r_ij, r2) once for every pair within 2h whose first particle i lies
        in column strip k (module docstring): j after i in its cell or in the C cells above
        it (one range of ``order``, cells being numbered up each column), or in the C columns
        to its right, rows C below to C above (one range each). The 1 + C ranges are taken
        in a loop, not unrolled, so that the task is compiled once."""
        C = ti.static(CELLS_PER_SUPPORT)
        nx, ny = self.nx[None], self.ny[None]
        for cx in range(k * STRIP_COLUMNS, ti.min((k + 1) * STRIP_COLUMNS, nx)):
            for cy in range(ny):
                cell = self.cell_index(cx, cy)
                low, high = ti.max(cy - C, 0), ti.min(cy + C, ny - 1)  # the rows in reach
                for a in range(self.start[cell], self.start[cell + 1]):
                    for r in range(1 + C):
                        b0, b1 = a + 1, self.start[self.cell_index(cx, high) + 1]  # r = 0
                        if r > 0:  # column r to the right
                            b0, b1 = 0, 0
                            if cx + r < nx:
                                b0 = self.start[self.cell_index(cx + r, low)]
                                b1 = self.start[self.cell_index(cx + r, high) + 1]
                        self._pairs_in(a, b0, b1, task)

    @ti.func
    def _pairs_in(self, a, b0, b1, task: ti.template()):
        """task for the pairs of entry a of ``order`` with entries b0 to b1 - 1 within 2h."""
        x_a = self.x_sorted[a]
        for b in range(b0, b1):
            r_ij = x_a - self.x_sorted[b]
            r2 = r_ij.norm_sqr()
            if 0.0 < r2 < self.support**2:
                task(self.order[a], self.order[b], r_ij, r2)
