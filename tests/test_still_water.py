"""Still water in a closed tank must stay at rest and hydrostatic (cases/still_water.toml)."""

import numpy as np

from taichi_sph.analysis.surface import free_surface
from taichi_sph.rundir import load_snapshot

G, RHO0 = 9.81, 1000.0


def _last(run):
    out, summary, cfg = run
    snap = load_snapshot(out / summary["snapshots"][-1]["file"])
    fluid = snap["kind"] == 0
    return summary, cfg, snap["pos"][fluid], snap["vel"][fluid], snap["p"][fluid]


def test_stays_at_rest(run_small, integrator):
    """After 1 s (two sloshing periods of the tank's first mode) the largest speed is below
    1 % of the shallow-water speed sqrt(g d): the hydrostatic start and the hydrostatic ghost
    pressure leave no force out of balance (WCSPH noise at c0 = 10 sqrt(g d) is ~0.1 %), with
    either time integrator."""
    summary, cfg, x, u, p = _last(run_small("still_water", "numerics.dx=0.02", "case.t_end=1.0",
                                            *integrator))
    d = cfg["geometry"]["water_depth"]
    assert summary["status"] == "completed"
    assert np.linalg.norm(u, axis=1).max() < 0.01 * np.sqrt(G * d)


def test_hydrostatic_pressure(run_small):
    """Pressure grows as rho0 g (d - y): a least-squares fit of p against depth has slope
    rho0 g within 3 % and the bed row's mean pressure is within 3 % of rho0 g (d - dx/2).
    3 %: the near-surface rows see a truncated kernel, which the fit averages over."""
    summary, cfg, x, u, p = _last(run_small("still_water", "numerics.dx=0.02", "case.t_end=1.0"))
    d, dx = cfg["geometry"]["water_depth"], cfg["numerics"]["dx"]
    slope = np.polyfit(d - x[:, 1], p, 1)[0]
    assert abs(slope / (RHO0 * G) - 1) < 0.03
    bed = x[:, 1] < dx
    assert abs(p[bed].mean() / (RHO0 * G * (d - dx / 2)) - 1) < 0.03


def test_surface_stays_level(run_small, integrator):
    """The free surface (kernel-weighted fluid fraction = 1/2, gauges.py) stays at the still
    water depth d within dx/4 everywhere along the tank: no initial surface drop, with either
    time integrator."""
    summary, cfg, x, u, p = _last(run_small("still_water", "numerics.dx=0.02", "case.t_end=1.0",
                                            *integrator))
    d, dx = cfg["geometry"]["water_depth"], cfg["numerics"]["dx"]
    xs = np.linspace(0.1, cfg["geometry"]["length"] - 0.1, 9)
    eta = free_surface(x, dx, xs, h=summary["h"]) - d
    assert np.abs(eta).max() < dx / 4


def test_mass_and_volume(run_small):
    """No particle is lost (mass exactly conserved), and the fluid volume sum m/rho changes by
    less than 0.5 %: c0 = 10 sqrt(g d) bounds density changes near 1 %."""
    summary = run_small("still_water", "numerics.dx=0.02", "case.t_end=1.0")[1]
    assert summary["fluid_particles_lost"] == 0 and summary["mass_error"] == 0.0
    assert abs(summary["volume_error"]) < 0.005


def test_snapshot_rows_follow_the_particles(run_small):
    """The solver reorders particles in memory by cell every 20 steps; snapshots still list
    each fluid particle in the row it had at t = 0. In still water no particle moves by more
    than a small fraction of dx in 1 s (speeds stay below 1 % of sqrt(g d), test above), so
    row i of the last snapshot is within dx/4 of row i of the first: a particle mislabelled
    by the reordering would be at least dx away."""
    out, summary, cfg = run_small("still_water", "numerics.dx=0.02", "case.t_end=1.0")
    first = load_snapshot(out / summary["snapshots"][0]["file"])
    last = load_snapshot(out / summary["snapshots"][-1]["file"])
    fluid = first["kind"] == 0
    assert summary["steps"] > 100  # several reorderings happened
    shift = np.linalg.norm(last["pos"][fluid] - first["pos"][fluid], axis=1)
    assert shift.max() < cfg["numerics"]["dx"] / 4
