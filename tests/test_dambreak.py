"""The dam break (cases/dambreak.toml): walls hold, mass is conserved, the front runs at a
physical speed, and two runs give the same bits."""

import numpy as np

from taichi_sph.rundir import load_snapshot

G = 9.81
CASE = ("dambreak", "numerics.dx=0.01", "case.t_end=0.4", "case.snapshot_every=0.05")


def _fronts(out, summary):
    t, front = [], []
    for s in summary["snapshots"]:
        snap = load_snapshot(out / s["file"])
        x = snap["pos"][snap["kind"] == 0]
        t.append(s["t"])
        front.append(x[x[:, 1] < 0.05, 0].max())
    return np.array(t), np.array(front)


def test_walls_hold_and_mass_is_conserved(run_small):
    """No fluid particle crosses a wall or leaves the tank (the run's health check would stop
    it as unstable), mass is exact and the volume changes by under 1 % (weak compressibility)."""
    out, summary, cfg = run_small(*CASE)
    assert summary["status"] == "completed"
    assert summary["fluid_particles_lost"] == 0 and summary["mass_error"] == 0.0
    assert abs(summary["volume_error"]) < 0.01
    length = cfg["geometry"]["length"]
    for s in summary["snapshots"]:
        x = load_snapshot(out / s["file"])["pos"]
        assert x[:, 0].min() >= 0 and x[:, 0].max() <= length and x[:, 1].min() >= 0


def test_front_speed_is_physical(run_small):
    """Once the surge is developed (front between 2a and 4a) its speed lies between 0.5 and 0.85
    of Ritter's ideal dam-break front speed 2 sqrt(g H) (H the column height): Ritter's is the
    frictionless shallow-water upper bound; Martin & Moyce's (1952) measured fronts for this
    2:1 column run at about 0.65-0.7 of it."""
    out, summary, cfg = run_small(*CASE)
    t, front = _fronts(out, summary)
    a, H = cfg["geometry"]["column_width"], cfg["geometry"]["column_height"]
    sel = (front > 2 * a) & (front < 4 * a)
    assert sel.sum() >= 3
    speed = np.polyfit(t[sel], front[sel], 1)[0]
    ritter = 2 * np.sqrt(G * H)
    assert 0.5 * ritter < speed < 0.85 * ritter, speed / ritter


def test_two_runs_give_identical_bits(run_small, taichi_cpu, tmp_path):
    """Same input, same output bits: the neighbour grid's stable counting sort and the
    order-independent reductions make every run on the same thread count identical."""
    from taichi_sph.case.loading import load_case
    from taichi_sph.run.loop import run_case

    cfg = load_case("dambreak", ["numerics.dx=0.01", "case.t_end=0.05", "case.snapshot_every=0.05"])
    a = run_case(cfg, tmp_path / "a", progress=False)
    b = run_case(cfg, tmp_path / "b", progress=False)
    assert a["steps"] == b["steps"]
    for sa, sb in zip(a["snapshots"], b["snapshots"]):
        xa, xb = (load_snapshot(p / s["file"]) for p, s in ((tmp_path / "a", sa),
                                                            (tmp_path / "b", sb)))
        for key in ("pos", "vel", "rho", "p"):
            np.testing.assert_array_equal(xa[key], xb[key])
