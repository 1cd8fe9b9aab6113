"""Viscosity: Monaghan's artificial viscosity (paper eq. 9; docs/references.md 4.3),

    Pi_ij = - alpha h c0 (u_ij . r_ij) / (rhobar_ij (r_ij^2 + phi^2))   if u_ij . r_ij < 0, else 0

and, an option the paper does not have, the laminar viscosity of Morris et al. (1997) in the
form of Lo & Shao (2002) (docs/references.md 4.12),

    (du_i/dt)_visc = sum_j m_j 4 nu (r_ij . grad_i W_ij) / ((rho_i + rho_j)(r_ij^2 + phi^2)) u_ij

    phi^2 = 0.01 h^2,  u_ij = u_i - u_j,  r_ij = x_i - x_j,  rhobar_ij = (rho_i + rho_j) / 2
"""

import taichi as ti

#: phi^2 / h^2: keeps 1 / (r^2 + phi^2) finite as two particles meet (also used by the time
#: step's viscous condition and by the density diffusion).
PHI2_OVER_H2 = 0.01


@ti.func
def artificial_viscosity(u_dot_r, inv_rhobar, inv_r2_phi2, alpha, h, c0):
    """Eq. 9, from u_ij . r_ij and the reciprocals 1 / rhobar_ij and 1 / (r_ij^2 + phi^2)
    that the other terms of the pair share; max(-u_ij . r_ij, 0) is the "if approaching"
    without a branch."""
    return alpha * h * c0 * ti.max(-u_dot_r, 0.0) * inv_rhobar * inv_r2_phi2


@ti.func
def laminar_viscosity(u_ij, r_dot_grad_W, m_j, inv_rhobar, inv_r2_phi2, nu):
    """Pair j's share of the laminar viscous acceleration of i; 4 / (rho_i + rho_j) is
    2 / rhobar_ij. It opposes u_ij (r_ij . grad W < 0) in proportion to nu."""
    return 2.0 * nu * m_j * inv_rhobar * r_dot_grad_W * inv_r2_phi2 * u_ij
