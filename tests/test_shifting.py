"""Particle shifting (sph/shifting.py, Lind et al. 2012): the shift moves a particle from where
particles crowd to where they are sparse, and the correction that comes with it gives the
particle the velocity and density of the place it lands, so it must recover the gradient of a
linear field from a lattice sum."""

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
