"""PySPH's own 2D dam break (pysph.examples.dam_break_2d, WCSPH), timed for benchmarks/bench.py.

Run by the Python of benchmarks/.pysph-venv (PySPH is not a dependency of taichi_sph):

    .pysph-venv/bin/python benchmarks/pysph_dambreak.py --n 5000 --steps 200 --warmup 50 \
        --threads 2

It runs the example unchanged except for two things:

* resolution: the example's ``--dx`` moves only the lattice; its particles keep the module's
  h = 1.3 x 0.03 and m = rho0 x 0.03^2 (PySPH 1.0b2). Here every particle gets
  h = hdx dx (hdx = 1.3, the example's) and m = rho0 dx^2 for the dx asked.
  dx = 1/k with k an integer, because ``get_2d_block`` spaces its int(1/dx) + 1 columns
  evenly over the 1 m column: any other dx gives a lattice spacing that is not dx.
* timing: ``--max-steps`` = warmup + steps, no output files, and a post-step callback that
  reads time.perf_counter() after step ``warmup`` and after the last step, so the compile
  (inside setup, ~20 s cold), the first acceleration and the warm-up are all excluded.

OpenMP is on (the example's ``--openmp``); the thread count is OMP_NUM_THREADS (bench.py sets
it). Prints one line ``BENCH_RESULT {json}``, the same fields as bench.py's runs of ours.
"""

import argparse
import json
import math
import os
import shutil
import sys
import tempfile
import time

import numpy as np
from compyle.config import get_config
from pysph.examples import dam_break_2d as example
from pysph.tools.geometry import get_2d_block

RESULT_TAG = "BENCH_RESULT "


def lattice_k(n_target: int) -> int:
    """k such that dx = 1/k puts the closest count to n_target in the example's column."""
    w, hgt = example.fluid_column_width, example.fluid_column_height

    def count(k):
        return len(get_2d_block(dx=w / k, length=w, height=hgt)[0])

    k0 = int(math.sqrt(n_target * w / hgt))  # n ~ (k + 1)(k hgt / w + 1)
    return min(range(max(2, k0 - 3), k0 + 4), key=lambda k: abs(count(k) - n_target))


def check_spacing(dx: float):
    """The example's column lattice really has spacing dx (see the module docstring)."""
    x, y = get_2d_block(dx=dx, length=example.fluid_column_width,
                        height=example.fluid_column_height)
    for c in (x, y):
        step = np.diff(np.unique(np.round(c / dx, 6)))
        if not np.allclose(step, 1.0, atol=1e-6):
            raise SystemExit(f"pysph_dambreak: lattice spacing is not dx = {dx}")


class TimedDamBreak(example.DamBreak2D):
    def __init__(self, warmup: int, steps: int, **kw):
        super().__init__(**kw)
        self.bench_warmup, self.bench_steps = warmup, steps
        self.bench_marks = {}

    def create_particles(self):
        fluid, boundary = super().create_particles()
        h, m = self.hdx * self.dx, example.ro * self.dx**2
        for pa in (fluid, boundary):
            pa.h[:] = h
            pa.m[:] = m
        self.bench_counts = {"n_fluid": fluid.get_number_of_particles(),
                             "n_boundary": boundary.get_number_of_particles(),
                             "h": h, "m": m}
        return [fluid, boundary]

    def post_step(self, solver):
        done = solver.count + 1  # the solver counts this step after its post-step callbacks
        if done == self.bench_warmup:
            self.bench_marks["start"] = (time.perf_counter(), solver.t + solver.dt)
        elif done == self.bench_warmup + self.bench_steps:
            self.bench_marks["end"] = (time.perf_counter(), solver.t + solver.dt)
            self.bench_marks["dt_last"] = solver.dt


def main():
    p = argparse.ArgumentParser()
    p.add_argument("--n", type=int, required=True, help="target fluid particle count")
    p.add_argument("--steps", type=int, required=True)
    p.add_argument("--warmup", type=int, required=True)
    p.add_argument("--threads", type=int, default=int(os.environ.get("OMP_NUM_THREADS", 1)))
    p.add_argument("--workdir", default=None, help="PySPH's output folder (default: a "
                   "temporary one, removed afterwards)")
    a = p.parse_args()
    os.environ["OMP_NUM_THREADS"] = str(a.threads)
    k = lattice_k(a.n)
    dx = example.fluid_column_width / k
    check_spacing(dx)
    tmp = a.workdir and os.path.join(a.workdir, f"n{a.n}_t{a.threads}_{os.getpid()}")
    out = tmp or tempfile.mkdtemp(prefix="pysph_dambreak_")
    app = TimedDamBreak(a.warmup, a.steps, fname="dam_break_2d")
    argv = ["--openmp", "--disable-output", "-q", "-d", out, "--dx", repr(dx),
            "--hdx", "1.3", "--max-steps", str(a.warmup + a.steps)]
    try:
        tic = time.perf_counter()
        app.setup(argv)  # parse, build particles, generate and compile the Cython code
        setup_s = time.perf_counter() - tic
        tic = time.perf_counter()
        app.solve()
        solve_s = time.perf_counter() - tic
    finally:
        if not tmp:
            shutil.rmtree(out, ignore_errors=True)
    marks = app.bench_marks
    if "end" not in marks:
        raise SystemExit(f"pysph_dambreak: stopped after {app.solver.count} steps, before "
                         f"{a.warmup + a.steps} (t = {app.solver.t:.4g} s, tf reached?)")
    wall = marks["end"][0] - marks["start"][0]
    fluid = app.particles[0]
    nf = app.bench_counts["n_fluid"]
    result = {
        "code": "pysph", "n_target": a.n, "n_fluid": nf,
        "n_boundary": app.bench_counts["n_boundary"], "dx": dx, "h": app.bench_counts["h"],
        "m": app.bench_counts["m"], "threads": a.threads, "steps": a.steps,
        "warmup": a.warmup, "wall_s": wall, "particle_steps_per_s": nf * a.steps / wall,
        "step_s": wall / a.steps, "setup_s": setup_s, "compile_s": setup_s,
        "solve_s": solve_s, "t_start": marks["start"][1], "t_end": marks["end"][1],
        "dt_last": marks["dt_last"],
        "finite": bool(np.isfinite(fluid.x).all() and np.isfinite(fluid.y).all()),
        "h_range": [float(fluid.h.min()), float(fluid.h.max())],
        "kernel": type(app.solver.kernel).__name__,
        "integrator": type(app.solver.integrator).__name__,
        "openmp": bool(get_config().use_openmp),
        "omp_num_threads": os.environ.get("OMP_NUM_THREADS"),
    }
    print(RESULT_TAG + json.dumps(result), flush=True)


if __name__ == "__main__":
    sys.exit(main())
