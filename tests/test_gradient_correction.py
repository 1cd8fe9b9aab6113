"""Kernel-gradient correction (sph/gradient_correction.py, Bonet & Lok 1999): the corrected
gradient is exact for a linear field on a disordered arrangement, it leaves the free surface
alone, its pressure term conserves momentum, and still water stays still with it on."""

import numpy as np
import pytest

from taichi_sph.analysis.surface import free_surface
from taichi_sph.rundir import load_snapshot

DX = 0.01


def _disordered_lattice(h, jitter, seed=1):
    """Neighbours of a particle at the origin: a square lattice of spacing DX, each node moved
    by up to jitter DX in x and y (the origin itself stays)."""
    n = int(np.ceil(2 * h / DX)) + 1
    s = np.arange(-n, n + 1) * DX
    X, Y = np.meshgrid(s, s)
    pos = np.column_stack([X.ravel(), Y.ravel()])
    pos = pos[np.hypot(*pos.T) > 0]
    return pos + np.random.default_rng(seed).uniform(-jitter, jitter, pos.shape) * DX


def _corrected_gradient(ti, pos, f, h):
    """(L, plain, corrected): the correction matrix of a particle at the origin and the
    difference-form gradient sum_j V_j (f_j - f_0) grad W_0j of f, without and with L."""
    from taichi_sph.sph.gradient_correction import correction_matrix, moment_term
    from taichi_sph.sph.kernel import KERNELS

    W_and_grad_W = KERNELS["wendland"]
    n = len(pos)
    r_f, df = ti.Vector.field(2, ti.f64, n), ti.field(ti.f64, n)
    A, plain = ti.Matrix.field(2, 2, ti.f64, ()), ti.Vector.field(2, ti.f64, ())
    L, corrected = ti.Matrix.field(2, 2, ti.f64, ()), ti.Vector.field(2, ti.f64, ())
    r_f.from_numpy(-pos)  # r_0j = x_0 - x_j
    df.from_numpy(f)
    V = DX**2

    @ti.kernel
    def sums():
        for j in range(n):
            r = r_f[j].norm()
            if r < 2.0 * h:
                _, gW = W_and_grad_W(r_f[j], r, 1.0 / r, h)
                A[None] += moment_term(V, r_f[j], gW)
                plain[None] += V * df[j] * gW

    @ti.kernel
    def correct():
        L[None] = correction_matrix(A[None])
        corrected[None] = L[None] @ plain[None]

    sums()
    correct()
    return L[None].to_numpy(), plain[None].to_numpy(), corrected[None].to_numpy()


def test_exact_for_a_linear_field_on_a_disordered_lattice(taichi_cpu):
    """Lattice nodes moved by up to 0.2 dx (the disorder a long wave run builds up), f = g . x:
    the plain sum misses grad f by several per cent, the corrected one gives it to 1e-9 (f64
    round-off: L = A^-1 makes it exact for any linear field, docs/references.md 4.13)."""
    h = 2.0 * DX
    pos = _disordered_lattice(h, 0.2)
    g = np.array([0.7, -2.3])
    L, plain, corrected = _corrected_gradient(taichi_cpu, pos, pos @ g, h)
    assert np.linalg.norm(plain - g) / np.linalg.norm(g) > 0.01
    assert corrected == pytest.approx(g, rel=1e-9, abs=1e-9)


def test_identity_at_a_free_surface(taichi_cpu):
    """A particle on a flat free surface (neighbours only below it, det A about 1/4): the
    correction is off (L = I), so the surface layer is left to the plain kernel."""
    h = 2.0 * DX
    pos = _disordered_lattice(h, 0.0)
    below = pos[pos[:, 1] <= 0]
    L, _, _ = _corrected_gradient(taichi_cpu, below, np.zeros(len(below)), h)
    np.testing.assert_allclose(L, np.eye(2), atol=1e-12)


def test_pressure_term_conserves_momentum(taichi_cpu):
    """The crossed pressure term (P_i L_j + P_j L_i) grad W_ij + P_sym (L_i + L_j)/2 grad W_ij
    is antisymmetric in i and j for any L_i, L_j (grad W_ji = - grad W_ij), so the force on i
    from j and on j from i cancel to round-off."""
    ti = taichi_cpu
    from taichi_sph.sph.gradient_correction import corrected_pressure_term

    rng = np.random.default_rng(3)
    Ls = ti.Matrix.field(2, 2, ti.f64, 2)
    Ls.from_numpy(np.eye(2) + 0.3 * rng.standard_normal((2, 2, 2)))
    out = ti.Vector.field(2, ti.f64, 2)
    gW = rng.standard_normal(2)

    @ti.kernel
    def both(P_i: ti.f64, P_j: ti.f64, P_sym: ti.f64, gx: ti.f64, gy: ti.f64):
        g = ti.Vector([gx, gy])
        out[0] = corrected_pressure_term(P_i, P_j, P_sym, Ls[0], Ls[1], g)
        out[1] = corrected_pressure_term(P_j, P_i, P_sym, Ls[1], Ls[0], -g)

    both(2.1e-3, 0.7e-3, 0.4e-3, *gW)
    f = out.to_numpy()
    assert np.abs(f[0] + f[1]).max() < 1e-15
    assert np.abs(f[0]).max() > 1e-4  # and is not zero


def test_still_water_stays_still_with_the_correction(run_small):
    """Still water (cases/still_water.toml) with numerics.gradient_correction = "kgc" for 1 s:
    largest speed below 1 % of sqrt(g d) and the surface level within dx/4, the same limits
    as without the correction (tests/test_still_water.py): the correction adds no force out of
    balance at the bed, the walls or the surface."""
    out, summary, cfg = run_small("still_water", "numerics.dx=0.02", "case.t_end=1.0",
                                  'numerics.gradient_correction="kgc"')
    snap = load_snapshot(out / summary["snapshots"][-1]["file"])
    fluid = snap["kind"] == 0
    x, u = snap["pos"][fluid], snap["vel"][fluid]
    d, dx = cfg["geometry"]["water_depth"], cfg["numerics"]["dx"]
    assert summary["status"] == "completed"
    assert np.linalg.norm(u, axis=1).max() < 0.01 * np.sqrt(9.81 * d)
    xs = np.linspace(0.1, cfg["geometry"]["length"] - 0.1, 9)
    eta = free_surface(x, dx, xs, h=summary["h"]) - d
    assert np.abs(eta).max() < dx / 4
