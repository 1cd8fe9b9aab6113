"""ParaView output (taichi_sph.vtk_output) on a tiny synthetic run directory."""

import os
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from taichi_sph.rundir import RunDir, load_snapshot
from taichi_sph.viz.paraview import pvd_path, read_vtu, vtu_path, write_vtk

TIMES = (0.0, 0.125)


def make_run(path, dtype=np.float32, n_fluid=6, n_wall=3, n_paddle=2):
    """A run directory per docs/run_directory.md: summary.json and two snapshots."""
    rd = RunDir(path)
    rd.create()
    rng = np.random.default_rng(1)
    n = n_fluid + n_wall + n_paddle
    kind = np.repeat(np.array([0, 1, 2], dtype=np.int32), [n_fluid, n_wall, n_paddle])
    entries = []
    for index, t in enumerate(TIMES):
        state = {"pos": rng.uniform(0.0, 2.0, (n, 2)).astype(dtype),
                 "vel": rng.normal(0.0, 0.3, (n, 2)).astype(dtype),
                 "rho": (1000.0 + rng.normal(0.0, 3.0, n)).astype(dtype),
                 "p": rng.normal(0.0, 500.0, n).astype(dtype),
                 "kind": kind}
        entries.append({"index": index, "t": t, "file": rd.write_snapshot(index, t, state)})
    rd.write_summary({"case": "tiny", "dx": 0.02, "h": 0.026, "n_fluid": n_fluid,
                      "n_boundary": n_wall + n_paddle, "status": "completed",
                      "snapshots": entries})
    return rd


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_vtu_round_trip_is_exact(tmp_path, dtype):
    rd = make_run(tmp_path, dtype)
    paths = write_vtk(tmp_path)
    assert paths == [tmp_path / "vtk" / "00000.vtu", tmp_path / "vtk" / "00001.vtu"]
    for entry, path in zip(rd.read_summary()["snapshots"], paths):
        snap = load_snapshot(tmp_path / entry["file"])
        back = read_vtu(path)
        for name in ("pos", "vel", "rho", "p", "kind"):
            assert back[name].dtype == snap[name].dtype, name
            np.testing.assert_array_equal(back[name], snap[name], err_msg=name)
        np.testing.assert_allclose(back["speed"], np.hypot(*snap["vel"].T), rtol=1e-6)


def test_vtu_has_vertex_cells_and_3d_fields(tmp_path):
    import meshio

    make_run(tmp_path)
    path, _ = write_vtk(tmp_path)
    mesh = meshio.read(path)
    n = len(mesh.points)
    assert mesh.points.shape == (n, 3) and np.all(mesh.points[:, 2] == 0)
    assert [c.type for c in mesh.cells] == ["vertex"]
    np.testing.assert_array_equal(mesh.cells[0].data.ravel(), np.arange(n))
    assert mesh.point_data["velocity"].shape == (n, 3)
    assert np.all(mesh.point_data["velocity"][:, 2] == 0)
    assert set(mesh.point_data) == {"velocity", "speed", "rho", "p", "kind"}
    assert b'format="binary"' in path.read_bytes()


def test_pvd_lists_every_snapshot_with_its_time(tmp_path):
    rd = make_run(tmp_path)
    write_vtk(tmp_path)
    root = ET.parse(pvd_path(tmp_path)).getroot()
    assert root.tag == "VTKFile" and root.get("type") == "Collection"
    datasets = root.find("Collection").findall("DataSet")
    entries = rd.read_summary()["snapshots"]
    assert [float(d.get("timestep")) for d in datasets] == [e["t"] for e in entries]
    assert [d.get("file") for d in datasets] == ["00000.vtu", "00001.vtu"]
    for d in datasets:
        assert (pvd_path(tmp_path).parent / d.get("file")).is_file()


def test_subset_then_all(tmp_path):
    make_run(tmp_path)
    assert write_vtk(tmp_path, snapshots=[1]) == [vtu_path(tmp_path, 1)]
    assert not vtu_path(tmp_path, 0).exists()
    files = [d.get("file") for d in ET.parse(pvd_path(tmp_path)).getroot().iter("DataSet")]
    assert files == ["00001.vtu"]
    write_vtk(tmp_path)
    files = [d.get("file") for d in ET.parse(pvd_path(tmp_path)).getroot().iter("DataSet")]
    assert files == ["00000.vtu", "00001.vtu"]
    with pytest.raises(ValueError):
        write_vtk(tmp_path, snapshots=[7])


def test_rerun_skips_unchanged_and_redoes_stale(tmp_path):
    make_run(tmp_path)
    paths = write_vtk(tmp_path)
    outputs = paths + [pvd_path(tmp_path)]
    # stamp the outputs with a time no write could give them, later than the npz files
    stamp = os.stat(tmp_path / "snapshots" / "00001.npz").st_mtime_ns + 10**12
    for p in outputs:
        os.utime(p, ns=(stamp, stamp))
    assert write_vtk(tmp_path) == paths
    assert [p.stat().st_mtime_ns for p in outputs] == [stamp] * 3
    assert sorted(p.name for p in (tmp_path / "vtk").iterdir()) == [
        "00000.vtu", "00001.vtu", "particles.pvd"]  # no temporary files left behind
    # an npz newer than its vtu (e.g. a resumed run rewrote it): that vtu alone is redone
    old = os.stat(tmp_path / "snapshots" / "00000.npz").st_mtime_ns - 10**10
    os.utime(paths[0], ns=(old, old))
    write_vtk(tmp_path)
    assert paths[0].stat().st_mtime_ns > old
    assert [p.stat().st_mtime_ns for p in outputs[1:]] == [stamp] * 2
