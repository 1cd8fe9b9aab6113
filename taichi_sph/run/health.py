"""The run's health check, every ``HEALTH_EVERY`` steps: a run that goes unstable (NaN,
density out of range, particles leaving the tank or crossing a wall, clumping) stops with a
message that names the check, the particle, where and when."""

from __future__ import annotations

import math

import numpy as np

HEALTH_EVERY = 20  # steps between health checks
DENSITY_RANGE = (0.7, 1.3)  # rho / rho0 allowed, as DualSPHysics' RhopOut limits
CLUMPING = 3.0  # neighbours above this many times the initial lattice's: particles clump


def lost_particles(x: np.ndarray, domain) -> np.ndarray:
    """Which fluid particles are outside the domain (x_min, x_max, y_min, y_max)."""
    x0, x1, y0, y1 = domain
    return ~((x[:, 0] > x0) & (x[:, 0] < x1) & (x[:, 1] > y0) & (x[:, 1] < y1))


def health(solver, t: float) -> str | None:
    """None if the fluid is healthy, else what failed, where and when (particles by their
    number in the run's first snapshot)."""
    ps = solver.ps
    f = ps.fluid_arrays(x=ps.x, u=ps.u, rho=ps.rho)
    x, u, rho = f["x"], f["u"], f["rho"]
    bad = ~(np.isfinite(x).all(1) & np.isfinite(u).all(1) & np.isfinite(rho))
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        return f"NaN or infinite value at t = {t:.4f} s in fluid particle {i} (near x = {x[i]})"
    ratio = rho / solver.rho0
    out = (ratio < DENSITY_RANGE[0]) | (ratio > DENSITY_RANGE[1])
    if out.any():
        i = int(np.flatnonzero(out)[0])
        return (f"density {rho[i]:.1f} kg/m^3 outside {DENSITY_RANGE[0]}-{DENSITY_RANGE[1]} "
                f"rho0 at t = {t:.4f} s, fluid particle {i} at x = {x[i].round(4).tolist()}")
    lost = lost_particles(x, solver.setup.domain)
    if lost.any():
        i = int(np.flatnonzero(lost)[0])
        return (f"{int(lost.sum())} fluid particle(s) left the domain by t = {t:.4f} s "
                f"(particle {i} at x = {x[i].round(4).tolist()})")
    most = solver.most_neighbours()
    limit = int(CLUMPING * math.pi * (2.0 * solver.h / solver.dx) ** 2)  # 64 at h = 1.3 dx
    if most > limit:
        return (f"a fluid particle had {most} neighbours (at most {limit} are healthy at "
                f"h/dx = {solver.h / solver.dx:g}) at t = {t:.4f} s: particles are clumping")
    i = solver.walls.first_crossing()
    if i >= 0:
        return (f"fluid particle {i} crossed a wall by t = {t:.4f} s, at x = "
                f"{x[i].round(4).tolist()}")
    return None
