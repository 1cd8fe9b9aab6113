"""The cell-grid neighbour search (sph/neighbours.py) against brute force."""

import numpy as np
import pytest


def _search(ti, boundary_particles: bool):
    """1500 fluid and 200 boundary particles scattered at random, searched by the grid:
    positions, h, the fluid count, each fluid particle's neighbour count and index sum, the
    order of a first build, and the grid."""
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
    grid = NeighbourGrid(ps, (-0.5, 2.5, -0.5, 1.0), 2 * h, ti.f32,
                         boundary_particles=boundary_particles)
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


def _strip_pairs(ti, grid):
    """The symmetric pass's walk (for_pairs_in_strip over every strip): for each particle
    the pairs it was in, the index sum of its partners, and the first and last strip whose
    pairs touched it."""
    n = grid.ps.n
    count, index_sum = ti.field(ti.i32, n), ti.field(ti.i64, n)
    first, last = ti.field(ti.i32, n), ti.field(ti.i32, n)
    k_now = ti.field(ti.i32, ())

    @ti.func
    def visit(i, j, r_ij, r2):
        for a, b in ti.static(((i, j), (j, i))):
            count[a] += 1
            index_sum[a] += b
            first[a] = ti.min(first[a], k_now[None])
            last[a] = ti.max(last[a], k_now[None])

    @ti.kernel
    def walk():
        for a in range(n):
            first[a], last[a] = 1 << 30, -1
        ti.loop_config(serialize=True)
        for k in range(grid.n_strips()):
            k_now[None] = k
            grid.for_pairs_in_strip(k, visit)

    walk()
    return count.to_numpy(), index_sum.to_numpy(), first.to_numpy(), last.to_numpy()


def _brute_force(xs, h, n_fluid, candidates):
    """Neighbour count and index sum of each fluid particle among ``candidates`` (a mask of
    the particles), by an O(N^2) search, and the fluid particles that no pair at the f32
    rounding distance from 2h makes ambiguous (such a pair can go either way)."""
    d = np.linalg.norm(xs[:n_fluid, None, :] - xs[None, :, :], axis=2)
    near = (d < 2 * h) & ~np.eye(n_fluid, len(xs), dtype=bool) & candidates[None, :]
    ok = ~(np.abs(d - 2 * h) < 1e-6).any(axis=1)
    j = np.arange(len(xs))
    return near.sum(axis=1), (near * j[None, :]).sum(axis=1), ok


@pytest.fixture(scope="module")
def searched(taichi_cpu):
    return _search(taichi_cpu, boundary_particles=True)


def test_neighbour_sets_equal_brute_force(searched):
    """Every fluid particle finds exactly the particles within 2h that a brute-force O(N^2)
    search finds (compared as count and index sum), including particles at the edges of the
    water, where the grid ends one cell row beyond it; a particle alone finds none. Exact: it
    is a set."""
    xs, h, n_fluid, count, index_sum, _, _ = searched
    near_count, near_sum, ok = _brute_force(xs, h, n_fluid, np.ones(len(xs), bool))
    assert ok.sum() > 0.95 * n_fluid
    np.testing.assert_array_equal(count[ok], near_count[ok])
    np.testing.assert_array_equal(index_sum[ok], near_sum[ok])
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


def test_grid_without_boundary_particles(taichi_cpu):
    """With ``boundary_particles = False`` (walls whose Lennard-Jones force comes from the
    wall lines) the searches find exactly the fluid neighbours within 2h and no boundary
    particle: exact, it is a set."""
    xs, h, n_fluid, count, index_sum, _, _ = _search(taichi_cpu, boundary_particles=False)
    fluid = np.arange(len(xs)) < n_fluid
    near_count, near_sum, ok = _brute_force(xs, h, n_fluid, fluid)
    assert ok.sum() > 0.95 * n_fluid
    np.testing.assert_array_equal(count[ok], near_count[ok])
    np.testing.assert_array_equal(index_sum[ok], near_sum[ok])
    with_boundary, _, _ = _brute_force(xs, h, n_fluid, np.ones(len(xs), bool))
    assert (with_boundary > near_count).sum() > 100  # the boundary particles were in reach


def test_strips_find_each_pair_once(searched, taichi_cpu):
    """The symmetric pass's walk through the strips finds every pair within 2h exactly once:
    each fluid particle is in as many pairs, with the same partners (index sum), as the
    brute-force search finds neighbours. And the pairs that touch a particle all come from
    one strip or two neighbouring ones, so strips of the same parity, which run at the same
    time, never share a particle. Exact: sets and integers."""
    xs, h, n_fluid, _, _, _, grid = searched
    count, index_sum, first, last = _strip_pairs(taichi_cpu, grid)
    near_count, near_sum, ok = _brute_force(xs, h, n_fluid, np.ones(len(xs), bool))
    np.testing.assert_array_equal(count[:n_fluid][ok], near_count[ok])
    np.testing.assert_array_equal(index_sum[:n_fluid][ok], near_sum[ok])
    touched = count[:len(xs)] > 0
    assert touched.sum() > 0.95 * len(xs)
    assert np.all(last[:len(xs)][touched] - first[:len(xs)][touched] <= 1)
