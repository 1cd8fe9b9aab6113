"""Checkpoints: the solver's state written atomically into the run directory at an interval
and on Ctrl-C or SIGTERM, and put back by ``--resume`` so that the run continues bit for bit
(same backend and thread count) as if it had never stopped."""

from __future__ import annotations

import signal

import numpy as np

from ..rundir import RunDir


class StopFlag:
    """Ctrl-C and SIGTERM finish the current step, then checkpoint and stop."""

    def __init__(self):
        self.raised = None

    def __enter__(self):
        self.old = {s: signal.signal(s, self._handler) for s in (signal.SIGINT, signal.SIGTERM)}
        return self

    def _handler(self, signum, frame):
        self.raised = signal.Signals(signum).name

    def __exit__(self, *exc):
        for s, h in self.old.items():
            signal.signal(s, h)


def write_checkpoint(rd: RunDir, solver, summary: dict, counters: dict):
    extra = solver.motion.state() if hasattr(solver.motion, "state") else {}
    rd.write_checkpoint(**solver.checkpoint(), **extra, snapshot=np.int64(counters["snapshot"]),
                        gauge=np.int64(counters["gauge"]),
                        wall_seconds=np.float64(counters["wall_seconds"]))
    rd.write_summary(summary | {"steps": solver.steps, "t": solver.t})


def restore(rd: RunDir, solver) -> tuple[dict, dict]:
    """Put the solver back at the checkpoint; drop outputs written after it. Returns the
    summary and the output counters to go on with."""
    ck = rd.read_checkpoint()
    solver.restore(ck)
    if hasattr(solver.motion, "restore"):  # an absorbing paddle's correction
        solver.motion.restore(ck)
    counters = {"snapshot": int(ck["snapshot"]), "gauge": int(ck["gauge"]),
                "wall_seconds": float(ck["wall_seconds"])}
    summary = rd.read_summary()
    summary["snapshots"] = [s for s in summary["snapshots"] if s["index"] < counters["snapshot"]]
    summary["status"] = "running"
    summary.pop("message", None)
    rd.truncate_gauges(counters["gauge"])
    return summary, counters
