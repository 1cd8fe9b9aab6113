"""The spinners that keep idle cores awake while a run steps (run/awake.py): they run at the
idle scheduling class only, stop with the block, and never outlive their parent."""

import os
import subprocess
import sys
import time

import pytest

from taichi_sph.run.awake import cores_awake, spinners_for

needs_idle = pytest.mark.skipif(not hasattr(os, "SCHED_IDLE"), reason="no SCHED_IDLE here")


def _spinners(parent: int) -> list[int]:
    """The spinner processes whose parent is ``parent`` (from /proc)."""
    found = []
    for d in os.listdir("/proc"):
        if not d.isdigit():
            continue
        try:
            with open(f"/proc/{d}/stat") as f:
                ppid = int(f.read().split(")")[-1].split()[1])
            with open(f"/proc/{d}/cmdline", "rb") as f:
                cmd = f.read()
        except OSError:
            continue
        if ppid == parent and b"SCHED_IDLE" in cmd:
            found.append(int(d))
    return found


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as f:  # a zombie is not running
        return f.read().split(")")[-1].split()[0] != "Z"


def test_one_spinner_per_core_beyond_the_stepping_thread():
    assert spinners_for(2, "x64") == 1
    assert spinners_for(16, "arm64") == 15
    assert spinners_for(1, "x64") == 0
    assert spinners_for(8, "cuda") == 0  # a GPU run's cores wait on the device, not on us
    assert spinners_for(None, "x64") == (os.cpu_count() or 1) - 1


@needs_idle
def test_spinners_run_at_idle_priority_and_stop_with_the_block():
    with cores_awake(2) as n:
        assert n == 2
        time.sleep(0.5)  # time to set their scheduling class
        pids = _spinners(os.getpid())
        assert len(pids) == 2
        assert all(os.sched_getscheduler(p) == os.SCHED_IDLE for p in pids)
    assert not any(_alive(p) for p in pids)


@needs_idle
def test_no_spinner_outlives_a_killed_parent():
    code = ("import os\n"
            "from taichi_sph.run.awake import cores_awake\n"
            "with cores_awake(1):\n"
            "    print(os.getpid(), flush=True)\n"
            "    input()\n"
            "    os._exit(9)  # as if killed: the block's cleanup never runs\n")
    parent = subprocess.Popen([sys.executable, "-c", code], stdin=subprocess.PIPE,
                              stdout=subprocess.PIPE, text=True)
    pid = int(parent.stdout.readline())
    spinners = _spinners(pid)
    parent.communicate("\n", timeout=30)
    assert len(spinners) == 1
    deadline = time.time() + 5.0  # a spinner looks for its parent every few milliseconds
    while time.time() < deadline and any(_alive(p) for p in spinners):
        time.sleep(0.05)
    assert not any(_alive(p) for p in spinners)
