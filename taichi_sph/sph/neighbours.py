"""Neighbour search on a uniform cell grid of cell size 2h, rebuilt every step.

Counting sort in three passes, O(N): count the particles of each cell, prefix-sum the
counts into cell starts, then scatter particle indices into ``order`` in index order.
The scatter and the prefix sum run serially so the order inside a cell, and with it every
neighbour sum, is the same on every run: same input, same output bits.
Particles outside the grid go to an extra last cell that no search visits.

The first SPH pass of a step searches the 3x3 cells around each fluid particle and records
its neighbours within 2h in a list (a Verlet list without skin, valid for the whole step since
both passes use the same positions); the second pass reads the data of those ~25 neighbours
only, instead of the ~60 candidates of the cells.
"""

import taichi as ti

from .kinds import Kind


@ti.data_oriented
class NeighbourGrid:
    def __init__(self, ps, domain, cell_size: float, max_neighbours: int = 64):
        self.ps = ps
        n = ps.n
        self.max_neighbours = max_neighbours
        x_min, x_max, y_min, y_max = domain
        self.origin = (x_min, y_min)
        self.cell_size = cell_size
        self.nx = int((x_max - x_min) / cell_size) + 1
        self.ny = int((y_max - y_min) / cell_size) + 1
        self.n_cells = self.nx * self.ny
        self.cell = ti.field(ti.i32, n)                  # cell of each particle
        self.count = ti.field(ti.i32, self.n_cells + 1)  # particles per cell
        self.start = ti.field(ti.i32, self.n_cells + 2)  # first entry of each cell in order
        self.cursor = ti.field(ti.i32, self.n_cells + 1)
        self.order = ti.field(ti.i32, n)                 # particle indices sorted by cell
        self.n_neighbours = ti.field(ti.i32, ps.n_fluid)  # list length of each fluid particle
        self.neighbours = ti.field(ti.i32, (ps.n_fluid, max_neighbours))
        self.most_neighbours = ti.field(ti.i32, ())       # most any particle had this step

    @ti.func
    def cell_coords(self, x):
        return ti.floor((x - ti.Vector(self.origin)) / self.cell_size, ti.i32)

    @ti.func
    def inside(self, c):
        return 0 <= c[0] < self.nx and 0 <= c[1] < self.ny

    def build(self):
        """Sort the particles into cells (the neighbour lists follow in the first pass)."""
        self._sort()

    @ti.kernel
    def _sort(self):
        self.most_neighbours[None] = 0
        for c in self.count:
            self.count[c] = 0
        for i in self.cell:  # cell of each particle
            c = self.cell_coords(self.ps.x[i])
            cell = self.n_cells
            if self.ps.kind[i] != Kind.INACTIVE and self.inside(c):
                cell = c[0] + c[1] * self.nx
            self.cell[i] = cell
            ti.atomic_add(self.count[cell], 1)
        ti.loop_config(serialize=True)
        for c in range(self.n_cells + 1):  # prefix sum
            self.start[c + 1] = self.start[c] + self.count[c]
            self.cursor[c] = self.start[c]
        ti.loop_config(serialize=True)
        for i in range(self.cell.shape[0]):  # stable scatter
            cell = self.cell[i]
            self.order[self.cursor[cell]] = i
            self.cursor[cell] += 1

    @ti.func
    def search_neighbours(self, i, task: ti.template(), acc: ti.template()):
        """Find the particles within 2h of fluid particle i in the 3x3 cells around it, record
        them in i's neighbour list and call task(i, j, r_ij, r2, acc) for each. The first pass
        of a step calls this; later passes of the same step read the list."""
        n = 0
        c = self.cell_coords(self.ps.x[i])
        for d in ti.static(ti.grouped(ti.ndrange((-1, 2), (-1, 2)))):
            cc = c + d
            if self.inside(cc):
                cell = cc[0] + cc[1] * self.nx
                for k in range(self.start[cell], self.start[cell + 1]):
                    j = self.order[k]
                    r_ij = self.ps.x[i] - self.ps.x[j]
                    r2 = r_ij.norm_sqr()
                    if 0.0 < r2 < self.cell_size**2:
                        if n < self.max_neighbours:
                            self.neighbours[i, n] = j
                        n += 1
                        task(i, j, r_ij, r2, acc)
        self.n_neighbours[i] = ti.min(n, self.max_neighbours)
        ti.atomic_max(self.most_neighbours[None], n)

    @ti.func
    def for_neighbours(self, i, task: ti.template(), acc: ti.template()):
        """Call task(i, j, r_ij, r2, acc) for every neighbour j of i found by the search."""
        for k in range(self.n_neighbours[i]):
            j = self.neighbours[i, k]
            r_ij = self.ps.x[i] - self.ps.x[j]
            task(i, j, r_ij, r_ij.norm_sqr(), acc)
