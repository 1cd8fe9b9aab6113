"""Work over a run's snapshots, spread over processes.

The post-processing treats each snapshot on its own (its surface profile and overturning
search, its frame, its ParaView file), so it maps a function over contiguous blocks of
snapshots on a pool of worker processes, one per core unless told otherwise. The results come
back in snapshot order and each is computed exactly as in one process, so every output is the
same whatever the number of workers. A job too small to pay for its workers runs in the
calling process.

Workers are forked where the platform allows it (Linux), so a script that calls the
post-processing needs no ``if __name__ == "__main__":`` guard (a spawned worker re-imports the
script that started it) and the workers start at once. The forking process may hold
Taichi's idle thread pool; the workers never call Taichi, only numpy, scipy, matplotlib
and Pillow. Elsewhere (macOS, Windows) they are spawned, as Python does there by default.
"""

from __future__ import annotations

import concurrent.futures
import multiprocessing
import os
import sys

#: Fewest items a worker is started for.
MIN_PER_WORKER = 16
#: Blocks per worker: each block pays one setup (a figure, say), more blocks finish evenly.
BLOCKS_PER_WORKER = 2


def worker_count(workers: int | None = None) -> int:
    """``workers`` if given, else one per core."""
    return max(1, int(workers)) if workers else (os.cpu_count() or 1)


def map_blocks(fn, items, workers: int | None = None) -> list:
    """``fn(block)`` returns one result per item of the block (a list); the results of all
    items, in order. ``fn`` must pickle: a module-level function or a functools.partial of
    one. With one worker (or few items) everything runs here, in one block."""
    items = list(items)
    n = min(worker_count(workers), len(items) // MIN_PER_WORKER)
    if n <= 1:
        return list(fn(items))
    size = -(-len(items) // (BLOCKS_PER_WORKER * n))
    blocks = [items[i:i + size] for i in range(0, len(items), size)]
    methods = multiprocessing.get_all_start_methods()
    context = multiprocessing.get_context("fork" if "fork" in methods and sys.platform != "darwin"
                                          else "spawn")
    with concurrent.futures.ProcessPoolExecutor(n, mp_context=context) as pool:
        return [r for block in pool.map(fn, blocks) for r in block]
