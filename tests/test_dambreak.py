"""The dam break (cases/dambreak.toml): walls hold, mass is conserved, the front runs at a
physical speed and follows Martin & Moyce's (1952) measured surge front, and two runs give the
same bits."""

from pathlib import Path

import numpy as np

from taichi_sph.rundir import load_snapshot

G = 9.81
CASE = ("dambreak", "numerics.dx=0.01", "case.t_end=0.4", "case.snapshot_every=0.05")
SYMPLECTIC = 'numerics.integrator="symplectic_euler"'  # the case's own, named as the fixture does
MARTIN_MOYCE = Path(__file__).parent / "data" / "martin_moyce_1952.csv"
# Martin & Moyce shifted each run's clock so that its front passes Z = 1.44 at T = 1.19
# (Table 2: "T normalized at this value of Z"); the comparison does the same to ours.
MM_Z_NORM, MM_T_NORM = 1.44, 1.19


def _fronts(out, summary):
    t, front = [], []
    for s in summary["snapshots"]:
        snap = load_snapshot(out / s["file"])
        x = snap["pos"][snap["kind"] == 0]
        t.append(s["t"])
        front.append(x[x[:, 1] < 0.05, 0].max())
    return np.array(t), np.array(front)


def test_walls_hold_and_mass_is_conserved(run_small, integrator):
    """No fluid particle crosses a wall or leaves the tank (the run's health check would stop
    it as unstable), mass is exact and the volume changes by under 1 % (weak compressibility),
    with either time integrator."""
    out, summary, cfg = run_small(*CASE, *integrator)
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
    out, summary, cfg = run_small(*CASE, SYMPLECTIC)  # the run the integrator tests share
    t, front = _fronts(out, summary)
    a, H = cfg["geometry"]["column_width"], cfg["geometry"]["column_height"]
    sel = (front > 2 * a) & (front < 4 * a)
    assert sel.sum() >= 3
    speed = np.polyfit(t[sel], front[sel], 1)[0]
    ritter = 2 * np.sqrt(G * H)
    assert 0.5 * ritter < speed < 0.85 * ritter, speed / ritter


def _martin_moyce():
    """{series: (T, Z)} from tests/data/martin_moyce_1952.csv (its header says what they are)."""
    rows = [line.split(",") for line in MARTIN_MOYCE.read_text().splitlines()
            if line.strip() and not line.startswith("#")]
    assert rows[0] == ["series", "T", "Z"]
    data = {}
    for series, T, Z in rows[1:]:
        data.setdefault(series, []).append((float(T), float(Z)))
    return {k: tuple(np.array(v).T) for k, v in data.items()}


def test_front_follows_martin_moyce_1952(run_small, integrator):
    """The surge front, as Z = x/a against T = t sqrt(2 g/a) (a the column width, n^2 = 2 as in
    the experiment), follows Martin & Moyce's (1952) measured front for a = 2.25 in within 5 %
    in Z from T = 0.84 to 3.33, once our clock is normalised the way theirs was.

    Their release instant was not recorded, so every run's clock was shifted to pass Z = 1.44 at
    T = 1.19; we shift ours the same way. Our release is instantaneous, theirs was not, so our
    unshifted front leads: we require the shift to lie in (0, 0.25). Measured at dx = 0.01: shift
    0.125 (12.6 ms here), unshifted lead +2.3 % to +8.2 %; after the shift the front is within
    -3.0 % to +0.4 % of Table 2 and -1.0 % to +0.3 % of the Figure 3 digitisation. The 5 %
    tolerance is that 3.0 % plus 2 %: the two transcriptions of the same experiment differ by up
    to 2.4 %, the front is a particle centre (dx/2 = 0.025 a behind the true edge, up to 2 % of Z)
    and is interpolated between 0.05 s snapshots. The 0.25 bound is twice the measured shift,
    about 20 % of the T = 1.19 the front takes to reach Z = 1.44: a larger shift would mean the
    early collapse itself is wrong, not the clock. Lethe's VOF dam-break example shifts its front
    by 0.175. Points before T = 0.8 are left out: the front has moved under 0.25 a (5 particle
    spacings) there, with a single snapshot in between, so they measure the dx/2 offset and
    the interpolation rather than the flow. Both time integrators (symplectic Euler and the
    one-pass leapfrog) are held to the same limits: they solve the same equations."""
    out, summary, cfg = run_small(*CASE, *integrator)
    a, H = cfg["geometry"]["column_width"], cfg["geometry"]["column_height"]
    assert abs(H / a - 2.0) < 1e-9  # the data are for n^2 = 2
    t, front = _fronts(out, summary)
    T, Z = t * np.sqrt(2 * G / a), front / a
    assert np.all(np.diff(Z) > 0)
    shift = MM_T_NORM - np.interp(MM_Z_NORM, Z, T)
    print(f"time-origin shift to pass Z = {MM_Z_NORM} at T = {MM_T_NORM}: {shift:.3f}")
    data = _martin_moyce()
    for series in ("table2_a2.25in", "fig3_a2.25in"):
        Te, Ze = data[series]
        sel = (Te > 0.8) & (Te <= T[-1])
        assert sel.sum() >= 5, series
        raw = np.interp(Te[sel], T, Z) / Ze[sel] - 1
        err = np.interp(Te[sel], T + shift, Z) / Ze[sel] - 1
        print(f"{series}: unshifted {raw.min():+.1%} to {raw.max():+.1%}, "
              f"shifted {err.min():+.1%} to {err.max():+.1%} at T = {np.round(Te[sel], 2)}")
        assert np.abs(err).max() < 0.05, (series, err)
    assert 0 < shift < 0.25, shift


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
