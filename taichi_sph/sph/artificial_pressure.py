"""Monaghan (2000) artificial pressure against the tensile instability (docs/references.md 4.5).

Adds (R_i + R_j) f_ij^n to the pressure term of the momentum equation, with
f_ij = W(r_ij) / W(dx), n = 4, and R = 0.2 |p| / rho^2 for p < 0, 0.01 p / rho^2 for p > 0.
The functions take P = p / rho^2, the pressure term each particle already carries.
"""

import taichi as ti

N_EXPONENT = 4
EPS_NEGATIVE = 0.2
EPS_POSITIVE = 0.01


@ti.func
def R(P):
    """The artificial-pressure coefficient of one particle, from P = p / rho^2."""
    r = EPS_POSITIVE * P
    if P < 0.0:
        r = -EPS_NEGATIVE * P
    return r


@ti.func
def artificial_pressure(P_i, P_j, W_ij, W_dx: ti.template()):
    """(R_i + R_j) (W_ij / W(dx))^4; W_dx is a compile-time constant."""
    f = W_ij * (1.0 / W_dx)
    return (R(P_i) + R(P_j)) * (f * f) * (f * f)
