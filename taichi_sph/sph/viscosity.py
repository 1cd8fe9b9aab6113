"""Monaghan's artificial viscosity (paper eq. 9; docs/references.md 4.3).

    Pi_ij = - alpha h c0 (u_ij . r_ij) / (rhobar_ij (r_ij^2 + phi^2))   if u_ij . r_ij < 0, else 0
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
