"""Particle state in Taichi fields (structure of arrays).

Index ranges in every field::

    [0, n_fluid)                          fluid particles
    [n_fluid, n_fluid + n_boundary)       boundary particles (walls, paddle): Lennard-Jones only
    [n_real, n_real + n_groups * n_fluid) ghost slots: slot (i, g) holds the mirror image of
                                          fluid particle i across wall group g, when active
"""

import numpy as np
import taichi as ti

from .kinds import Kind


@ti.data_oriented
class Particles:
    def __init__(self, n_fluid: int, n_boundary: int, n_groups: int, real):
        self.n_fluid, self.n_boundary, self.n_groups = n_fluid, n_boundary, n_groups
        self.n_real = n_fluid + n_boundary
        self.n = self.n_real + n_groups * n_fluid
        self.np_real = np.float32 if real == ti.f32 else np.float64
        vec = ti.types.vector(2, real)
        n, nf = self.n, n_fluid
        self.x = ti.field(vec, n)        # position [m]
        self.u = ti.field(vec, n)        # velocity [m/s]
        self.rho = ti.field(real, n)     # density [kg/m^3]
        self.p = ti.field(real, n)       # pressure [Pa]
        self.P = ti.field(real, n)       # p / rho^2, the pressure term of eq. 7
        self.m = ti.field(real, n)       # mass [kg per metre of span]
        self.kind = ti.field(ti.i32, n)  # a Kind
        self.x_rest = ti.field(vec, max(n_boundary, 1))  # boundary particles at t = 0
        self.drho = ti.field(real, nf)   # d rho / dt (eq. 6)
        self.a = ti.field(vec, nf)       # d u / dt (eq. 7)
        self.u_xsph = ti.field(vec, nf)  # XSPH velocity correction

    def load(self, x_fluid, rho_fluid, m_fluid, x_boundary, kind_boundary, u_fluid=None):
        """Fill the fields from numpy arrays (ghost slots start inactive)."""
        nf, nb, n = self.n_fluid, self.n_boundary, self.n
        x = np.zeros((n, 2))
        x[:nf], x[nf:nf + nb] = x_fluid, x_boundary
        u = np.zeros((n, 2))
        if u_fluid is not None:
            u[:nf] = u_fluid
        rho = np.zeros(n)
        rho[:nf] = rho_fluid
        rho[nf:] = rho_fluid.mean()
        m = np.zeros(n)
        m[:nf] = m_fluid
        kind = np.full(n, Kind.INACTIVE, np.int32)
        kind[:nf], kind[nf:nf + nb] = Kind.FLUID, kind_boundary
        real = self.np_real
        self.x.from_numpy(x.astype(real))
        self.u.from_numpy(u.astype(real))
        self.rho.from_numpy(rho.astype(real))
        self.m.from_numpy(m.astype(real))
        self.kind.from_numpy(kind)
        if nb:
            self.x_rest.from_numpy(np.asarray(x_boundary, real))

    def state(self) -> dict:
        """Fluid and boundary particles as numpy arrays (ghosts left out)."""
        n = self.n_real
        return {"pos": self.x.to_numpy()[:n], "vel": self.u.to_numpy()[:n],
                "rho": self.rho.to_numpy()[:n], "p": self.p.to_numpy()[:n],
                "kind": self.kind.to_numpy()[:n]}
