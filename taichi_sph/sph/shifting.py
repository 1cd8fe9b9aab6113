"""Particle shifting (Lind et al. 2012, with the coefficient of Skillen et al. 2013 and the
free-surface factor of DualSPHysics, Mokos 2013; docs/references.md 4.10): an option the paper
does not have, against the particle disorder that a long wave run builds up.

Each step a fluid particle moves, on top of its velocity, by

    delta r_i = - A_fs D_i grad C_i,    D_i = A h |u_i| dt,
    grad C_i = sum_j V_j grad_i W_ij    (V_j = m_j / rho_j)

down the gradient of the particle concentration C (Fick's law: particles drift from where they
crowd to where they are sparse), with A = 2 (Skillen's range is 1-6). Near the free surface
the kernel support is cut off and grad C points out of the water, so the shift is scaled by

    A_fs = (div r_i - 1.5) / (2 - 1.5) clipped to [0, 1],  div r_i = - sum_j V_j r_ij . grad_i W_ij

which is 2 (the dimension) inside the water and falls towards 1 at the surface: particles on
the surface are not shifted, those a few layers in only partly. Ghost particles count in both
sums, so a wall does not look like a free surface.

A shifted particle leaves its streamline; with ``shifting_correct`` (Lind et al. 2012, the
Taylor-series correction of their section on shifting) it takes the velocity and density of
the place it moves to,

    phi_i <- phi_i + delta r_i . grad phi_i,   grad phi_i = sum_j V_j (phi_j - phi_i) grad_i W_ij,

so that the shift moves particles through the flow without dragging the flow with them.
"""

import taichi as ti

DIV_R_BULK = 2.0  # div r inside the water (2D)
DIV_R_SURFACE = 1.5  # below it a particle is at the free surface and is not shifted


@ti.func
def gradient_terms(V_j, u_ji, rho_ji, gW):
    """Pair j's share of grad u_i (a 2x2 matrix, [a, b] = d u_a / d x_b) and of grad rho_i:
    V_j (phi_j - phi_i) grad_i W_ij."""
    return V_j * u_ji.outer_product(gW), V_j * rho_ji * gW


@ti.func
def shift(grad_C, div_r, u, dt, A, h):
    """delta r_i of one particle for a step dt."""
    a_fs = ti.math.clamp((div_r - DIV_R_SURFACE) / (DIV_R_BULK - DIV_R_SURFACE), 0.0, 1.0)
    return -a_fs * A * h * u.norm() * dt * grad_C
