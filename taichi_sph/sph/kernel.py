"""Smoothing kernels in 2D, support 2h (docs/references.md 4.1): the paper's cubic spline
(Monaghan), and the Wendland C2 kernel, an option that does not let particles pair at larger
h/dx (Dehnen & Aly 2012; DualSPHysics' "quintic" Wendland kernel, docs/references.md 4.11).
The formulas and their numpy twins are in ``kernel_numpy.py``; tests/test_kernel.py checks
that each pair agrees. ``pair(name)`` gives the kernel a case asks for."""

import math

import taichi as ti

from .kernel_numpy import KAPPA  # noqa: F401  (support radius 2h)


@ti.func
def cubic_W_and_grad_W(r_ij, r, inv_r, h: ti.template()):
    """Cubic spline W(r) and its gradient with respect to x_i, for r_ij = x_i - x_j,
    r = |r_ij| > 0 and inv_r = 1 / r; h is a compile-time constant. Written without branches (a
    disordered flow makes a branch on q unpredictable): with a = max(2 - q, 0) and
    b = max(1 - q, 0), W = sigma / 4 (a^3 - 4 b^3) and dW/dq = 3 sigma / 4 (4 b^2 - a^2), the
    pieces of kernel_numpy.cubic_spline."""
    q = r * (1.0 / h)
    sigma = 10.0 / (7.0 * math.pi * h * h)
    a = ti.max(2.0 - q, 0.0)
    b = ti.max(1.0 - q, 0.0)
    w = 0.25 * sigma * (a * a * a - 4.0 * b * b * b)
    dw_dr = 0.75 * sigma / h * (4.0 * b * b - a * a)
    return w, dw_dr * inv_r * r_ij


@ti.func
def wendland_W_and_grad_W(r_ij, r, inv_r, h: ti.template()):
    """Wendland C2 W(r) = sigma (1 - q/2)^4 (2q + 1), sigma = 7 / (4 pi h^2), and its gradient
    dW/dq = -5 sigma q (1 - q/2)^3; arguments as for the cubic spline."""
    q = r * (1.0 / h)
    sigma = 7.0 / (4.0 * math.pi * h * h)
    s = ti.max(1.0 - 0.5 * q, 0.0)
    s3 = s * s * s
    w = sigma * s3 * s * (2.0 * q + 1.0)
    dw_dr = -5.0 * sigma / h * q * s3
    return w, dw_dr * inv_r * r_ij


KERNELS = {"cubic": cubic_W_and_grad_W, "wendland": wendland_W_and_grad_W}
