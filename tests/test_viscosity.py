"""The laminar viscosity (sph/viscosity.py, Morris et al. 1997 in the form of Lo & Shao 2002)
is the SPH form of nu times the Laplacian of u: summed over the neighbours of a particle on
the square lattice it must give nu lap u for fields whose Laplacian is known."""

import numpy as np
import pytest

RHO, DX, NU = 1000.0, 0.01, 1e-3


def _laminar_sum(ti, kernel_name, h, u_of):
    """a_0 = sum_j (laminar term of pair 0-j) for the particle at the origin of a lattice of
    spacing DX, velocities u_of(x, y), all at density RHO, masses RHO DX^2."""
    from taichi_sph.sph.kernel import KERNELS
    from taichi_sph.sph.viscosity import PHI2_OVER_H2, laminar_viscosity

    W_and_grad_W = KERNELS[kernel_name]
    n = int(np.ceil(2 * h / DX)) + 1
    s = np.arange(-n, n + 1) * DX
    X, Y = np.meshgrid(s, s)
    pos = np.column_stack([X.ravel(), Y.ravel()])
    pos = pos[np.hypot(*pos.T) > 0]
    u = np.column_stack(u_of(pos[:, 0], pos[:, 1]))
    u0 = np.array(u_of(0.0, 0.0), float)
    r_f = ti.Vector.field(2, ti.f64, len(pos))
    du_f = ti.Vector.field(2, ti.f64, len(pos))
    a = ti.Vector.field(2, ti.f64, ())
    n_pairs = len(pos)
    r_f.from_numpy(-pos)  # r_0j = x_0 - x_j
    du_f.from_numpy(u0 - u)  # u_0j

    @ti.kernel
    def total():
        for j in range(n_pairs):
            r = r_f[j].norm()
            _, gW = W_and_grad_W(r_f[j], r, 1.0 / r, h)
            a[None] += laminar_viscosity(du_f[j], r_f[j].dot(gW), RHO * DX**2, 1.0 / RHO,
                                         1.0 / (r * r + PHI2_OVER_H2 * h * h), NU)

    total()
    return a[None].to_numpy()


@pytest.mark.parametrize("kernel_name, h_over_dx", [("cubic", 1.3), ("wendland", 2.0)])
def test_laminar_viscosity_is_nu_laplacian(taichi_cpu, kernel_name, h_over_dx):
    """Uniform shear u = (y, 0) feels no viscous force (lap u = 0, to round-off: the
    lattice is symmetric); u = (y^2, 0) feels nu lap u = (2 nu, 0), and u = (x^2 + y^2, x^2)
    feels (4 nu, 2 nu), each within 2 %: the operator's lattice error at these h / dx,
    measured 0.02 % for the cubic spline at 1.3 dx and 1.5 % for Wendland C2 at 2 dx (whose
    regulariser phi^2 = 0.01 h^2 is 4 % of the nearest pairs' r^2)."""
    h = h_over_dx * DX
    a = _laminar_sum(taichi_cpu, kernel_name, h, lambda x, y: (y, 0 * x))
    assert np.abs(a).max() < 1e-9 * NU / DX**2
    a = _laminar_sum(taichi_cpu, kernel_name, h, lambda x, y: (y**2, 0 * x))
    assert a[0] == pytest.approx(2 * NU, rel=0.02) and abs(a[1]) < 1e-9
    a = _laminar_sum(taichi_cpu, kernel_name, h, lambda x, y: (x**2 + y**2, x**2))
    assert a == pytest.approx([4 * NU, 2 * NU], rel=0.02)
