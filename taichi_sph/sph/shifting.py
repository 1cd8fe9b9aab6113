"""Particle shifting: an option the paper does not have, against the particle disorder that a
long wave run builds up. Two forms, ``numerics.shifting``:

``"fickian"`` (Lind et al. 2012, with the coefficient of Skillen et al. 2013 and the
free-surface factor of DualSPHysics, Mokos 2013; docs/references.md 4.10). Each step a fluid
particle moves, on top of its velocity, by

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

``"delta_plus"`` (Sun et al. 2017, the delta-plus-SPH shift; docs/references.md 4.14): a shift
that does not scale with the particle's own speed, so that it orders slow water too,

    delta r_i = - A+ h U dt sum_j [1 + R (W_ij / W(dx))^n] V_j grad_i W_ij

(Sun's CFL Ma (2h)^2 written per time step: A+ = 4, U the case's reference speed u_ref; the
R-term, R = 0.2 and n = 4, keeps particles from clustering as Monaghan's artificial pressure
does), with the free surface treated by geometry instead of by a factor:
- a particle whose moment matrix A_i = sum_j V_j grad_i W_ij (x) (x_j - x_i) has a smallest
  eigenvalue lambda_i < 0.55 (Marrone et al. 2010: 1 inside the water, 0.5 on a flat surface,
  0.70 one row down, 0.94 two rows down, for Wendland C2 at h = 2 dx) is on the surface and
  is not shifted;
- a particle with surface particles within its support moves only along the surface:
  delta r_i <- (I - n n) delta r_i, n the unit vector towards those particles (kernel-
  weighted mean of x_j - x_i over them), so the shift cannot push water up into the sparser
  surface layer;
- a particle within 2h of a wall (one that the wall mirrors, boundary.py) moves only along
  it, delta r_i <- (I - n n) delta r_i with the wall's normal n;
- a particle next to two of these (a corner, where the two walls' ghosts leave the quadrant
  beyond both empty and would draw particles into it, or where the surface meets a wall)
  is not shifted;
- every other particle takes the whole shift.
The surface flags a particle's neighbours show it are those of the step before (the flags of
this step are found in the same neighbour pass), a lag of one step of dt.
"""

import taichi as ti

DIV_R_BULK = 2.0  # div r inside the water (2D)
DIV_R_SURFACE = 1.5  # below it a particle is at the free surface and is not shifted
A_PLUS = 4.0  # Sun et al.'s CFL Ma (2h)^2 per step, for dt = CFL h / c0 and Ma = U / c0
R_TENSILE, N_TENSILE = 0.2, 4  # Sun et al. 2017's anti-clustering term
LAMBDA_SURFACE = 0.55  # smallest eigenvalue of A_i below which a particle is on the surface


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


@ti.func
def plus_term(V_j, w, W_dx, gW):
    """Pair j's share of the delta-plus sum: [1 + R (W_ij / W(dx))^n] V_j grad_i W_ij."""
    q = w / W_dx
    return (1.0 + R_TENSILE * q ** N_TENSILE) * V_j * gW


@ti.func
def smallest_eigenvalue(A):
    """lambda_i: the smaller eigenvalue of the symmetric part of the 2x2 moment matrix."""
    mean = 0.5 * (A[0, 0] + A[1, 1])
    half_diff, off = 0.5 * (A[0, 0] - A[1, 1]), 0.5 * (A[0, 1] + A[1, 0])
    return mean - ti.sqrt(half_diff * half_diff + off * off)


@ti.func
def plus_shift(sum_plus, on_surface, towards_surface, n_walls, wall_normal, U, dt, h):
    """delta r_i of the delta-plus shift for a step dt: none on the surface; along the one
    surface or wall it is next to (towards_surface: the kernel-weighted sum of x_j - x_i over
    surface neighbours, 0 if there are none; n_walls: how many walls mirror the particle,
    wall_normal: one of their normals), none where two of them meet; all of it inside the
    water."""
    dr = -A_PLUS * h * U * dt * sum_plus
    near_surface = towards_surface.norm_sqr() > 0.0
    if on_surface or n_walls + near_surface > 1:
        dr *= 0.0
    elif near_surface or n_walls == 1:
        n = wall_normal
        if near_surface:
            n = towards_surface.normalized()
        dr -= n.dot(dr) * n
    return dr
