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
