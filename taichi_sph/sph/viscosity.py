"""Monaghan's artificial viscosity (paper eq. 9; docs/references.md 4.3).

    Pi_ij = - alpha h c0 (u_ij . r_ij) / (rhobar_ij (r_ij^2 + phi^2))   if u_ij . r_ij < 0, else 0
    phi^2 = 0.01 h^2,  u_ij = u_i - u_j,  r_ij = x_i - x_j,  rhobar_ij = (rho_i + rho_j) / 2
"""

import taichi as ti

#: phi^2 / h^2: keeps 1 / (r^2 + phi^2) finite as two particles meet (also used by the time
#: step's viscous condition and by the density diffusion).
PHI2_OVER_H2 = 0.01


@ti.func
def artificial_viscosity(u_ij, r_ij, r2, rho_i, rho_j, alpha, h, c0):
    """Eq. 9."""
    u_dot_r = u_ij.dot(r_ij)
    Pi = 0.0
    if u_dot_r < 0.0:
        Pi = -alpha * h * c0 * u_dot_r / (0.5 * (rho_i + rho_j) * (r2 + PHI2_OVER_H2 * h * h))
    return Pi
