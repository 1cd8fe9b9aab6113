"""taichi_sph.workers.map_blocks: the post-processing's map over snapshots on processes."""

from functools import partial

import pytest

from taichi_sph import workers


def _square_block(block, *, offset):
    return [(x + offset) ** 2 for x in block]


@pytest.mark.parametrize("n", [1, 2, 3])
def test_results_in_order_whatever_the_workers(n, monkeypatch):
    """One result per item, in the items' order, equal to the one-process result for 1-3
    workers (exact: integers), including items that do not split evenly into blocks."""
    monkeypatch.setattr(workers, "MIN_PER_WORKER", 1)
    items = list(range(23))
    fn = partial(_square_block, offset=1)
    assert workers.map_blocks(fn, items, n) == [(x + 1) ** 2 for x in items]


def test_small_jobs_stay_in_this_process(monkeypatch):
    """Fewer items than MIN_PER_WORKER a worker: no pool is started, the function runs here
    (a lambda, which cannot be sent to a worker, shows it) on one block of all items."""
    calls = []
    out = workers.map_blocks(lambda b: calls.append(len(b)) or b, range(5), 4)
    assert out == list(range(5)) and calls == [5]


def test_worker_count():
    """An explicit count is kept (at least 1); None means one per core."""
    import os

    assert workers.worker_count(3) == 3 and workers.worker_count(0) == (os.cpu_count() or 1)
    assert workers.worker_count(None) == (os.cpu_count() or 1)
