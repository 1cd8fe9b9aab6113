#!/usr/bin/env python
"""Eight particles against one neighbour at a time, each pair evaluated once: a standalone test.

    python benchmarks/symmetric_lanes.py [--threads 1] [--repeats 7] [--c]

The question left by ``pair_lanes.py`` (docs/performance.md "Eight pairs at a time"): its
blocks put eight pairs in one AVX2 register but evaluate every pair from both sides, about
five times over in the solver; can a block of a *symmetric* pass, which evaluates each pair
once and gives the neighbour its share too, keep the lanes? The same jittered lattice
(pair_lanes.py's ``lattice``, ``particles`` and ``pair_kernel``) and the same pair terms
(Wendland C2 at h = 2.5 dx, continuity with density diffusion, XSPH, pressure and laminar
viscosity, the time step's mu; the solver's own term functions at unit partner mass, as
symmetric_pass.py ``_fluid_pair`` uses them), summed three (or four) ways:

- ``symmetric``: one particle at a time, its pairs with the particles after it in its column
  of cells (up to C = 2 cells above) and in the two columns of cells to its right (2 cells
  below to 2 above); both partners' sums updated per pair (the solver's symmetric pass);
- ``symmetric blocks``: eight neighbouring particles of one column at a time over the union of
  their candidates, the pair evaluated for each of the eight in a loop unrolled at compile time;
  the block's own sums kept in local vectors and stored, all eight lanes unconditionally (so
  the stores stay one vector store), to a scratch slot per (block, lane) that ``lanes_out``
  then adds to the particles; the neighbour's share summed over the eight lanes and added
  once per candidate. A lane whose candidate is not its pair (beyond 2h, not after it in the
  column, or a lane past the column's end) is evaluated at r = 1 m with W and grad W selected
  to 0, so the eight copies are the same instructions;
- ``gather`` (as in pair_lanes.py), for the sums to check against;
- with ``--c``, ``symmetric, C``: the symmetric way in C (symmetric_pass.c, compiled with
  gcc -O3 -march=native -ffast-math and OpenMP on ``--threads``), on numpy copies of the same
  state: what the pass costs outside Taichi.

Columns of cells run in two parities of strips two columns wide, each parity's strips cut
into one run a thread, as in the solver, so the symmetric ways are race-free on any thread
count. Every sum into a field is written ``f[i] = f[i] + ...``: inside a parallel loop
Taichi compiles a field's ``+=`` to an atomic add (a compare-and-swap loop for floats) unless
the index is the loop's own, which made the scalar symmetric way three times slower.
It prints the time per call (median and minimum of the repeats, each the mean of 20 calls;
the ways take turns, repeat by repeat) and the largest difference of each way's d rho/dt and
du/dt from the gather's, relative to their largest magnitude. docs/performance.md has the
numbers it gave.
"""

import argparse
import ctypes
import os
import shutil
import statistics
import subprocess
import tempfile
import time
from pathlib import Path

import numpy as np
import taichi as ti
from pair_lanes import C0, DELTA, LANES, NU, RHO0, G, H, lattice, pair_kernel, particles

from taichi_sph.sph.density_diffusion import density_diffusion
from taichi_sph.sph.viscosity import laminar_viscosity
from taichi_sph.sph.xsph import xsph

C = 2  # cells of h across the support's radius 2h


@ti.func
def factors(r, r2, inside, u_ij, rho_i, rho_j, P_i, P_j):
    """The pair's terms per unit partner mass (volume for the diffusion), i's side; j's is the
    same with the partner's mass and the opposite sign (symmetric_pass.py ``_fluid_pair``):
    d rho/dt (eq. 6), delta-SPH, XSPH, du/dt (eq. 7 and the laminar viscosity) and mu; zeros
    unless inside."""
    w, gW, inv_r2_phi2, inv_rhobar = pair_kernel(r, r2, inside, rho_i, rho_j)
    drho = u_ij.dot(gW)
    diff = density_diffusion(rho_i, rho_j, 1.0, r, gW, inv_r2_phi2, DELTA, H, C0, RHO0, G)
    a = -(P_i + P_j) * gW + laminar_viscosity(u_ij, r.dot(gW), 1.0, inv_rhobar, inv_r2_phi2,
                                              NU)
    mu = ti.select(inside, ti.abs(u_ij.dot(r)) * inv_r2_phi2, 0.0)
    return drho, diff, xsph(u_ij, 1.0, inv_rhobar, w), a, mu


def c_way(threads, x, u, rho, P, m, V, cy, start, ny, n_cols):
    """symmetric_pass.c compiled with gcc -O3 -march=native -ffast-math (which, unlike
    Taichi's fast math, lets the compiler fuse multiply-adds: docs/taichi.md) and OpenMP on
    ``threads``: the run and the result functions of its way, on numpy arrays."""
    build = Path(tempfile.mkdtemp())
    consts = dict(H=H, C=C, NU=NU, DELTA=DELTA, C0=C0, G=G, RHO0=RHO0)
    subprocess.run(["gcc", "-O3", "-march=native", "-ffast-math", "-fopenmp", "-shared",
                    "-fPIC", *(f"-D{k}={v!r}f" if k != "C" else f"-DC={v}"
                               for k, v in consts.items()),
                    str(Path(__file__).with_name("symmetric_pass.c")), "-o",
                    str(build / "symmetric_pass.so")], check=True)
    os.environ["OMP_NUM_THREADS"] = str(threads)
    lib = ctypes.CDLL(str(build / "symmetric_pass.so"))
    shutil.rmtree(build)  # loaded: the file is no longer needed
    n = len(rho)
    ins = [np.ascontiguousarray(v) for v in (cy, start, x, u, rho, P, m, V)]
    outs = [np.zeros(n, np.float32), np.zeros((n, 2), np.float32),
            np.zeros((n, 2), np.float32), np.zeros(n, np.float32)]
    args = [ctypes.c_int(n), ctypes.c_int(ny), ctypes.c_int(n_cols)] + [
        v.ctypes.data_as(ctypes.c_void_p) for v in ins + outs]

    def run():
        lib.symmetric(*args)

    return run, lambda: np.concatenate([outs[0][:, None], outs[2]], 1)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--threads", type=int, default=1)
    p.add_argument("--repeats", type=int, default=7)
    p.add_argument("--c", action="store_true",
                   help="also the symmetric way in C (symmetric_pass.c; needs gcc)")
    args = p.parse_args()
    ti.init(arch=ti.cpu, cpu_max_num_threads=args.threads, offline_cache=False)
    pos, cxy, start, ny, n_cols, rng = lattice()
    n = len(pos)
    x, u, rho, P, m, V, cx, cy, st = particles(pos, cxy, start, rng)
    drho, mu = ti.field(ti.f32, n), ti.field(ti.f32, n)
    s_xsph = ti.Vector.field(2, ti.f32, n, layout=ti.Layout.SOA)
    a = ti.Vector.field(2, ti.f32, n, layout=ti.Layout.SOA)
    n_strips = (n_cols + 1) // 2
    counts = np.diff(start[::ny])
    blocks = (counts + LANES - 1) // LANES
    n_slots = int(blocks.sum()) * LANES
    slots = np.full(n_slots, -1, np.int32)
    k = 0
    for c0, count, nb in zip(start[::ny], counts, blocks):
        slots[k:k + count] = np.arange(c0, c0 + count)
        k += nb * LANES
    first_block = ti.field(ti.i32, len(blocks))
    first_block.from_numpy(np.concatenate([[0], np.cumsum(blocks)[:-1]]).astype(np.int32))
    slot_of = ti.field(ti.i32, n_slots)
    slot_of.from_numpy(slots)
    lane_d, lane_mu = ti.field(ti.f32, n_slots), ti.field(ti.f32, n_slots)
    lane_xs = ti.Vector.field(2, ti.f32, n_slots, layout=ti.Layout.SOA)
    lane_a = ti.Vector.field(2, ti.f32, n_slots, layout=ti.Layout.SOA)

    @ti.kernel
    def gather():
        for i in range(n):
            d, s_x, acc, mu_i = 0.0, ti.Vector([0.0, 0.0]), ti.Vector([0.0, -G]), 0.0
            for c in ti.static(range(-C, C + 1)):
                col = (cx[i] + c) * ny + cy[i]
                for j in range(st[col - C], st[col + C + 1]):
                    r = x[i] - x[j]
                    r2 = r.norm_sqr()
                    if 0.0 < r2 < 4.0 * H * H:
                        f_d, f_diff, f_xs, f_a, f_mu = factors(r, r2, True, u[i] - u[j], rho[i],
                                                               rho[j], P[i], P[j])
                        d += m[j] * f_d + V[j] * f_diff
                        s_x += m[j] * f_xs
                        acc += m[j] * f_a
                        mu_i = ti.max(mu_i, f_mu)
            drho[i], s_xsph[i], a[i], mu[i] = d, s_x, acc, mu_i

    @ti.kernel
    def clear():
        for i in range(n):
            drho[i], s_xsph[i], a[i], mu[i] = 0.0, ti.Vector([0.0, 0.0]), ti.Vector([0.0, -G]), 0.0

    @ti.func
    def both(i, j):
        r = x[i] - x[j]
        r2 = r.norm_sqr()
        if 0.0 < r2 < 4.0 * H * H:
            f_d, f_diff, f_xs, f_a, f_mu = factors(r, r2, True, u[i] - u[j], rho[i], rho[j],
                                                   P[i], P[j])
            drho[i] = drho[i] + m[j] * f_d + V[j] * f_diff
            drho[j] = drho[j] + m[i] * f_d - V[i] * f_diff
            s_xsph[i] = s_xsph[i] + m[j] * f_xs
            s_xsph[j] = s_xsph[j] - m[i] * f_xs
            a[i] = a[i] + m[j] * f_a
            a[j] = a[j] - m[i] * f_a
            mu[i] = ti.max(mu[i], f_mu)
            mu[j] = ti.max(mu[j], f_mu)

    T = args.threads

    @ti.func
    def strips(parity, column: ti.template()):
        """column(col) for every column of the strips of one parity, the strips cut into T
        runs, one a thread (Taichi's CPU backend gives a thread at least 512 iterations of a
        loop: symmetric_pass.py ``_strips``)."""
        m = (n_strips + 1 - parity) // 2
        run = (m + T - 1) // T
        B = ti.max(run, 512)
        for p in range(B * T):
            q = p // B * run + p % B
            if p % B < run and q < m:
                for col in range(2 * (2 * q + parity), ti.min(2 * (2 * q + parity) + 2, n_cols)):
                    column(col)

    @ti.func
    def symmetric_column(col):
        for i in range(st[col * ny], st[(col + 1) * ny]):
            for j in range(i + 1, st[col * ny + cy[i] + C + 1]):
                both(i, j)
            for c in range(1, C + 1):
                if col + c < n_cols:
                    col_c = (col + c) * ny + cy[i]
                    for j in range(st[col_c - C], st[col_c + C + 1]):
                        both(i, j)

    @ti.func
    def blocks_column(col):
        c0, c1 = st[col * ny], st[(col + 1) * ny]
        for blk in range((c1 - c0 + LANES - 1) // LANES):
            i0 = c0 + blk * LANES
            last = ti.min(i0 + LANES, c1) - 1
            ii = [ti.min(i0 + lane, last) for lane in ti.static(range(LANES))]
            x_i = [x[ii[lane]] for lane in ti.static(range(LANES))]
            u_i = [u[ii[lane]] for lane in ti.static(range(LANES))]
            rho_i = ti.Vector([rho[ii[lane]] for lane in ti.static(range(LANES))])
            P_i = ti.Vector([P[ii[lane]] for lane in ti.static(range(LANES))])
            m_i = ti.Vector([m[ii[lane]] for lane in ti.static(range(LANES))])
            V_i = ti.Vector([V[ii[lane]] for lane in ti.static(range(LANES))])
            d, mu_i = ti.Vector([0.0] * LANES), ti.Vector([0.0] * LANES)
            s_x = [ti.Vector([0.0, 0.0]) for _ in ti.static(range(LANES))]
            acc = [ti.Vector([0.0, 0.0]) for _ in ti.static(range(LANES))]
            for c in range(C + 1):
                j0, j1 = i0 + 1, st[col * ny + cy[last] + C + 1]  # c = 0: after i
                if c > 0:
                    j0, j1 = 0, 0
                    if col + c < n_cols:
                        j0 = st[(col + c) * ny + cy[i0] - C]
                        j1 = st[(col + c) * ny + cy[last] + C + 1]
                for j in range(j0, j1):
                    x_j, u_j, rho_j, P_j, m_j, V_j = x[j], u[j], rho[j], P[j], m[j], V[j]
                    d_j, xs_j, a_j, mu_j = 0.0, ti.Vector([0.0, 0.0]), ti.Vector(
                        [0.0, 0.0]), 0.0
                    for lane in ti.static(range(LANES)):
                        r = x_i[lane] - x_j
                        r2 = r.norm_sqr()
                        ok = (r2 > 0.0) & (r2 < 4.0 * H * H) & (i0 + lane <= last) & (
                            (c > 0) | (j > i0 + lane))
                        f_d, f_diff, f_xs, f_a, f_mu = factors(
                            r, r2, ok, u_i[lane] - u_j, rho_i[lane], rho_j, P_i[lane], P_j)
                        d[lane] += m_j * f_d + V_j * f_diff
                        s_x[lane] += m_j * f_xs
                        acc[lane] += m_j * f_a
                        mu_i[lane] = ti.max(mu_i[lane], f_mu)
                        d_j += m_i[lane] * f_d - V_i[lane] * f_diff
                        xs_j -= m_i[lane] * f_xs
                        a_j -= m_i[lane] * f_a
                        mu_j = ti.max(mu_j, f_mu)
                    drho[j] = drho[j] + d_j
                    s_xsph[j] = s_xsph[j] + xs_j
                    a[j] = a[j] + a_j
                    mu[j] = ti.max(mu[j], mu_j)
            k0 = (first_block[col] + blk) * LANES
            for lane in ti.static(range(LANES)):  # every lane, so the stores stay a vector
                lane_d[k0 + lane] = d[lane]
                lane_xs[k0 + lane] = s_x[lane]
                lane_a[k0 + lane] = acc[lane]
                lane_mu[k0 + lane] = mu_i[lane]

    @ti.kernel
    def symmetric(parity: ti.i32):
        strips(parity, symmetric_column)

    @ti.kernel
    def symmetric_blocks(parity: ti.i32):
        strips(parity, blocks_column)

    @ti.kernel
    def lanes_out():
        for k in range(n_slots):
            i = slot_of[k]
            if i >= 0:
                drho[i] = drho[i] + lane_d[k]
                s_xsph[i] = s_xsph[i] + lane_xs[k]
                a[i] = a[i] + lane_a[k]
                mu[i] = ti.max(mu[i], lane_mu[k])

    def two_parities(kernel):
        def run():
            clear()
            kernel(0)
            kernel(1)
        return run

    blocks_parities = two_parities(symmetric_blocks)

    def blocks_run():
        blocks_parities()
        lanes_out()

    def fields():
        return np.concatenate([drho.to_numpy()[:, None], a.to_numpy()], 1)

    ways = [("gather", gather, fields), ("symmetric", two_parities(symmetric), fields),
            ("symmetric blocks", blocks_run, fields)]
    if args.c:
        ways.append(("symmetric, C",) + c_way(args.threads, x.to_numpy(), u.to_numpy(),
                                               rho.to_numpy(), P.to_numpy(), m.to_numpy(),
                                               V.to_numpy(), cy.to_numpy(), start, ny, n_cols))
    print(f"{n} particles, {args.threads} thread(s)")
    results, times = [], [[] for _ in ways]
    for _, run, result in ways:
        run()
        ti.sync()
        results.append(result())
    ref = results[0]
    for _ in range(args.repeats):  # the ways in turn, so that a change of the machine's
        for k, (_, run, _) in enumerate(ways):  # speed falls on all of them alike
            tic = time.perf_counter()
            for _ in range(20):
                run()
            ti.sync()
            times[k].append((time.perf_counter() - tic) / 20)
    for (name, _, _), got, t in zip(ways, results, times):
        err = np.abs(got - ref).max(0) / np.abs(ref).max(0)
        print(f"{name:17s} median {statistics.median(t) * 1e3:6.2f} ms  "
              f"min {min(t) * 1e3:6.2f} ms  difference from gather: d rho/dt {err[0]:.1e}, "
              f"du/dt {err[1]:.1e} {err[2]:.1e}")


if __name__ == "__main__":
    main()
