"""Tait equation of state (paper eq. 8; docs/references.md 4.2).

    p = B [(rho / rho0)^gamma - 1],   B = c0^2 rho0 / gamma,   gamma = 7

``pressure`` and ``density`` are plain arithmetic: the solver compiles them into its kernels
(``ti.func``) and calls them from numpy for the initial state, one source for both.
"""

GAMMA = 7.0


def tait_B(c0: float, rho0: float) -> float:
    """The stiffness B of eq. 8 [Pa]."""
    return c0 * c0 * rho0 / GAMMA


def pressure(rho, rho0, B):
    """Eq. 8: pressure from density."""
    return B * ((rho / rho0) ** GAMMA - 1.0)


def density(p, rho0, B):
    """Eq. 8 inverted: density from pressure."""
    return rho0 * (1.0 + p / B) ** (1.0 / GAMMA)
