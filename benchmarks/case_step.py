#!/usr/bin/env python
"""Time the solver's step on any case: milliseconds per step and fluid particle-steps per second.

    python benchmarks/case_step.py case2 [--threads 1 2] [--warmup 300] [--steps 400]
                                         [--repeats 3] [--set numerics.cfl=0.2 ...]
                                         [--no-spin-wait]

Each (repeat, thread count) runs in a fresh subprocess (Taichi's thread count is fixed when
it starts): the case is built as ``taichi-sph run`` builds it (``--set`` as there), stepped
``--warmup`` steps (JIT compile, the ramp's first steps), then ``--steps`` steps are timed
between two ``ti.sync()``. No run directory, gauges or snapshots: this is the stepping alone,
the part of a run that grows with its length. It prints the median over the repeats with the
min and max. To compare two versions of the code, run it with ``PYTHONPATH`` set to each
checkout in turn (the script uses only ``load_case``, ``geometry.build``, ``wavemaker`` and
``Solver``). docs/performance.md has the numbers it gave.
"""

import argparse
import os
import statistics
import subprocess
import sys
import time


def worker(args) -> None:
    import taichi as ti

    from taichi_sph.case import geometry
    from taichi_sph.case.loading import load_case
    from taichi_sph.case.wave import wavemaker
    from taichi_sph.run.awake import cores_awake, spinners_for
    from taichi_sph.run.backend import init_taichi

    cfg = load_case(args.case, args.overrides)
    init_taichi("cpu", threads=args.threads[0])
    from taichi_sph.sph.solver import Solver

    solver = Solver(geometry.build(cfg), cfg, wavemaker(cfg))
    with cores_awake(0 if args.no_spin_wait else spinners_for(args.threads[0], "cpu")):
        for _ in range(args.warmup):
            solver.step()
        ti.sync()
        tic = time.perf_counter()
        for _ in range(args.steps):
            solver.step()
        ti.sync()
        per_step = (time.perf_counter() - tic) / args.steps
    print(f"RESULT {per_step:.6e} {solver.ps.n_fluid}")


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("case")
    p.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    p.add_argument("--warmup", type=int, default=300)
    p.add_argument("--steps", type=int, default=400)
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--set", action="append", default=[], dest="overrides")
    p.add_argument("--no-spin-wait", action="store_true",
                   help="let idle cores sleep between launches (taichi-sph run --no-spin-wait)")
    p.add_argument("--worker", action="store_true", help=argparse.SUPPRESS)
    args = p.parse_args()
    if args.worker:
        worker(args)
        return
    env = os.environ | {"TI_SKIP_VERSION_CHECK": "ON"}
    times = {t: [] for t in args.threads}
    n_fluid = 0
    for _ in range(args.repeats):
        for t in args.threads:
            cmd = [sys.executable, __file__, args.case, "--worker", "--threads", str(t),
                   "--warmup", str(args.warmup), "--steps", str(args.steps)]
            cmd += ["--no-spin-wait"] if args.no_spin_wait else []
            cmd += [f"--set={o}" for o in args.overrides]
            out = subprocess.run(cmd, env=env, capture_output=True, text=True, check=True)
            line = next(x for x in out.stdout.splitlines() if x.startswith("RESULT"))
            per_step, n_fluid = float(line.split()[1]), int(line.split()[2])
            times[t].append(per_step)
    print(f"{args.case}: {n_fluid} fluid particles, {args.steps} steps after {args.warmup}, "
          f"{args.repeats} repeats {' '.join(args.overrides)}"
          f"{' --no-spin-wait' if args.no_spin_wait else ''}")
    for t, v in times.items():
        med = statistics.median(v)
        print(f"  {t} thread(s): {1e3 * med:.2f} ms a step [{1e3 * min(v):.2f}-"
              f"{1e3 * max(v):.2f}], {n_fluid / med / 1e6:.2f} M fluid particle-steps/s")


if __name__ == "__main__":
    main()
