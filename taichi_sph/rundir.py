"""The run directory (docs/run_directory.md): the one interface between the solver and
everything after it. The run loop writes it; analysis, pictures and reports read only it, so
each can be rerun on an old run. Every file is written atomically: to a temporary name first,
then renamed, so an interrupted run never leaves a half-written file behind."""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

import numpy as np
import tomli_w

from .case.loading import read_toml

FORMAT_VERSION = 3  # 2: paddle.csv beside gauges.csv; 3: an absorbing paddle's eta_s, eta_R in it


def atomic_write(path: Path, write) -> None:
    """Call write(file_object) on a temporary file beside path, then rename it to path."""
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        write(f)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


def json_safe(value):
    """``value`` with numpy scalars and arrays as Python numbers and lists, NaN and inf as None
    (summary.json is strict JSON)."""
    if isinstance(value, dict):
        return {k: json_safe(v) for k, v in value.items()}
    if isinstance(value, (list, tuple, np.ndarray)):
        return [json_safe(v) for v in value]
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, (float, np.floating)):
        return float(value) if math.isfinite(value) else None
    return value


class RunDir:
    def __init__(self, path):
        self.path = Path(path)
        self.snapshots = self.path / "snapshots"
        self.checkpoint = self.path / "checkpoint" / "state.npz"
        self.summary_path = self.path / "summary.json"
        self.gauges_path = self.path / "gauges.csv"
        self.paddle_path = self.path / "paddle.csv"

    def create(self):
        self.snapshots.mkdir(parents=True, exist_ok=True)
        self.checkpoint.parent.mkdir(exist_ok=True)

    def write_case(self, cfg: dict):
        atomic_write(self.path / "case.toml", lambda f: f.write(tomli_w.dumps(cfg).encode()))

    def read_case(self) -> dict:
        """case.toml: the fully resolved case the run was made with."""
        return read_toml(self.path / "case.toml")

    def read_summary(self) -> dict:
        return json.loads(self.summary_path.read_text())

    def write_summary(self, summary: dict):
        summary["format_version"] = FORMAT_VERSION
        text = json.dumps(json_safe(summary), indent=1)
        atomic_write(self.summary_path, lambda f: f.write(text.encode()))

    def update_summary(self, **items):
        summary = self.read_summary()
        summary.update(items)
        self.write_summary(summary)

    def snapshot_file(self, index: int) -> Path:
        return self.snapshots / f"{index:05d}.npz"

    def write_snapshot(self, index: int, t: float, state: dict) -> str:
        path = self.snapshot_file(index)
        atomic_write(path, lambda f: np.savez_compressed(f, t=np.float64(t), **state))
        return str(path.relative_to(self.path))

    def snapshot_entries(self, summary: dict | None = None) -> list[dict]:
        """The run's snapshots as ``[{index, t, path}]`` in time order: from the summary's list
        (``file`` relative to the run directory, or to its ``snapshots/``), or, if it lists
        none (a run still going), from the files present."""
        summary = self.read_summary() if summary is None else summary
        out = []
        for s in summary.get("snapshots") or []:
            p = self.path / s["file"]
            if not p.exists():
                p = self.snapshots / Path(s["file"]).name
            if p.exists():
                out.append({"index": int(s["index"]), "t": float(s["t"]), "path": p})
        if not out:
            for p in sorted(self.snapshots.glob("*.npz")):
                if p.stem.isdigit():
                    out.append({"index": int(p.stem), "t": float(load_snapshot(p)["t"]),
                                "path": p})
        return sorted(out, key=lambda s: s["index"])

    def snapshot(self, i: int) -> dict:
        """The i-th snapshot in time order (negative i counts from the end) as numpy arrays:
        ``t``, ``pos``, ``vel``, ``rho``, ``p``, ``kind``."""
        return load_snapshot(self.snapshot_entries()[i]["path"])

    def gauges(self) -> tuple[np.ndarray, list[str], np.ndarray]:
        """gauges.csv as (t, names, eta[n_samples, n_gauges])."""
        return read_gauges(self.gauges_path)

    def truncate_gauges(self, n_rows: int):
        """Keep the header and the first n_rows samples of gauges.csv and paddle.csv (on
        resume)."""
        for path in (self.gauges_path, self.paddle_path):
            if path.exists():
                lines = path.read_text().splitlines(keepends=True)
                path.write_text("".join(lines[:1 + n_rows]))

    def write_checkpoint(self, **arrays):
        atomic_write(self.checkpoint, lambda f: np.savez(f, **arrays))

    def read_checkpoint(self) -> dict:
        with np.load(self.checkpoint) as data:
            return {k: data[k] for k in data.files}


class GaugeWriter:
    """Appends samples of a time series to a CSV file as a run goes: a header
    ``t,<name>,...``, then one row per sample (gauges.csv: eta in metres above still water at
    each gauge; paddle.csv: X [m], U [m/s], F [N/m], and for an absorbing paddle eta_s and
    eta_R [m])."""

    def __init__(self, path, names, append=False):
        self.path = Path(path)
        if not append:
            self.path.write_text("t," + ",".join(names) + "\n")

    def write(self, t: float, eta) -> None:
        with open(self.path, "a") as f:
            f.write(f"{t:.6f}," + ",".join(f"{e:.6f}" for e in eta) + "\n")


def read_gauges(path) -> tuple[np.ndarray, list[str], np.ndarray]:
    """gauges.csv as (t, names, eta[n_samples, n_gauges])."""
    with open(path) as f:
        names = f.readline().strip().split(",")[1:]
    data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    return data[:, 0], names, data[:, 1:]


def nearest_snapshot(entries: list[dict], t: float) -> dict:
    """The entry of ``RunDir.snapshot_entries`` nearest in time to t."""
    if not entries:
        raise FileNotFoundError("the run directory has no snapshots")
    return min(entries, key=lambda s: abs(s["t"] - t))


def load_summary(run_dir) -> dict:
    """summary.json of a run directory."""
    return RunDir(run_dir).read_summary()


def load_snapshot(path) -> dict:
    """One snapshots/NNNNN.npz as a dict of numpy arrays (t is a 0-d array)."""
    with np.load(path) as data:
        return {k: data[k] for k in data.files}
