"""Lennard-Jones from the wall lines (``boundary.lj_from = "wall_line"``, boundary.py): the
walls still hold water at rest and in a dam break, and a particle sliding along a wall feels
no bumps, so a standing wave whose antinodes run up and down the tank's walls loses less
energy than with the boundary particles' force."""

import numpy as np

from taichi_sph.rundir import load_snapshot

LINE = 'boundary.lj_from="wall_line"'


def test_still_water_stays_still(run_small):
    """Water at rest stays at rest for 1 s (two sloshing periods): largest speed below 1 % of
    sqrt(g d), as with the boundary particles (test_still_water.py): the smeared force is in
    balance with the hydrostatic ghosts at the bed and the walls."""
    out, summary, cfg = run_small("still_water", "numerics.dx=0.02", "case.t_end=1.0", LINE)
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
    """Three periods of the tank's standing wave at dx = 0.02 m: its amplitude decays at less
    than two thirds of the rate it has with the boundary particles' force (at dx = 0.016 m over
    ten periods the wall lines measured 0.017 1/s against 0.046 1/s, docs/waves.md), and still
    at no less than viscosity's 2 nu k^2 less 20 %."""
    m_line = run_small("standing_wave", "numerics.dx=0.02", "case.t_end=2.4",
                       LINE)[1]["standing_wave"]["measured"]
    m_particles = run_small("standing_wave", "numerics.dx=0.02",
                            "case.t_end=2.4")[1]["standing_wave"]["measured"]
    assert m_line["gamma"] < 2 / 3 * m_particles["gamma"]
    assert m_line["gamma"] > 0.8 * m_line["gamma_viscous"]
