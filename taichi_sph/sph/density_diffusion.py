"""Density diffusion (delta-SPH), Fourtakas et al. (2019) form (docs/references.md 4.8).

An option the paper does not have: its authors name the equation-of-state pressure error as
what to improve, and this term is today's standard cure. It adds to the continuity equation

    d rho_i/dt += 2 delta h c0 (rho_i - rho_j + rho^H_ij) (r_ij . grad_i W_ij) / (r_ij^2 + phi^2)
    m_j / rho_j

with V_j = m_j / rho_j and rho^H_ij = rho0 [(1 + rho0 g (z_i - z_j) / B)^(1/7) - 1] the hydrostatic
density difference,
subtracted so that still water does not diffuse towards uniform density. Within a kernel
support |z_i - z_j| < 2h the argument rho0 g (z_i - z_j) / B is below 1e-2, so we use its first
order, rho^H_ij = rho0 g (z_i - z_j) / c0^2 (B gamma = rho0 c0^2): the neglected term is
3/49 of the argument squared, under 1e-5 of rho^H, and a power per pair is saved.
"""

import taichi as ti


@ti.func
def density_diffusion(rho_i, rho_j, V_j, r_ij, gW, inv_r2_phi2, delta, h, c0, rho0, g):
    """The delta-SPH term of one pair; g is the magnitude of gravity, inv_r2_phi2 the
    1 / (r_ij^2 + phi^2) the viscosity shares (phi^2 = 0.01 h^2, viscosity.py)."""
    rho_H = rho0 * g * r_ij[1] / (c0 * c0)
    return 2.0 * delta * h * c0 * (rho_i - rho_j + rho_H) * r_ij.dot(gW) * inv_r2_phi2 * V_j
