"""XSPH velocity smoothing (Monaghan 1989; docs/references.md 4.4): particles move with

    dx_i/dt = u_i + eps sum_j m_j (u_j - u_i) / rhobar_ij W_ij,   rhobar_ij = (rho_i + rho_j) / 2
"""

import taichi as ti


@ti.func
def xsph(u_ij, m_j, inv_rhobar, W_ij):
    """One neighbour's contribution to the XSPH correction (before the factor eps);
    inv_rhobar = 1 / rhobar_ij, shared with the artificial viscosity."""
    return -m_j * inv_rhobar * W_ij * u_ij
