#!/usr/bin/env python
"""Does Taichi's CPU backend evaluate SPH pairs in vector registers? A standalone test.

    python benchmarks/pair_lanes.py [--threads 1] [--repeats 7]

The wave scheme's pair terms (Wendland C2 at h = 2.5 dx, continuity with density diffusion,
XSPH, pressure and laminar viscosity, the time step's mu; the solver's own functions) on a
jittered lattice of 12,000 particles sorted into cells h wide, summed three ways for every
particle:

- ``gather``: one particle at a time over the five column ranges of cells around it, a branch
  on r < 2h (the scalar code LLVM makes of the solver's gather pass);
- ``blocks``: eight neighbouring particles of the cell order at a time over the union of their
  ranges (a block that reaches into the next column searches the first one's: a timing test,
  not the solver's sums), the pair evaluated for each of the eight in a loop unrolled at
  compile time and the sums kept in local vectors, so that LLVM's SLP vectoriser can put the
  eight pairs in one AVX2 register; pairs beyond 2h are evaluated at r = 1 m with W and grad
  W selected to 0. Twice, with the sums of 2-vectors stored particle by particle (x, y, x, y,
  ...) and component by component (``ti.Layout.SOA``): the vectoriser takes the eight copies
  only in the second (it starts from stores to neighbouring addresses).

It prints the candidates a particle has and, per way, the time per call (median and minimum
of the repeats) and one particle's d rho/dt, the same in all three. docs/performance.md
"Eight pairs at a time" has what it gave and why the solver does not use it. The solver's own
pass is timed by ``benchmarks/case_step.py``.
"""

import argparse
import statistics
import time

import numpy as np
import taichi as ti

from taichi_sph.sph.density_diffusion import density_diffusion
from taichi_sph.sph.kernel import wendland_W_and_grad_W
from taichi_sph.sph.viscosity import PHI2_OVER_H2, laminar_viscosity
from taichi_sph.sph.xsph import xsph

DX = 0.01
H = 2.5 * DX
NX, NY = 200, 60
LANES = 8
NU, DELTA, C0, G, RHO0 = 1e-4, 0.1, 20.0, 9.81, 1000.0


def lattice():
    """A jittered lattice in cell order: positions, cell coordinates, cell starts, the number
    of rows and of columns of cells, and the random generator that made it."""
    rng = np.random.default_rng(0)
    gx, gy = np.meshgrid(np.arange(NX), np.arange(NY), indexing="ij")
    pos = (np.stack([gx.ravel() + 0.5, gy.ravel() + 0.5], 1) * DX
           + rng.normal(0.0, 0.05 * DX, (NX * NY, 2)))
    cxy = np.floor((pos - pos.min(0) + 2 * H) / H).astype(np.int32)
    ny = int(cxy[:, 1].max()) + 3
    cid = cxy[:, 0] * ny + cxy[:, 1]
    order = np.argsort(cid, kind="stable")
    n_cols = int(cxy[:, 0].max()) + 3
    start = np.searchsorted(cid[order], np.arange(n_cols * ny + 1)).astype(np.int32)
    return pos[order], cxy[order], start, ny, n_cols, rng


def particles(pos, cxy, start, rng):
    """Fields of the lattice's particles (after ``ti.init``): x, u (random, 0.1 m/s), rho
    (rho0 + 1 kg/m^3 noise), P / rho^2 (hydrostatic), m, V, the cell coordinates cx, cy and
    the cell starts."""
    n = len(pos)
    x = ti.Vector.field(2, ti.f32, n)
    u = ti.Vector.field(2, ti.f32, n)
    rho, P, m, V = (ti.field(ti.f32, n) for _ in range(4))
    cx, cy, st = ti.field(ti.i32, n), ti.field(ti.i32, n), ti.field(ti.i32, len(start))
    r_np = RHO0 + rng.normal(0.0, 1.0, n)
    x.from_numpy(pos.astype(np.float32))
    u.from_numpy(rng.normal(0.0, 0.1, (n, 2)).astype(np.float32))
    rho.from_numpy(r_np.astype(np.float32))
    P.from_numpy((RHO0 * G * (0.6 - pos[:, 1]) / r_np**2).astype(np.float32))
    m.from_numpy(np.full(n, RHO0 * DX * DX, np.float32))
    V.from_numpy((RHO0 * DX * DX / r_np).astype(np.float32))
    cx.from_numpy(cxy[:, 0].copy())
    cy.from_numpy(cxy[:, 1].copy())
    st.from_numpy(start)
    return x, u, rho, P, m, V, cx, cy, st


@ti.func
def pair_kernel(r, r2, inside, rho_i, rho_j):
    """The pair's W, grad W, 1 / (r^2 + phi^2) and 1 / rhobar; W and grad W selected to 0
    unless inside (a pair outside is evaluated at r = 1 m to stay finite)."""
    r2s = ti.select(inside, r2, 1.0)
    inv_r = ti.rsqrt(r2s)
    w, gW = wendland_W_and_grad_W(r, r2s * inv_r, inv_r, H)
    w, gW = ti.select(inside, w, 0.0), ti.select(inside, gW, ti.Vector([0.0, 0.0]))
    return w, gW, 1.0 / (r2s + PHI2_OVER_H2 * H * H), 2.0 / (rho_i + rho_j)


@ti.func
def pair(r, r2, inside, u_ij, rho_i, rho_j, P_i, P_j, m_j, V_j):
    """The pair's shares through the solver's own term functions: d rho/dt (eq. 6 and
    delta-SPH), XSPH, du/dt (eq. 7 and the laminar viscosity) and mu; zeros unless inside."""
    w, gW, inv_r2_phi2, inv_rhobar = pair_kernel(r, r2, inside, rho_i, rho_j)
    drho = m_j * u_ij.dot(gW) + density_diffusion(rho_i, rho_j, V_j, r, gW, inv_r2_phi2, DELTA,
                                                  H, C0, RHO0, G)
    a = -m_j * (P_i + P_j) * gW + laminar_viscosity(u_ij, r.dot(gW), m_j, inv_rhobar,
                                                    inv_r2_phi2, NU)
    mu = ti.select(inside, ti.abs(u_ij.dot(r)) * inv_r2_phi2, 0.0)
    return drho, xsph(u_ij, m_j, inv_rhobar, w), a, mu


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--repeats", type=int, default=7)
    args = p.parse_args()
    ti.init(arch=ti.cpu, cpu_max_num_threads=args.threads, offline_cache=False)
    pos, cxy, start, ny, _, rng = lattice()
    n = len(pos)
    x, u, rho, P, m, V, cx, cy, st = particles(pos, cxy, start, rng)
    drho, mu = ti.field(ti.f32, n), ti.field(ti.f32, n)
    xsph, a = ti.Vector.field(2, ti.f32, n), ti.Vector.field(2, ti.f32, n)  # x, y, x, y, ...
    xsph_soa = ti.Vector.field(2, ti.f32, n, layout=ti.Layout.SOA)  # all x, then all y
    a_soa = ti.Vector.field(2, ti.f32, n, layout=ti.Layout.SOA)

    @ti.kernel
    def gather():
        for i in range(n):
            d, s_x, acc, mu_i = 0.0, ti.Vector([0.0, 0.0]), ti.Vector([0.0, -G]), 0.0
            for c in ti.static(range(-2, 3)):
                col = (cx[i] + c) * ny + cy[i]
                for j in range(st[col - 2], st[col + 3]):
                    r = x[i] - x[j]
                    r2 = r.norm_sqr()
                    if 0.0 < r2 < 4.0 * H * H:
                        dd, xs, aa, mm = pair(r, r2, True, u[i] - u[j], rho[i], rho[j], P[i],
                                              P[j], m[j], V[j])
                        d, s_x, acc, mu_i = d + dd, s_x + xs, acc + aa, ti.max(mu_i, mm)
            drho[i], xsph[i], a[i], mu[i] = d, s_x, acc, mu_i

    @ti.kernel
    def blocks(xsph_out: ti.template(), a_out: ti.template()):
        for b in range(n // LANES):
            i0 = b * LANES
            xi = [x[i0 + lane] for lane in ti.static(range(LANES))]
            ui = [u[i0 + lane] for lane in ti.static(range(LANES))]
            rho_i = ti.Vector([rho[i0 + lane] for lane in ti.static(range(LANES))])
            P_i = ti.Vector([P[i0 + lane] for lane in ti.static(range(LANES))])
            d, mu_i = ti.Vector([0.0] * LANES), ti.Vector([0.0] * LANES)
            s_x = [ti.Vector([0.0, 0.0]) for _ in ti.static(range(LANES))]
            acc = [ti.Vector([0.0, -G]) for _ in ti.static(range(LANES))]
            cy0, cy1 = cy[i0], ti.max(cy[i0 + LANES - 1], cy[i0])
            for c in ti.static(range(-2, 3)):
                col = (cx[i0] + c) * ny
                for j in range(st[col + cy0 - 2], st[col + cy1 + 3]):
                    x_j, u_j, rho_j, P_j, m_j, V_j = x[j], u[j], rho[j], P[j], m[j], V[j]
                    for lane in ti.static(range(LANES)):
                        r = xi[lane] - x_j
                        r2 = r.norm_sqr()
                        dd, xs, aa, mm = pair(r, r2, (r2 > 0.0) & (r2 < 4.0 * H * H),
                                              ui[lane] - u_j, rho_i[lane], rho_j, P_i[lane],
                                              P_j, m_j, V_j)
                        d[lane] += dd
                        s_x[lane] += xs
                        acc[lane] += aa
                        mu_i[lane] = ti.max(mu_i[lane], mm)
            for lane in ti.static(range(LANES)):
                i = i0 + lane
                drho[i], xsph_out[i], a_out[i], mu[i] = d[lane], s_x[lane], acc[lane], mu_i[lane]

    cols = (cxy[:, :1] + np.arange(-2, 3)) * ny + cxy[:, 1:]  # the five columns' centre cells
    candidates = (start[cols + 3] - start[cols - 2]).sum()
    print(f"{n} particles, {candidates / n:.0f} candidates a particle (gather), "
          f"{args.threads} thread(s)")
    for name, kernel in (("gather", gather),
                         ("blocks, sums stored x, y, x, y", lambda: blocks(xsph, a)),
                         ("blocks, sums stored x..., y...", lambda: blocks(xsph_soa, a_soa))):
        kernel()
        ti.sync()
        times = []
        for _ in range(args.repeats):
            tic = time.perf_counter()
            for _ in range(20):
                kernel()
            ti.sync()
            times.append((time.perf_counter() - tic) / 20)
        print(f"{name:31s} median {statistics.median(times) * 1e3:6.2f} ms  "
              f"min {min(times) * 1e3:6.2f} ms  drho[1000] {drho[1000]:.4f}")


if __name__ == "__main__":
    main()
