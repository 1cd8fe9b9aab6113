"""Neighbour search on a uniform cell grid of cell size 2h, rebuilt every step.

Counting sort in three passes, O(N): count the particles of each cell, prefix-sum the
counts into cell starts, then scatter particle indices into ``order`` in index order.
The scatter and the prefix sum run serially so the order inside a cell, and with it every
neighbour sum, is the same on every run: same input, same output bits.
Particles outside the grid go to an extra last cell that no search visits.
"""

import taichi as ti

from .particles import INACTIVE


@ti.data_oriented
class NeighbourGrid:
    def __init__(self, ps, domain, cell_size: float):
        self.ps = ps
        n = ps.n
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

    @ti.func
    def cell_coords(self, x):
        return ti.floor((x - ti.Vector(self.origin)) / self.cell_size, ti.i32)

    @ti.func
    def inside(self, c):
        return 0 <= c[0] < self.nx and 0 <= c[1] < self.ny

    @ti.kernel
    def build(self):
        for c in self.count:
            self.count[c] = 0
        for i in self.cell:  # cell of each particle
            c = self.cell_coords(self.ps.x[i])
            cell = self.n_cells
            if self.ps.kind[i] != INACTIVE and self.inside(c):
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
    def for_neighbours(self, i, x: ti.template(), task: ti.template(), acc: ti.template()):
        """Call task(i, j, acc) for every particle j != i in the 3x3 cells around x[i]."""
        c = self.cell_coords(x[i])
        for d in ti.static(ti.grouped(ti.ndrange((-1, 2), (-1, 2)))):
            cc = c + d
            if self.inside(cc):
                cell = cc[0] + cc[1] * self.nx
                for k in range(self.start[cell], self.start[cell + 1]):
                    j = self.order[k]
                    if j != i:
                        task(i, j, acc)
