"""``taichi-sph compare``: the table holds, for each run, exactly the numbers of its own
summary.json, labelled with the scheme its case.toml ran (defaults for keys it lacks)."""

import csv

import pytest

from taichi_sph.cli import main
from taichi_sph.rundir import RunDir


def _fake_run(path, dx, ratio, kernel=None):
    rd = RunDir(path)
    rd.create()
    numerics = {"dx": dx, "h_over_dx": 2.0, **({"kernel": kernel} if kernel else {})}
    rd.write_case({"case": {"name": "stokes"}, "numerics": numerics})
    rd.write_summary({
        "dx": dx, "wave": {"H": 0.08}, "gauges": [{"name": "g1", "x": 1.0},
                                                  {"name": "g2", "x": 2.0}],
        "stokes": {"g1": {"ratio": ratio, "a2": 0.004, "a2_theory": 0.005,
                          "phase_lag_rad": -0.1},
                   "g2": {"x": 2.0, "note": "window too short"},
                   "paddle": {"efficiency": 0.99}},
        "velocity_field": {"1-2 m": {"amplitude_ratio": 0.9, "noise": 0.1, "nn_spread": 0.07}}})


def test_compare_tabulates_each_run(tmp_path, capsys):
    """Two runs: every gauge with a result gives H/H_theory, a2 ratio and phase; a gauge with
    only a note gives nothing; the kernel a case.toml does not name is the default (cubic)."""
    _fake_run(tmp_path / "coarse", 0.016, 0.86, kernel="wendland")
    _fake_run(tmp_path / "fine", 0.008, 0.95)
    assert main(["compare", str(tmp_path / "coarse"), str(tmp_path / "fine"),
                 "--out", str(tmp_path / "cmp")]) == 0
    rows = list(csv.DictReader((tmp_path / "cmp" / "comparison.csv").open()))
    assert (tmp_path / "cmp" / "comparison.png").stat().st_size > 0
    got = {(r["run"], r["quantity"], r["where"]): float(r["value"]) for r in rows}
    assert got[("coarse", "H/H_theory", "1 m")] == 0.86
    assert got[("fine", "H/H_theory", "1 m")] == 0.95
    assert got[("fine", "a2/a2_theory", "1 m")] == pytest.approx(0.8)
    assert got[("fine", "velocity noise", "1-2 m")] == 0.1
    assert got[("fine", "paddle efficiency", "paddle")] == 0.99
    assert not any(r["where"] == "2 m" for r in rows)
    kernels = {r["run"]: r["kernel"] for r in rows}
    assert kernels == {"coarse": "wendland", "fine": "cubic"}
    assert float(rows[0]["H_over_dx"]) == pytest.approx(5.0)


def test_compare_draws_convergence_of_one_scheme(tmp_path):
    """Runs of one scheme at two spacings give convergence.png, and each run's phase lead,
    height decay (with their theory values) and energy decay are rows of the table; a single
    spacing gives no convergence.png."""
    for name, dx in (("coarse", 0.016), ("fine", 0.008)):
        _fake_run(tmp_path / name, dx, 0.9)
        rd = RunDir(tmp_path / name)
        s = rd.read_summary()
        s["stokes"]["phase_trend"] = {"gauges_x": [1.0, 3.0], "lead_per_m": 0.1,
                                      "lead_per_m_third_order": 0.3}
        s["stokes"]["height_decay"] = {"gauges_x": [1.0, 3.0], "per_m": 0.04,
                                       "viscous_per_m": 0.012}
        s["wave_energy"] = {"decay_per_m": 0.03, "flux_decay_per_m": 0.02}
        rd.write_summary(s)
    assert main(["compare", str(tmp_path / "coarse"), "--out", str(tmp_path / "one")]) == 0
    assert not (tmp_path / "one" / "convergence.png").exists()
    assert main(["compare", str(tmp_path / "coarse"), str(tmp_path / "fine"),
                 "--out", str(tmp_path / "two")]) == 0
    assert (tmp_path / "two" / "convergence.png").stat().st_size > 0
    rows = list(csv.DictReader((tmp_path / "two" / "comparison.csv").open()))
    got = {(r["run"], r["quantity"], r["where"]): float(r["value"]) for r in rows}
    assert got[("fine", "phase lead per m", "1-3 m")] == 0.1
    assert got[("fine", "third-order lead per m", "1-3 m")] == 0.3
    assert got[("coarse", "height decay per m", "1-3 m")] == 0.04
    assert got[("coarse", "viscous decay per m", "1-3 m")] == 0.012
    assert got[("fine", "energy decay per m", "from 1 m")] == 0.03
    assert got[("fine", "flux decay per m", "from 1 m")] == 0.02
