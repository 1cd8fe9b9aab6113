"""The smoothing kernels (sph/kernel.py), cubic spline and Wendland C2, and their numpy twins
(sph/kernel_numpy.py): each property is checked for both."""

import numpy as np
import pytest

from taichi_sph.sph.kernel_numpy import KERNELS, cubic_spline


def _taichi_kernel_values(ti, r_xy, h, name):
    from taichi_sph.sph.kernel import KERNELS as TI_KERNELS

    W_and_grad_W = TI_KERNELS[name]

    n = len(r_xy)
    r_f = ti.Vector.field(2, ti.f64, n)
    w_f = ti.field(ti.f64, n)
    g_f = ti.Vector.field(2, ti.f64, n)
    r_f.from_numpy(r_xy)

    @ti.kernel
    def evaluate():
        for i in range(n):
            r = r_f[i].norm()
            if r > 0:
                w_f[i], g_f[i] = W_and_grad_W(r_f[i], r, 1.0 / r, h)
            else:  # the solver never asks for r = 0; W(0) is the limit r -> 0
                w_f[i], _ = W_and_grad_W(ti.Vector([1e-9 * h, 0.0]), 1e-9 * h, 1e9 / h, h)

    evaluate()
    return w_f.to_numpy(), g_f.to_numpy()


@pytest.fixture(scope="module", params=sorted(KERNELS))
def grid_values(taichi_cpu, request):
    h, n = 0.013, 401
    s = np.linspace(-2.1 * h, 2.1 * h, n)
    X, Y = np.meshgrid(s, s)
    r_xy = np.column_stack([X.ravel(), Y.ravel()])
    w, g = _taichi_kernel_values(taichi_cpu, r_xy, h, request.param)
    return h, r_xy, w, g, (s[1] - s[0]) ** 2, KERNELS[request.param]


def test_normalisation(grid_values):
    """The integral of W over the plane is 1 (a kernel is a smoothed delta). Midpoint rule on
    a 401^2 grid over the support: its error is about 1e-4, so 1e-3 is the tolerance."""
    h, r_xy, w, g, dA, twin = grid_values
    assert abs(w.sum() * dA - 1.0) < 1e-3


def test_gradient_moments(grid_values):
    """grad W integrates to 0 (odd), and the integral of x dW/dx is -1 (so that SPH
    reproduces a linear field's gradient exactly). Same quadrature error bound as above."""
    h, r_xy, w, g, dA, twin = grid_values
    assert np.abs(g.sum(axis=0) * dA).max() < 1e-3 / h
    assert abs((r_xy[:, 0] * g[:, 0]).sum() * dA + 1.0) < 2e-3


def test_gradient_is_derivative(grid_values):
    """grad W is the derivative of W: compared with a central difference of the numpy
    kernel at step 1e-7 h, whose truncation error is far below the 1e-5 relative tolerance."""
    h, r_xy, w, g, dA, twin = grid_values
    r = np.linalg.norm(r_xy, axis=1)
    sel = (r > 0.05 * h) & (r < 1.95 * h) & (np.abs(r - h) > 0.01 * h)
    eps = 1e-7 * h
    dw = (twin(r[sel] + eps, h) - twin(r[sel] - eps, h)) / (2 * eps)
    expected = dw[:, None] * r_xy[sel] / r[sel, None]
    scale = np.abs(expected).max()
    assert np.abs(g[sel] - expected).max() < 1e-5 * scale


def test_compact_support_and_numpy_twin(grid_values):
    """W vanishes beyond 2h, and the Taichi and numpy kernels agree to f32 round-off (the
    session's default precision, 1e-6 relative)."""
    h, r_xy, w, g, dA, twin = grid_values
    r = np.linalg.norm(r_xy, axis=1)
    assert np.all(w[r >= 2 * h] == 0)
    np.testing.assert_allclose(w, twin(r, h), rtol=1e-5, atol=1e-6 * w.max())


def test_lattice_partition_of_unity():
    """On the initial lattice (h = 1.3 dx) the particle sum dx^2 sum_j W_ij is 1 within 1 %:
    the interpolation error of a full kernel support at this h/dx."""
    dx, h = 0.01, 0.013
    s = np.arange(-5, 6) * dx
    X, Y = np.meshgrid(s, s)
    total = dx * dx * cubic_spline(np.hypot(X, Y), h).sum()
    assert abs(total - 1.0) < 0.01
