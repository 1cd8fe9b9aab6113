"""The cell-grid neighbour search (sph/neighbours.py) against brute force."""

import numpy as np
import pytest


@pytest.fixture(scope="module")
def searched(taichi_cpu):
    ti = taichi_cpu
    from taichi_sph.sph.neighbours import NeighbourGrid
    from taichi_sph.sph.particles import Particles

    rng = np.random.default_rng(1)
    h = 0.013
    n_fluid, n_boundary = 1500, 200
    ps = Particles(n_fluid, n_boundary, 1, ti.f32)
    x = rng.uniform([0.0, 0.0], [0.5, 0.3], size=(n_fluid + n_boundary, 2))
    x[:5] = [[0.0, 0.0], [0.5, 0.3], [0.026, 0.026], [0.25, 0.0], [-0.3, 0.1]]  # edges, alone
    x[-3:] = [[2.0, 0.1], [0.25, 0.9], [-0.1, -0.1]]  # boundary particles far from the water
    ps.load(x[:n_fluid], np.full(n_fluid, 1000.0), np.full(n_fluid, 0.1),
            x[n_fluid:], np.ones(n_boundary, np.int32))
    grid = NeighbourGrid(ps, (-0.5, 2.5, -0.5, 1.0), 2 * h, ti.f32)
    count = ti.field(ti.i32, n_fluid)
    index_sum = ti.field(ti.i64, n_fluid)

    @ti.func
    def visit(i, j, r_ij, r2, acc: ti.template()):
        acc[0] += 1
        acc[1] += j

    @ti.kernel
    def search():
        for i in range(n_fluid):
            acc = ti.Vector([0, 0], ti.i64)
            grid.for_neighbours(i, visit, acc)
            count[i], index_sum[i] = acc[0], acc[1]

    grid.build()
    order1 = grid.order.to_numpy()
    grid.build()
    search()
    xs = ps.x.to_numpy()[:ps.n_real].astype(np.float64)
    return xs, h, n_fluid, count.to_numpy(), index_sum.to_numpy(), order1, grid


def test_neighbour_sets_equal_brute_force(searched):
    """Every fluid particle finds exactly the particles within 2h that a brute-force O(N^2)
    search finds (compared as count and index sum), including particles at the edges of the
    water, where the grid ends one cell row beyond it; a particle alone finds none. Exact: it
    is a set."""
    xs, h, n_fluid, count, index_sum, _, _ = searched
    d = np.linalg.norm(xs[:n_fluid, None, :] - xs[None, :, :], axis=2)
    # pairs at the f32 rounding distance from 2h can go either way: exclude them
    near = (d < 2 * h) & ~np.eye(n_fluid, len(xs), dtype=bool)
    ambiguous = np.abs(d - 2 * h) < 1e-6
    ok = ~ambiguous.any(axis=1)
    assert ok.sum() > 0.95 * n_fluid
    np.testing.assert_array_equal(count[ok], near.sum(axis=1)[ok])
    j = np.arange(len(xs))
    np.testing.assert_array_equal(index_sum[ok], (near * j[None, :]).sum(axis=1)[ok])
    assert count[4] == 0  # the particle placed alone


def test_build_is_deterministic_and_stable(searched):
    """Two builds give the same order (bitwise reproducible sums), and within a cell the
    particles keep their index order (the scatter is a stable counting sort)."""
    xs, _, _, _, _, order1, grid = searched
    n = len(xs)  # the active particles (no ghosts here); later slots are unused
    order2 = grid.order.to_numpy()[:n]
    np.testing.assert_array_equal(order1[:n], order2)
    assert sorted(order2) == list(range(n))
    cell = grid.cell.to_numpy()[:n]
    sorted_cells = cell[order2]
    assert np.all(np.diff(sorted_cells) >= 0)
    same = np.diff(sorted_cells) == 0
    assert np.all(np.diff(order2)[same] > 0)
