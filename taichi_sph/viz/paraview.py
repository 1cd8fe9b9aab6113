"""ParaView output of a run directory: one ``.vtu`` per snapshot and a ``.pvd`` time series.

Reads only the run directory (``summary.json`` and ``snapshots/*.npz``, see
``docs/run_directory.md``), so it can be run on any finished, interrupted or old run. The
VTK XML files are written with `meshio <https://github.com/nschloe/meshio>`_ (binary,
zlib-compressed); the ``.pvd`` collection is a small XML file written with
``xml.etree.ElementTree``.

Output
------
::

    <run_dir>/vtk/NNNNN.vtu        one per snapshot (NNNNN = the snapshot index)
    <run_dir>/vtk/particles.pvd    the time series: <DataSet timestep="t" file="NNNNN.vtu"/>

Each ``.vtu`` is an unstructured grid with one point per saved particle (fluid first, then
fixed wall and paddle particles, in the snapshot's order), at ``(x, y, 0)``, and one
``vertex`` cell per particle (so every VTK filter sees the particles). Point data:

``velocity`` (3 components, z = 0) [m/s], ``speed`` = |u| [m/s], ``rho`` [kg/m^3],
``p`` [Pa], ``kind`` (0 fluid, 1 fixed wall, 2 paddle).

Arrays keep the dtype stored in the snapshot (float32 or float64), so :func:`read_vtu` gives
back exactly what the ``.npz`` holds.

Viewing in ParaView
-------------------
1. File > Open, pick ``<run_dir>/vtk/particles.pvd`` and press Apply. The time controls
   (Play, the time field) then step through the snapshots at their simulated times.
2. In the Properties panel set Representation to **Point Gaussian** (or *Points*), and set
   Coloring to **speed** (or ``p``, ``rho``, ``velocity``); "Rescale to data range over all
   timesteps" fixes one colour scale for the whole run.
3. Set the Gaussian Radius to about half the particle spacing ``dx`` (in ``summary.json``),
   and the camera to 2D (the "2D" toggle above the view, then -Z view direction).
4. To hide the walls, apply Filters > Threshold on ``kind`` between 0 and 0 (fluid only).
Opening a single ``NNNNN.vtu`` also works (one time only).

Public API
----------
``write_vtk(run_dir, snapshots=None) -> list[Path]``
    Write ``vtk/NNNNN.vtu`` for the snapshots listed in ``summary.json`` (all of them by
    default, or those whose ``index`` is in ``snapshots``) and (re)write
    ``vtk/particles.pvd``, listing every snapshot of the summary whose ``.vtu`` exists. A
    ``.vtu`` that already exists and is not older than its ``.npz`` is not rewritten, and
    the ``.pvd`` is rewritten only when its content changes, so a rerun costs nothing.
    Returns the ``.vtu`` paths of the selected snapshots, in summary order (whether written
    now or already up to date).
``write_snapshot_vtu(snapshot, path) -> Path``
    One ``.vtu`` from a loaded snapshot dict (``pos``, ``vel``, ``rho``, ``p``, ``kind``;
    as given by :func:`taichi_sph.rundir.load_snapshot`).
``read_vtu(path) -> dict``
    Read a ``.vtu`` written here back to ``{"pos" (N, 2), "vel" (N, 2), "rho", "p", "kind",
    "speed"}`` numpy arrays.
``pvd_path(run_dir) -> Path``, ``vtu_path(run_dir, index) -> Path``
    Where the files go.
"""

from __future__ import annotations

import os
import shutil
import tempfile
import xml.etree.ElementTree as ET
from functools import partial
from pathlib import Path

import meshio
import numpy as np

from ..rundir import atomic_write, load_snapshot, load_summary
from ..workers import map_blocks

VTK_DIR = "vtk"
PVD_NAME = "particles.pvd"

__all__ = ["write_vtk", "write_snapshot_vtu", "read_vtu", "pvd_path", "vtu_path"]


def vtu_path(run_dir, index: int) -> Path:
    """``<run_dir>/vtk/NNNNN.vtu`` for snapshot ``index``."""
    return Path(run_dir) / VTK_DIR / f"{int(index):05d}.vtu"


def pvd_path(run_dir) -> Path:
    """``<run_dir>/vtk/particles.pvd``."""
    return Path(run_dir) / VTK_DIR / PVD_NAME


def _mesh(snapshot: dict) -> meshio.Mesh:
    pos = np.asarray(snapshot["pos"])
    vel = np.asarray(snapshot["vel"])
    n = pos.shape[0]
    if pos.shape != (n, 2) or vel.shape != (n, 2):
        raise ValueError(f"pos and vel must be (N, 2), got {pos.shape} and {vel.shape}")
    points = np.zeros((n, 3), dtype=pos.dtype)
    points[:, :2] = pos
    velocity = np.zeros((n, 3), dtype=vel.dtype)
    velocity[:, :2] = vel
    speed = np.hypot(vel[:, 0], vel[:, 1]).astype(vel.dtype, copy=False)
    point_data = {"velocity": velocity, "speed": speed}
    for name in ("rho", "p", "kind"):
        values = np.ascontiguousarray(snapshot[name])
        if values.shape != (n,):
            raise ValueError(f"{name} must have shape ({n},), got {values.shape}")
        point_data[name] = values
    cells = [("vertex", np.arange(n, dtype=np.int64).reshape(n, 1))]
    return meshio.Mesh(points, cells, point_data=point_data)


def write_snapshot_vtu(snapshot: dict, path) -> Path:
    """Write one snapshot (a dict with pos, vel, rho, p, kind) as a binary, compressed .vtu.

    meshio writes to a file name only, so it writes a private temporary file beside
    ``path`` first, which :func:`atomic_write` then puts in place: an interrupted write
    never leaves a half-written ``.vtu``.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    mesh = _mesh(snapshot)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=".vtu", dir=path.parent)
    os.close(fd)
    try:
        meshio.write(tmp, mesh, file_format="vtu", binary=True, compression="zlib")
        with open(tmp, "rb") as src:
            atomic_write(path, lambda f: shutil.copyfileobj(src, f))
    finally:
        os.unlink(tmp)
    return path


def read_vtu(path) -> dict:
    """A .vtu written by :func:`write_snapshot_vtu` as numpy arrays: pos and vel (N, 2),
    rho, p, kind and speed (N,), in the dtypes they were written with. (meshio 5.3 cannot
    read back a grid with no points.)"""
    mesh = meshio.read(path, file_format="vtu")
    pd = mesh.point_data
    out = {"pos": np.ascontiguousarray(mesh.points[:, :2]),
           "vel": np.ascontiguousarray(pd["velocity"][:, :2])}
    for name in ("rho", "p", "kind", "speed"):
        out[name] = np.asarray(pd[name]).reshape(-1)
    return out


def _selected(entries: list[dict], snapshots) -> list[dict]:
    if snapshots is None:
        return list(entries)
    if isinstance(snapshots, (int, np.integer)):
        snapshots = [snapshots]
    wanted = {int(i) for i in snapshots}
    missing = wanted - {int(e["index"]) for e in entries}
    if missing:
        raise ValueError(f"no snapshot with index {sorted(missing)} in summary.json")
    return [e for e in entries if int(e["index"]) in wanted]


def _up_to_date(target: Path, source: Path) -> bool:
    try:
        return target.stat().st_mtime_ns >= source.stat().st_mtime_ns
    except FileNotFoundError:
        return False


def _vtu_block(entries, *, run_dir: Path) -> list[Path]:
    """The .vtu of each snapshot entry of a block, written where it is missing or older."""
    paths = []
    for entry in entries:
        npz = run_dir / entry["file"]
        target = vtu_path(run_dir, entry["index"])
        if not _up_to_date(target, npz):
            write_snapshot_vtu(load_snapshot(npz), target)
        paths.append(target)
    return paths


def _pvd_bytes(datasets: list[tuple[float, str]]) -> bytes:
    root = ET.Element("VTKFile", type="Collection", version="0.1", byte_order="LittleEndian")
    collection = ET.SubElement(root, "Collection")
    for t, name in datasets:
        ET.SubElement(collection, "DataSet", timestep=repr(float(t)), group="", part="0",
                      file=name)
    ET.indent(root)
    return ET.tostring(root, encoding="utf-8", xml_declaration=True) + b"\n"


def write_vtk(run_dir, snapshots=None, workers: int | None = None) -> list[Path]:
    """Write ``vtk/NNNNN.vtu`` for the run's snapshots and the ``vtk/particles.pvd`` series.

    snapshots: None for all snapshots in ``summary.json``, else snapshot indices (an int or
    an iterable of ints). A ``.vtu`` not older than its ``.npz`` is kept as it is. Returns
    the ``.vtu`` paths of the selected snapshots, in summary order. The files are written on
    ``workers`` processes (default one per core).
    """
    run_dir = Path(run_dir)
    entries = load_summary(run_dir).get("snapshots", [])
    (run_dir / VTK_DIR).mkdir(exist_ok=True)
    paths = map_blocks(partial(_vtu_block, run_dir=run_dir), _selected(entries, snapshots),
                       workers)
    datasets = [(e["t"], vtu_path(run_dir, e["index"]).name) for e in entries
                if vtu_path(run_dir, e["index"]).exists()]
    text = _pvd_bytes(datasets)
    pvd = pvd_path(run_dir)
    if not (pvd.exists() and pvd.read_bytes() == text):
        atomic_write(pvd, lambda f: f.write(text))
    return paths
