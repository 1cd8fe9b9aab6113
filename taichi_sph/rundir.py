"""Reading and writing the run directory (docs/run_directory.md), the one interface between
the solver and everything after it. Every file is written atomically: to a temporary name
first, then renamed, so an interrupted run never leaves a half-written file behind."""

import json
import os
from pathlib import Path

import numpy as np
import tomli_w

FORMAT_VERSION = 1


def atomic_write(path: Path, write) -> None:
    """Call write(file_object) on a temporary file beside path, then rename it to path."""
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as f:
        write(f)
        f.flush()
        os.fsync(f.fileno())
    os.replace(tmp, path)


class RunDir:
    def __init__(self, path):
        self.path = Path(path)
        self.snapshots = self.path / "snapshots"
        self.checkpoint = self.path / "checkpoint" / "state.npz"
        self.summary_path = self.path / "summary.json"
        self.gauges = self.path / "gauges.csv"

    def create(self):
        self.snapshots.mkdir(parents=True, exist_ok=True)
        self.checkpoint.parent.mkdir(exist_ok=True)

    def write_case(self, cfg: dict):
        atomic_write(self.path / "case.toml", lambda f: f.write(tomli_w.dumps(cfg).encode()))

    def read_summary(self) -> dict:
        return json.loads(self.summary_path.read_text())

    def write_summary(self, summary: dict):
        summary["format_version"] = FORMAT_VERSION
        text = json.dumps(summary, indent=1, default=_to_json)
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

    def snapshot_list(self) -> list[dict]:
        return self.read_summary().get("snapshots", [])

    def write_checkpoint(self, **arrays):
        atomic_write(self.checkpoint, lambda f: np.savez(f, **arrays))

    def read_checkpoint(self) -> dict:
        with np.load(self.checkpoint) as data:
            return {k: data[k] for k in data.files}


def load_summary(run_dir) -> dict:
    """summary.json of a run directory."""
    return json.loads((Path(run_dir) / "summary.json").read_text())


def load_snapshot(path) -> dict:
    """One snapshots/NNNNN.npz as a dict of numpy arrays (t is a 0-d array)."""
    with np.load(path) as data:
        return {k: data[k] for k in data.files}


def _to_json(value):
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    raise TypeError(f"cannot write {type(value)} to summary.json")
