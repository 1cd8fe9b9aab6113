"""XSPH velocity smoothing (Monaghan 1989; docs/references.md 4.4): particles move with

    dx_i/dt = u_i + eps sum_j m_j (u_j - u_i) / rhobar_ij W_ij
"""

import taichi as ti


@ti.func
def xsph(u_ij, m_j, rho_i, rho_j, W_ij):
    """One neighbour's contribution to the XSPH correction (before the factor eps)."""
    return -m_j / (0.5 * (rho_i + rho_j)) * W_ij * u_ij
