"""Monaghan (2000) artificial pressure against the tensile instability (REFERENCE 4.5).

Adds (R_i + R_j) f_ij^n to the pressure term of the momentum equation, with
f_ij = W(r_ij) / W(dx), n = 4, and R = 0.2 |p| / rho^2 for p < 0, 0.01 p / rho^2 for p > 0.
"""

import taichi as ti

N_EXPONENT = 4
EPS_NEGATIVE = 0.2
EPS_POSITIVE = 0.01


@ti.func
def R(p, rho):
    """The artificial-pressure coefficient of one particle."""
    r = EPS_POSITIVE * p / (rho * rho)
    if p < 0.0:
        r = EPS_NEGATIVE * -p / (rho * rho)
    return r


@ti.func
def artificial_pressure(p_i, rho_i, p_j, rho_j, W_ij, W_dx):
    """(R_i + R_j) (W_ij / W(dx))^4."""
    return (R(p_i, rho_i) + R(p_j, rho_j)) * (W_ij / W_dx) ** N_EXPONENT
