"""Particle shifting (sph/shifting.py, Lind et al. 2012 and Sun et al. 2017): the shift moves a
particle from where particles crowd to where they are sparse, and the correction that comes
with it gives the particle the velocity and density of the place it lands, so it must recover
the gradient of a linear field from a lattice sum. The delta-plus shift must find the free
surface and keep to it and to the walls, and leave water at rest alone."""

import numpy as np
import pytest

RHO, DX = 1000.0, 0.01


def _lattice(h):
    n = int(np.ceil(2 * h / DX)) + 1
    s = np.arange(-n, n + 1) * DX
    X, Y = np.meshgrid(s, s)
    pos = np.column_stack([X.ravel(), Y.ravel()])
    return pos[np.hypot(*pos.T) > 0]


def _sums(ti, kernel_name, h, pos, u, rho, u0, rho0):
    """grad C, grad u, grad rho of a particle at the origin with neighbours at pos."""
    from taichi_sph.sph.kernel import KERNELS
    from taichi_sph.sph.shifting import gradient_terms

    W_and_grad_W = KERNELS[kernel_name]
    n_pairs = len(pos)
    r_f, du_f = ti.Vector.field(2, ti.f64, n_pairs), ti.Vector.field(2, ti.f64, n_pairs)
    drho_f = ti.field(ti.f64, n_pairs)
    grad_C, grad_rho = ti.Vector.field(2, ti.f64, ()), ti.Vector.field(2, ti.f64, ())
    grad_u = ti.Matrix.field(2, 2, ti.f64, ())
    r_f.from_numpy(-pos)  # r_0j = x_0 - x_j
    du_f.from_numpy(u - u0)  # u_j - u_0
    drho_f.from_numpy(rho - rho0)
    V = DX**2  # m / rho of every neighbour

    @ti.kernel
    def total():
        for j in range(n_pairs):
            r = r_f[j].norm()
            _, gW = W_and_grad_W(r_f[j], r, 1.0 / r, h)
            g_u, g_rho = gradient_terms(V, du_f[j], drho_f[j], gW)
            grad_u[None] += g_u
            grad_rho[None] += g_rho
            grad_C[None] += V * gW

    total()
    return grad_C[None].to_numpy(), grad_u[None].to_numpy(), grad_rho[None].to_numpy()


@pytest.mark.parametrize("kernel_name, h_over_dx", [("cubic", 1.3), ("wendland", 2.0)])
def test_correction_recovers_linear_gradients(taichi_cpu, kernel_name, h_over_dx):
    """u = (a x + b y, c x + d y) and rho = rho0 + e y (the hydrostatic density gradient):
    the difference-form sums give grad u = [[a, b], [c, d]] and grad rho = (0, e) within 2 %,
    twice the lattice sum's own error, sum_j V_j r_j (x) grad W_j + I, measured 1.05 % for the
    cubic spline at 1.3 dx and 0.08 % for Wendland C2 at 2 dx. A wrong sign or a transposed
    matrix would be off by 100 % or more."""
    h = h_over_dx * DX
    pos = _lattice(h)
    G = np.array([[0.3, -1.2], [0.7, 0.5]])
    e = RHO * 9.81 / 19.8**2
    _, grad_u, grad_rho = _sums(taichi_cpu, kernel_name, h, pos, pos @ G.T,
                                RHO + e * pos[:, 1], np.zeros(2), RHO)
    assert grad_u == pytest.approx(G, rel=0.02, abs=0.02 * np.abs(G).max())
    assert grad_rho == pytest.approx([0.0, e], abs=0.02 * e)


def test_shift_moves_a_particle_away_from_a_crowd(taichi_cpu):
    """The lattice on the +x side of a particle compressed by 10 % (particles crowd there):
    the shift points to -x, down the concentration gradient (Fick's law), and it vanishes for
    a particle at rest (D = A h |u| dt) and at a free surface (div r = 1, the half-plane's)."""
    ti = taichi_cpu
    from taichi_sph.sph.shifting import shift

    h = 2.0 * DX
    pos = _lattice(h)
    pos[pos[:, 0] > 0, 0] *= 0.9
    grad_C, _, _ = _sums(ti, "wendland", h, pos, np.zeros_like(pos), np.full(len(pos), RHO),
                         np.zeros(2), RHO)
    out = ti.Vector.field(2, ti.f64, 3)

    @ti.kernel
    def shifts(gx: ti.f64, gy: ti.f64):
        g = ti.Vector([gx, gy])
        out[0] = shift(g, 2.0, ti.Vector([0.3, 0.0]), 1e-4, 2.0, h)
        out[1] = shift(g, 2.0, ti.Vector([0.0, 0.0]), 1e-4, 2.0, h)
        out[2] = shift(g, 1.0, ti.Vector([0.3, 0.0]), 1e-4, 2.0, h)

    shifts(*grad_C)
    dr = out.to_numpy()
    assert dr[0][0] < 0 and abs(dr[0][1]) < 1e-6 * abs(dr[0][0])
    assert np.all(dr[1] == 0) and np.all(dr[2] == 0)


def _half_plane(rows=12, cols=20):
    """A lattice filling y <= 0 (spacing DX) under a flat free surface at its top row."""
    X, Y = np.meshgrid(np.arange(-cols, cols + 1) * DX, -np.arange(rows) * DX)
    return np.column_stack([X.ravel(), Y.ravel()])


def test_delta_plus_finds_the_free_surface(taichi_cpu):
    """The delta-plus shift's surface test (smallest eigenvalue lambda of the moment matrix
    A_i below 0.55, shifting.py) under a flat surface, Wendland C2 at h = 2 dx: the top row
    has lambda = 0.50 (half its support is empty) and is flagged, the row below has 0.70 and
    the next 0.94 and are not, and deep in the water lambda = 1 within the lattice sum's
    0.2 %. A test with one row too many or too few would flag the second row or miss the top."""
    ti = taichi_cpu
    from taichi_sph.sph.gradient_correction import moment_term
    from taichi_sph.sph.kernel import KERNELS
    from taichi_sph.sph.shifting import LAMBDA_SURFACE, smallest_eigenvalue

    h, pos = 2.0 * DX, _half_plane()
    W_and_grad_W = KERNELS["wendland"]
    n = len(pos)
    x = ti.Vector.field(2, ti.f64, n)
    x.from_numpy(pos)
    depths = [0, 1, 2, 5]
    n_depths = len(depths)
    lam = ti.field(ti.f64, len(depths))
    centre = [int(np.argmin(np.abs(pos[:, 0]) + np.abs(pos[:, 1] + d * DX))) for d in depths]
    which = ti.field(ti.i32, len(depths))
    which.from_numpy(np.array(centre, np.int32))

    @ti.kernel
    def eigenvalues():
        for k in range(n_depths):
            i = which[k]
            A = ti.Matrix.zero(ti.f64, 2, 2)
            for j in range(n):
                r_ij = x[i] - x[j]
                r = r_ij.norm()
                if 0.0 < r < 2.0 * h:
                    _, gW = W_and_grad_W(r_ij, r, 1.0 / r, h)
                    A += moment_term(DX * DX, r_ij, gW)
            lam[k] = smallest_eigenvalue(A)

    eigenvalues()
    got = lam.to_numpy()
    assert got == pytest.approx([0.50, 0.70, 0.94, 1.0], abs=0.01)
    assert got[0] < LAMBDA_SURFACE < got[1]


def test_delta_plus_shift_keeps_to_the_surface_and_walls(taichi_cpu):
    """Under the surface the shift moves a particle only along it (its normal component,
    which would lift water into the sparser surface layer, is removed), and next to a wall
    only along the wall; on the surface, and where the surface meets a wall or two walls
    meet, it does not move; inside the water it moves down the concentration gradient by
    A+ h U dt |sum|."""
    ti = taichi_cpu
    from taichi_sph.sph.shifting import A_PLUS, plus_shift

    h, U, dt = 2.0 * DX, 2.0, 1e-4
    out = ti.Vector.field(2, ti.f64, 6)

    @ti.kernel
    def shifts():
        s = ti.Vector([3.0, -20.0])  # a sum pointing down and along the surface
        up, none = ti.Vector([0.0, 0.7]), ti.Vector([0.0, 0.0])
        wall = ti.Vector([1.0, 0.0])  # the normal of a wall at the particle's left
        out[0] = plus_shift(s, 0, up, 0, none, U, dt, h)  # under the surface
        out[1] = plus_shift(s, 1, up, 0, none, U, dt, h)  # on it
        out[2] = plus_shift(s, 0, none, 0, none, U, dt, h)  # inside the water
        out[3] = plus_shift(s, 0, none, 1, wall, U, dt, h)  # next to a wall
        out[4] = plus_shift(s, 0, up, 1, wall, U, dt, h)  # where the surface meets it
        out[5] = plus_shift(s, 0, none, 2, wall, U, dt, h)  # in a corner

    shifts()
    dr = out.to_numpy()
    scale = A_PLUS * h * U * dt
    assert dr[0] == pytest.approx([-3.0 * scale, 0.0], rel=1e-6, abs=1e-6 * scale)  # f32
    assert dr[2] == pytest.approx([-3.0 * scale, 20.0 * scale], rel=1e-6)
    assert dr[3] == pytest.approx([0.0, 20.0 * scale], rel=1e-6, abs=1e-6 * scale)
    assert np.all(dr[[1, 4, 5]] == 0.0)


def test_delta_plus_leaves_still_water_still(run_small):
    """A lattice at rest is already ordered: with the delta-plus shift on (and the wave
    scheme's kernel it is meant for) still water stays still for 1 s, two sloshing periods:
    no particle is carried more than dx/4 (the shift would drag the top rows or the corners
    by dx or more if the surface or the walls drew it), and the largest speed stays below 1 %
    of sqrt(g d), as without the shift (test_still_water.py)."""
    from taichi_sph.rundir import load_snapshot

    out, summary, cfg = run_small("still_water", "numerics.dx=0.02", "case.t_end=1.0",
                                  'numerics.kernel="wendland"', "numerics.h_over_dx=2.0",
                                  'numerics.shifting="delta_plus"')
    first = load_snapshot(out / summary["snapshots"][0]["file"])
    last = load_snapshot(out / summary["snapshots"][-1]["file"])
    fluid = first["kind"] == 0
    d, dx = cfg["geometry"]["water_depth"], cfg["numerics"]["dx"]
    moved = np.linalg.norm(last["pos"][fluid] - first["pos"][fluid], axis=1)
    assert summary["status"] == "completed"
    assert moved.max() < dx / 4
    assert np.linalg.norm(last["vel"][fluid], axis=1).max() < 0.01 * np.sqrt(9.81 * d)


def test_delta_plus_resumes_to_the_same_bits(taichi_cpu, tmp_path):
    """The surface flags a step reads are the last step's, so they are part of the state:
    a run stopped and resumed from its checkpoint ends with the same bits as one that ran
    through."""
    from taichi_sph.case.loading import load_case
    from taichi_sph.run.loop import run_case
    from taichi_sph.rundir import load_snapshot

    cfg = load_case("stokes", ["numerics.dx=0.01", "geometry.water_depth=0.2",
                               "geometry.height=0.35", "geometry.length=2.5", "wave.H=0.05",
                               "absorber.start=1.5", 'numerics.shifting="delta_plus"',
                               "gauges.x=[0.5]", "case.t_end=0.06", "case.snapshot_every=0.03"])
    whole = run_case(cfg, tmp_path / "whole", progress=False)
    run_case(cfg, tmp_path / "part", progress=False, stop_after_steps=90)
    resumed = run_case(cfg, tmp_path / "part", resume=True, progress=False)
    a = load_snapshot(tmp_path / "whole" / whole["snapshots"][-1]["file"])
    b = load_snapshot(tmp_path / "part" / resumed["snapshots"][-1]["file"])
    for key in ("pos", "vel", "rho"):
        np.testing.assert_array_equal(a[key], b[key])
