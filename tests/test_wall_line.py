"""Lennard-Jones from the wall lines (``boundary.lj_from = "wall_line"`` or ``"smeared"``,
boundary.py): the smeared force is the boundary particles' force averaged along the wall; the
walls still hold water at rest and in a dam break, and a particle sliding along a wall feels
no bumps, so a standing wave whose antinodes run up and down the tank's walls loses less
energy than with the boundary particles' force."""

import numpy as np
import pytest

from taichi_sph.rundir import load_snapshot

LINE = 'boundary.lj_from="wall_line"'
SMEARED = 'boundary.lj_from="smeared"'
PARTICLES = 'boundary.lj_from="particles"'


def test_smeared_force_is_the_mean_of_the_bumps(taichi_cpu):
    """The smeared force at normal distance d equals the sum of the pair forces of boundary
    particles s = r0 apart along a straight wall, averaged over where along the wall the fluid
    particle sits (2,000 offsets in numpy, f64): the same wall on average, without the bumps.
    Tolerance 1e-4 relative: f32 arithmetic of the kernel (the 8-point quadrature alone is
    good to 1e-7)."""
    ti = taichi_cpu
    from taichi_sph.sph.boundary import smeared_lennard_jones

    D, r0, p1, p2 = 19.6, 0.005, 12, 4
    ds = np.array([0.2, 0.3, 0.4, 0.45, 0.49]) * 2 * r0  # fractions of dx = 2 r0
    n = len(ds)
    out = ti.field(ti.f32, n)
    d_field = ti.field(ti.f32, len(ds))
    d_field.from_numpy(ds.astype(np.float32))

    @ti.kernel
    def smeared():
        for k in range(n):
            out[k] = smeared_lennard_jones(d_field[k], D, r0, r0, p1, p2)

    smeared()

    def pair(r, d):  # normal component of the pair formula, D [(r0/r)^p1 - (r0/r)^p2] d / r^2
        return np.where(r < r0, D * ((r0 / r) ** p1 - (r0 / r) ** p2) * d / r**2, 0.0)

    offsets = np.linspace(0.0, r0, 2000, endpoint=False)
    xs = np.arange(-5, 6)[None, :] * r0 + offsets[:, None]
    for k, d in enumerate(ds.astype(np.float32).astype(np.float64)):
        mean = pair(np.hypot(d, xs), d).sum(axis=1).mean()
        assert out[k] == pytest.approx(mean, rel=1e-4), d


@pytest.mark.parametrize("form", [LINE, SMEARED])
def test_still_water_stays_still(run_small, form):
    """Water at rest stays at rest for 1 s (two sloshing periods): largest speed below 1 % of
    sqrt(g d), as with the boundary particles (test_still_water.py): the force from the wall
    lines is in balance with the hydrostatic ghosts at the bed and the walls."""
    out, summary, cfg = run_small("still_water", "numerics.dx=0.02", "case.t_end=1.0", form)
    snap = load_snapshot(out / summary["snapshots"][-1]["file"])
    u = snap["vel"][snap["kind"] == 0]
    assert summary["status"] == "completed"
    assert np.linalg.norm(u, axis=1).max() < 0.01 * np.sqrt(9.81 * cfg["geometry"]["water_depth"])


def test_dam_break_walls_hold(run_small):
    """The dam break's surge hits the far wall at 2.5 m/s and climbs it: no fluid particle
    crosses the bed or a wall, none is lost, and mass is exact."""
    out, summary, cfg = run_small("dambreak", "numerics.dx=0.01", "case.t_end=0.6",
                                  "case.snapshot_every=0.05", LINE)
    assert summary["status"] == "completed" and summary["fluid_particles_lost"] == 0
    length = cfg["geometry"]["length"]
    for s in summary["snapshots"]:
        x = load_snapshot(out / s["file"])["pos"]
        assert x[:, 0].min() >= 0 and x[:, 0].max() <= length and x[:, 1].min() >= 0


def test_standing_wave_loses_less_against_smooth_walls(run_small):
    """Six periods of the tank's standing wave at its dx = 0.016 m: its amplitude decays at
    less than two thirds of the rate it has with the boundary particles' force (0.24 of it
    measured at h = 2.5 dx: 0.0057 against 0.0235 1/s; over ten periods at h = 2 dx 0.017
    against 0.046 1/s, docs/waves.md), and still at more than a quarter of viscosity's
    2 nu k^2, 2.6 standard errors of the fit above zero (tests/test_standing_wave.py says
    why the SPH rate may fall below 2 nu k^2)."""
    m_line = run_small("standing_wave", "case.t_end=4.8", LINE)[1]["standing_wave"]["measured"]
    m_particles = run_small("standing_wave", "case.t_end=4.8",
                            PARTICLES)[1]["standing_wave"]["measured"]
    assert m_line["gamma"] < 2 / 3 * m_particles["gamma"]
    assert m_line["gamma"] > 0.25 * m_line["gamma_viscous"]
