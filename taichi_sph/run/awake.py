"""Keeping the CPU backend's cores awake between kernel launches, as OpenMP's active wait does.

A step launches a few parallel loops, each a few milliseconds long, with serial kernels and
Python in between. Taichi's CPU thread pool puts its workers to sleep on a condition variable
as soon as a loop ends; a core with nothing to run goes idle, and on a virtual machine an idle
virtual CPU is halted and must be woken by the host. Measured on this project's 2-core VM
(docs/performance.md, "Two cores that work together"): in a third of case 2's neighbour
passes the worker woke too late to take its half, and the pass ran on one thread (6.5 ms
instead of 3.4 ms). OpenMP avoids this by spinning a while before it sleeps
(OMP_WAIT_POLICY), which is why DualSPHysics' CPU code scales where a sleeping pool does not.

``cores_awake(n)`` starts n processes that spin at the lowest scheduling class (Linux's
SCHED_IDLE: they run only on a core that has nothing else to run, and give it up at once),
so that the cores never go idle while a run steps, and stops them when the block ends. They
take no time from the run's own threads or from any other program; each checks that its
parent is alive, so none outlives a killed run. Where the OS has no SCHED_IDLE nothing is
started.
"""

from __future__ import annotations

import contextlib
import os
import subprocess
import sys

# the spinner: idle class, Ctrl-C left to the parent, gone when the parent is
_SPIN = """
import os, signal
signal.signal(signal.SIGINT, signal.SIG_IGN)
os.sched_setscheduler(0, os.SCHED_IDLE, os.sched_param(0))
parent = {parent}
while os.getppid() == parent:
    for _ in range(100000):
        pass
"""


def spinners_for(threads: int | None, arch: str) -> int:
    """How many cores to keep awake: all but the one the stepping thread runs on, on the CPU
    backend (threads None: Taichi's default, every core)."""
    if arch in ("cuda", "vulkan"):
        return 0
    return max((threads or os.cpu_count() or 1) - 1, 0)


@contextlib.contextmanager
def cores_awake(n: int):
    """n idle-class spinning processes for the duration of the block (none if n < 1 or the
    OS has no SCHED_IDLE)."""
    procs = []
    if n > 0 and hasattr(os, "SCHED_IDLE"):
        code = _SPIN.format(parent=os.getpid())
        procs = [subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.DEVNULL,
                                  stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
                 for _ in range(n)]
    try:
        yield len(procs)
    finally:
        for p in procs:
            p.kill()
        for p in procs:
            p.wait()
