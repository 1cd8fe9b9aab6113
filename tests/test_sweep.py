"""``taichi-sph sweep``: several beach runs, gathered into one breaker table; a rerun resumes
without rerunning finished runs; the same runs go through a Dask scheduler on loopback."""

import csv
import json

import pytest

from taichi_sph.sweep import conditions, parse_grid, run_sweep

# a tiny beach (3000 particles) for 0.1 s: enough to exercise the machinery, not the physics
# (too short a flume for the absorbing paddle to learn its waves, and one gauge)
TINY = ["numerics.dx=0.01", "geometry.water_depth=0.2", "geometry.height=0.3",
        "geometry.beach_toe=1.0", "wave.H0=0.06", "gauges.x=[0.5]", "reflection.gauges=[]",
        "wave.absorption=none", "case.t_end=0.1", "case.snapshot_every=0.05",
        "output.render=false", "output.vtk=false"]


def test_grid_conditions():
    """A grid of 2 x 2 values on the base case gives 4 named conditions plus the named cases,
    and a grid key that is not a case field is refused."""
    grid = parse_grid(["wave.H0=0.06,0.08", "geometry.beach_slope=0.1,0.2"])
    conds = conditions(["case3"], grid, "case1", ["numerics.dx=0.01"])
    assert [c["name"] for c in conds][:2] == ["case3", "case1_beach_slope0.1_H00.06"]
    assert len(conds) == 5 and all("numerics.dx=0.01" in c["overrides"] for c in conds)
    from taichi_sph.case.schema import CaseError

    with pytest.raises(CaseError):
        parse_grid(["wave.height=0.06"])


def test_sweep_runs_gathers_and_resumes(tmp_path):
    """Two conditions run side by side; breakers.csv has one row per run with its surf
    similarity xi0 = m / sqrt(H0/L0); a second sweep finds both completed and reruns none."""
    grid = parse_grid(["geometry.beach_slope=0.1,0.2"])
    conds = conditions([], grid, "case1", TINY)
    results = run_sweep(conds, tmp_path, jobs=2)
    assert [r["status"] for r in results] == ["completed", "completed"]
    with open(tmp_path / "breakers.csv") as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 2
    xi = sorted(float(r["xi0"]) for r in rows)
    L0 = 9.81 * 0.8**2 / (2 * 3.141592653589793)
    assert xi == pytest.approx([0.1 / (0.06 / L0) ** 0.5, 0.2 / (0.06 / L0) ** 0.5], rel=1e-6)
    again = run_sweep(conds, tmp_path, jobs=2)
    assert all(r.get("skipped") for r in again)


def test_sweep_on_dask_scheduler(tmp_path):
    """The same run goes to a Dask distributed scheduler on 127.0.0.1 and completes."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, host="127.0.0.1",
                                  dashboard_address=None, processes=True) as cluster:
        conds = conditions([], parse_grid(["geometry.beach_slope=0.2"]), "case1", TINY)
        results = run_sweep(conds, tmp_path, jobs=1, scheduler=cluster.scheduler_address)
    assert results[0]["status"] == "completed"
    summary = json.loads((tmp_path / conds[0]["name"] / "summary.json").read_text())
    assert "breaker" in summary
