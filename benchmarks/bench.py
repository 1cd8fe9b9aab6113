#!/usr/bin/env python
"""Performance benchmark: our 2D dam break against PySPH's, in fluid particle-steps per second.

One command (docs/performance.md says what it measures and how to read it):

    python benchmarks/bench.py [--sizes 5000 20000 80000 320000] [--disordered-sizes 5000 20000]
                               [--threads 1 2] [--steps 200] [--warmup 50] [--repeats 3]
                               [--no-pysph] [--pysph-sizes ...] [--out benchmarks/results.json]

Two windows of our dam break (cases/dambreak.toml, dx chosen so the column holds about N
fluid particles): ``lattice``, the first steps after the release, while the particles are
still the initial lattice; ``disordered``, steps from the state at 0.6 s, when the surge has
hit the far wall and is climbing it. That state is made once per size by running the dam
break from the release, a run timed as a whole (``whole run``) and cached in
benchmarks/.cache. For each repeat, thread count, window and size it runs, each in a fresh
subprocess, first ours, then, in the lattice window, PySPH's (pysph.examples.dam_break_2d
through benchmarks/pysph_dambreak.py, in its own virtual environment benchmarks/.pysph-venv,
built on first use), so the two see the same machine load. Each run steps ``--warmup`` steps
(JIT compile, caches), then times ``--steps`` steps. Afterwards one profiled run of ours per
(window, size, threads) gives the split of a step between grid build, neighbour passes, ghosts
and update (Taichi's kernel profiler).

Throughput = n_fluid x steps / wall time of the timed steps. The table shows medians over
the repeats (min and max in the JSON), the ratio ours / PySPH of the medians, and the
flatness of our cost per particle-step from the smallest to the largest size.

Internal entry points (what the subprocesses run): ``bench.py _ours ...``,
``bench.py _generate ...``.
"""

from __future__ import annotations

import argparse
import contextlib
import datetime
import hashlib
import json
import math
import os
import platform
import re
import statistics
import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
VENV = HERE / ".pysph-venv"
PYSPH_WRAPPER = HERE / "pysph_dambreak.py"
CASE = "dambreak"
RESULT_TAG = "BENCH_RESULT "
PYSPH_SPEC = "pysph==1.0b2"

# Kernel-name prefixes of each part of our step (Taichi names a kernel's offloaded tasks
# NAME_cNN_0_kernel_K_range_for / _serial; every task of a kernel counts to its part).
PARTS = {
    "grid": ("build", "fluid_order", "permute"),
    "continuity": ("_continuity",),
    "momentum": ("_momentum",),
    "one pass": ("_rates",),  # numerics.integrator = "leapfrog": continuity + momentum
    "ghosts": ("make_ghosts",),
    "update": ("_update_density", "_update_motion", "_update_pressure", "_predict",
               "_correct"),
}
CACHE = HERE / ".cache"  # dam-break states at T_DISORDERED, made on first use
T_DISORDERED = 0.6  # s: the surge has hit the far wall and is climbing it
KERNEL_NAME = re.compile(r"^(?P<base>.+?)_c\d+_\d+_kernel_\d+_")


# --------------------------------------------------------------------------------------
# our solver, in a subprocess


def dx_for(cfg: dict, n: int) -> float:
    """dx that puts about n fluid particles in the case's column (geometry kept)."""
    geo = cfg["geometry"]
    return math.sqrt(geo["column_width"] * geo["column_height"] / n)


def part_of(kernel_base: str) -> str:
    for part, names in PARTS.items():
        if kernel_base in names:
            return part
    return "other_kernels"


def ours_worker(argv: list[str]) -> dict:
    p = argparse.ArgumentParser(prog="bench.py _ours")
    p.add_argument("--n", type=int, required=True)
    p.add_argument("--threads", type=int, required=True)
    p.add_argument("--steps", type=int, required=True)
    p.add_argument("--warmup", type=int, required=True)
    p.add_argument("--profile", action="store_true")
    p.add_argument("--window", choices=("lattice", "disordered"), default="lattice")
    p.add_argument("--set", action="append", default=[], dest="overrides")
    a = p.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    os.environ.setdefault("TI_SKIP_VERSION_CHECK", "ON")
    if a.profile:  # read by ti.init, as its kernel_profiler=True argument
        os.environ["TI_KERNEL_PROFILER"] = "1"

    import numpy as np

    from taichi_sph.case.loading import load_case
    from taichi_sph.run.awake import cores_awake, spinners_for
    from taichi_sph.run.backend import init_taichi

    base = load_case(CASE)
    dx = float(f"{dx_for(base, a.n):.6g}")
    cfg = load_case(CASE, [f"numerics.dx={dx!r}", *a.overrides])
    tic = time.perf_counter()
    arch = init_taichi("cpu", threads=a.threads, precision=cfg["numerics"]["precision"])
    import taichi as ti

    from taichi_sph.case import geometry
    from taichi_sph.sph.solver import Solver

    solver = Solver(geometry.build(cfg), cfg)
    if a.window == "disordered":
        solver.restore(dict(np.load(disordered_state(a.n, a.overrides))))
    ti.sync()
    setup_s = time.perf_counter() - tic

    tic = time.perf_counter()
    solver.step()  # compiles every kernel of a step
    ti.sync()
    first_step_s = time.perf_counter() - tic
    for _ in range(a.warmup - 1):
        solver.step()
    ti.sync()
    if a.profile:
        ti.profiler.clear_kernel_profiler_info()
    t0 = solver.t
    with cores_awake(spinners_for(a.threads, arch)):  # as taichi-sph run steps (awake.py)
        tic = time.perf_counter()
        for _ in range(a.steps):
            solver.step()
        ti.sync()
        wall = time.perf_counter() - tic
    profile = kernel_split(wall) if a.profile else None  # before to_numpy launches more

    nf = solver.ps.n_fluid
    x = solver.ps.x.to_numpy()[:nf]
    out = {
        "code": "ours", "window": a.window, "n_target": a.n, "n_fluid": nf,
        "n_boundary": solver.ps.n_boundary, "n_ghost": int(solver.ps.n_ghost[None]),
        "dx": dx, "h": solver.h, "threads": a.threads, "arch": arch,
        "precision": cfg["numerics"]["precision"], "steps": a.steps, "warmup": a.warmup,
        "wall_s": wall, "particle_steps_per_s": nf * a.steps / wall,
        "step_s": wall / a.steps, "setup_s": setup_s, "first_step_s": first_step_s,
        "jit_s": first_step_s - wall / a.steps,
        "t_start": t0, "t_end": solver.t, "dt_last": solver.dt,
        "finite": bool(np.isfinite(x).all()),
        "offline_cache": os.environ.get("TI_OFFLINE_CACHE", "") != "0",
    }
    if profile:
        out["profile"] = profile
    return out


def disordered_state(n: int, overrides=()) -> Path:
    """The cached state at T_DISORDERED of the dam break of size n (run with overrides)."""
    tag = "_" + hashlib.sha1(" ".join(overrides).encode()).hexdigest()[:8] if overrides else ""
    return CACHE / f"dambreak_{n}_t{T_DISORDERED:g}{tag}.npz"


def generate_worker(argv: list[str]) -> dict:
    """The whole run from the release to T_DISORDERED (timed: a disordered flow's real cost,
    splashes and all), its last state saved for the disordered window."""
    p = argparse.ArgumentParser(prog="bench.py _generate")
    p.add_argument("--n", type=int, required=True)
    p.add_argument("--threads", type=int, required=True)
    p.add_argument("--set", action="append", default=[], dest="overrides")
    a = p.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    import numpy as np

    from taichi_sph.case.loading import load_case
    from taichi_sph.run.backend import init_taichi

    dx = float(f"{dx_for(load_case(CASE), a.n):.6g}")
    cfg = load_case(CASE, [f"numerics.dx={dx!r}", *a.overrides])
    init_taichi("cpu", threads=a.threads, precision=cfg["numerics"]["precision"])
    import taichi as ti

    from taichi_sph.case import geometry
    from taichi_sph.sph.solver import Solver

    solver = Solver(geometry.build(cfg), cfg)
    solver.step()  # compile
    tic = time.perf_counter()
    while solver.t < T_DISORDERED:
        solver.step(dt_max=T_DISORDERED - solver.t)
    ti.sync()
    wall = time.perf_counter() - tic
    CACHE.mkdir(exist_ok=True)
    np.savez(disordered_state(a.n, a.overrides), **solver.checkpoint())
    nf = solver.ps.n_fluid
    return {"code": "ours", "window": f"whole run 0-{T_DISORDERED:g} s", "n_target": a.n,
            "n_fluid": nf, "threads": a.threads, "steps": solver.steps - 1, "wall_s": wall,
            "particle_steps_per_s": nf * (solver.steps - 1) / wall, "t_end": solver.t}


def kernel_split(wall: float) -> dict:
    """Seconds in each part of the step over the timed steps, from the kernel profiler."""
    import taichi as ti
    from taichi.lang import impl

    ti.sync()
    # the records the profiler's own tables are built from: one per launched task
    records = impl.get_runtime().prog.get_kernel_profiler_records()
    per_kernel: dict[str, float] = {}
    for r in records:
        m = KERNEL_NAME.match(r.name)
        base = m.group("base") if m else r.name
        per_kernel[base] = per_kernel.get(base, 0.0) + r.kernel_time / 1000.0  # ms -> s
    parts = {k: 0.0 for k in (*PARTS, "other_kernels")}
    for base, s in per_kernel.items():
        parts[part_of(base)] += s
    kernels = sum(parts.values())
    parts["outside_kernels"] = max(wall - kernels, 0.0)  # Python, launches, syncs
    return {"wall_s": wall, "kernel_s": kernels,
            "total_from_profiler_s": ti.profiler.get_kernel_profiler_total_time(),
            "parts_s": parts, "per_kernel_s": per_kernel,
            "fractions": {k: v / wall for k, v in parts.items()}}


# --------------------------------------------------------------------------------------
# PySPH, in its own virtual environment


def venv_python() -> Path:
    return VENV / "bin" / "python"


def pysph_ready() -> bool:
    py = venv_python()
    if not py.exists():
        return False
    r = subprocess.run([str(py), "-c", "import pysph, pysph.examples.dam_break_2d"],
                       capture_output=True, text=True)
    return r.returncode == 0


def ensure_pysph() -> str:
    """Build the PySPH environment if it is not there (about 4 minutes); its version."""
    if not pysph_ready():
        print(f"bench: building PySPH in {VENV} ({PYSPH_SPEC} from source, a few minutes)",
              flush=True)
        subprocess.run([sys.executable, "-m", "venv", str(VENV)], check=True)
        pip = [str(venv_python()), "-m", "pip", "install", "-q"]
        subprocess.run(pip + ["--upgrade", "pip", "setuptools", "wheel"], check=True)
        subprocess.run(pip + [PYSPH_SPEC], check=True)
        if not pysph_ready():
            raise SystemExit(f"bench: PySPH does not import in {VENV}; run with --no-pysph")
    r = subprocess.run([str(venv_python()), "-c", "import pysph; print(pysph.__version__)"],
                       capture_output=True, text=True, check=True)
    return r.stdout.strip()


# --------------------------------------------------------------------------------------
# the driver


def run_child(cmd: list[str], threads: int, timeout: float, log) -> dict | None:
    env = dict(os.environ, OMP_NUM_THREADS=str(threads), TI_SKIP_VERSION_CHECK="ON")
    env.pop("TI_KERNEL_PROFILER", None)
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else None
    tic = time.perf_counter()
    try:
        r = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=timeout,
                           cwd=ROOT)
    except subprocess.TimeoutExpired as err:
        log.write(f"$ {' '.join(cmd)}\nTIMEOUT after {timeout} s\n{err.stdout or ''}\n")
        print(f"    timed out after {timeout:.0f} s", flush=True)
        return None
    log.write(f"$ {' '.join(cmd)}\n[rc {r.returncode}, {time.perf_counter() - tic:.1f} s]\n"
              f"{r.stdout}\n{r.stderr}\n")
    log.flush()
    for line in reversed(r.stdout.splitlines()):
        if line.startswith(RESULT_TAG):
            result = json.loads(line[len(RESULT_TAG):])
            result["loadavg_1min_before"] = load
            result["omp_wait_policy"] = env.get("OMP_WAIT_POLICY")
            return result
    tail = (r.stderr or r.stdout).strip().splitlines()[-3:]
    print(f"    failed (rc {r.returncode}): {' | '.join(tail)}", flush=True)
    return None


def ours_cmd(n, threads, steps, warmup, window="lattice", profile=False, overrides=()):
    cmd = [sys.executable, str(Path(__file__).resolve()), "_ours", "--n", str(n),
           "--threads", str(threads), "--steps", str(steps), "--warmup", str(warmup),
           "--window", window]
    cmd += [f"--set={o}" for o in overrides]
    return cmd + (["--profile"] if profile else [])


def pysph_cmd(n, threads, steps, warmup):
    return [str(venv_python()), str(PYSPH_WRAPPER), "--n", str(n), "--steps", str(steps),
            "--warmup", str(warmup), "--threads", str(threads)]


def stats(values: list[float]) -> dict:
    if not values:
        return {"median": None, "min": None, "max": None, "n": 0}
    return {"median": statistics.median(values), "min": min(values), "max": max(values),
            "n": len(values)}


def _pick(runs, code, key):
    window, n, t = key
    return [r for r in runs if r["code"] == code and r["n_target"] == n
            and r["threads"] == t and r.get("window", "lattice") == window]


def summarize(runs: list[dict], profiles: list[dict], windows: dict, threads) -> dict:
    rows = []
    for window, sizes in windows.items():
        for t in threads:
            for n in sizes:
                key = (window, n, t)
                mine, theirs = _pick(runs, "ours", key), _pick(runs, "pysph", key)
                prof = next(iter(_pick(profiles, "ours", key)), None)
                o = stats([r["particle_steps_per_s"] for r in mine])
                s = stats([r["particle_steps_per_s"] for r in theirs])
                rows.append({
                    "window": window, "n_target": n, "threads": t,
                    "ours_n_fluid": mine[0]["n_fluid"] if mine else None,
                    "pysph_n_fluid": theirs[0]["n_fluid"] if theirs else None,
                    "ours_particle_steps_per_s": o, "pysph_particle_steps_per_s": s,
                    "ratio_ours_over_pysph": (o["median"] / s["median"]
                                              if o["median"] and s["median"] else None),
                    "ours_jit_s": stats([r["jit_s"] for r in mine]),
                    "ours_step_s": stats([r["step_s"] for r in mine]),
                    "pysph_compile_s": stats([r["compile_s"] for r in theirs
                                              if r.get("compile_s") is not None]),
                    "ours_split": prof["profile"]["fractions"] if prof else None,
                    "ours_profiled_particle_steps_per_s": (prof["particle_steps_per_s"]
                                                           if prof else None),
                })
    flat, scaling = {}, {}
    for window in windows:
        for t in threads:
            for code in ("ours", "pysph"):
                key = f"{code}_particle_steps_per_s"
                pts = [(r[f"{code}_n_fluid"], r[key]["median"]) for r in rows
                       if r["window"] == window and r["threads"] == t and r[key]["median"]]
                if len(pts) >= 2:
                    (n0, v0), (n1, v1) = min(pts), max(pts)
                    flat.setdefault(window, {}).setdefault(str(t), {})[code] = {
                        "n_small": n0, "n_large": n1,
                        "ns_per_particle_step_small": 1e9 / v0,
                        "ns_per_particle_step_large": 1e9 / v1,
                        "flatness_cost_large_over_small": v0 / v1,
                    }
        for r in rows:
            one = next((q for q in rows if q["window"] == r["window"] and q["threads"] == 1
                        and q["n_target"] == r["n_target"]), None)
            a, b = r["ours_particle_steps_per_s"]["median"], None
            if one:
                b = one["ours_particle_steps_per_s"]["median"]
            if r["window"] == window and r["threads"] > 1 and a and b:
                scaling.setdefault(window, {})[str(r["n_target"])] = a / b
    return {"rows": rows, "flatness": flat, "thread_scaling": scaling}


def fmt_m(st: dict) -> str:
    if not st or st["median"] is None:
        return "-"
    return f"{st['median'] / 1e6:.2f} [{st['min'] / 1e6:.2f}-{st['max'] / 1e6:.2f}]"


def print_table(summary: dict):
    head = (f"{'window':>10} {'N ours/pysph':>15} {'thr':>3} {'ours M p-steps/s':>20} "
            f"{'PySPH M p-steps/s':>20} {'ratio':>6} {'jit s':>5}  "
            "split: grid cont mom 1pass ghost upd other (%)")
    print("\n" + head)
    print("-" * len(head))
    for r in summary["rows"]:
        nn = f"{r['ours_n_fluid'] or '-'}/{r['pysph_n_fluid'] or '-'}"
        ratio = f"{r['ratio_ours_over_pysph']:.2f}" if r["ratio_ours_over_pysph"] else "-"
        jit = r["ours_jit_s"]["median"]
        sp = r["ours_split"]
        split = "-"
        if sp:
            other = sp["other_kernels"] + sp["outside_kernels"]
            split = " ".join(f"{100 * v:4.0f}" for v in (
                sp["grid"], sp["continuity"], sp["momentum"], sp["one pass"], sp["ghosts"],
                sp["update"], other))
        print(f"{r['window']:>10} {nn:>15} {r['threads']:>3} "
              f"{fmt_m(r['ours_particle_steps_per_s']):>20} "
              f"{fmt_m(r['pysph_particle_steps_per_s']):>20} {ratio:>6} "
              f"{jit if jit is None else f'{jit:.1f}':>5}  {split}")
    rows = summary["rows"]
    for r in rows:
        one = next((q for q in rows if q["n_target"] == r["n_target"] and q["threads"] == 1),
                   None)
        sp, s1 = r["pysph_particle_steps_per_s"]["median"], None
        if one:
            s1 = one["pysph_particle_steps_per_s"]["median"]
        if r["threads"] > 1 and sp and s1 and sp < 0.5 * s1:
            print(f"note: PySPH at {r['threads']} threads is {s1 / sp:.0f}x slower than at 1 "
                  f"(N ~ {r['n_target']}): OpenMP threads spinning on busy cores; is the "
                  "machine quiet? (OMP_WAIT_POLICY=passive avoids it, docs/performance.md)")
    for window, per_t in summary["flatness"].items():
        for t, codes in per_t.items():
            for code, f in codes.items():
                print(f"flatness ({window}, {code}, {t} thread(s)): cost per particle-step "
                      f"{f['ns_per_particle_step_small']:.0f} ns at N = {f['n_small']} -> "
                      f"{f['ns_per_particle_step_large']:.0f} ns at N = {f['n_large']}: "
                      f"x{f['flatness_cost_large_over_small']:.2f}")
    for window, per_n in summary["thread_scaling"].items():
        for n, x in per_n.items():
            print(f"threads ({window}, N ~ {n}): ours 2 / 1 threads = x{x:.2f}")
    for w in summary.get("whole_runs", []):
        print(f"whole run ({w['window']}, N = {w['n_fluid']}, {w['threads']} threads): "
              f"{w['steps']} steps in {w['wall_s']:.0f} s, "
              f"{w['particle_steps_per_s'] / 1e6:.2f} M p-steps/s")


def machine() -> dict:
    info = {"platform": platform.platform(), "python": platform.python_version(),
            "cpus": os.cpu_count(), "processor": platform.processor()}
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                info["cpu_model"] = line.split(":", 1)[1].strip()
                break
        info["loadavg_at_start"] = os.getloadavg()
    except OSError:
        pass
    try:
        from importlib.metadata import version

        info["taichi"] = version("taichi")
    except Exception:  # noqa: BLE001
        pass
    with contextlib.suppress(OSError):
        info["git_commit"] = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True
        ).stdout.strip()
    return info


def main(argv: list[str] | None = None) -> int:
    argv = sys.argv[1:] if argv is None else argv
    if argv and argv[0] in ("_ours", "_generate"):
        worker = ours_worker if argv[0] == "_ours" else generate_worker
        print(RESULT_TAG + json.dumps(worker(argv[1:])), flush=True)
        return 0
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--sizes", type=int, nargs="+", default=[5000, 20000, 80000, 320000],
                   help="target fluid particle counts of the lattice window")
    p.add_argument("--disordered-sizes", type=int, nargs="*", default=[5000, 20000],
                   help="sizes of the disordered window (the dam break at 0.6 s; each is run "
                        "from the release once, timed as a whole run, to make its state)")
    p.add_argument("--pysph-sizes", type=int, nargs="*", default=None,
                   help="lattice sizes PySPH runs at (default: all)")
    p.add_argument("--threads", type=int, nargs="+", default=[1, 2])
    p.add_argument("--steps", type=int, default=200, help="timed steps per run")
    p.add_argument("--warmup", type=int, default=50, help="untimed steps before them")
    p.add_argument("--repeats", type=int, default=3)
    p.add_argument("--no-pysph", action="store_true", help="time ours only")
    p.add_argument("--no-profile", action="store_true", help="skip the profiled runs")
    p.add_argument("--jit-cache", action="store_true",
                   help="keep Taichi's offline kernel cache on (default off, so the JIT "
                        "time is a real compile in every run)")
    p.add_argument("--timeout", type=float, default=1800.0, help="seconds per subprocess")
    p.add_argument("--out", type=Path, default=HERE / "results.json")
    p.add_argument("--set", action="append", default=[], dest="overrides", metavar="KEY=VALUE",
                   help="override a field of cases/dambreak.toml in our runs, e.g. "
                        "--set numerics.integrator='\"leapfrog\"' (repeatable)")
    a = p.parse_args(argv)
    if a.warmup < 1 or a.steps < 1 or a.repeats < 1:
        p.error("--steps, --warmup and --repeats must be >= 1")
    if not a.jit_cache:
        os.environ["TI_OFFLINE_CACHE"] = "0"
    else:
        os.environ.pop("TI_OFFLINE_CACHE", None)

    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else 0.0
    if load > 0.5:
        print(f"bench: load average {load:.1f} before the start: the machine is not quiet, "
              "numbers will be noisy", flush=True)
    pysph_version = None if a.no_pysph else ensure_pysph()
    a.out.parent.mkdir(parents=True, exist_ok=True)
    log_path = a.out.with_suffix(".log")
    result = {
        "command": " ".join([Path(sys.argv[0]).name] + sys.argv[1:]) if argv is None
        else "bench.py " + " ".join(argv),
        "date": datetime.datetime.now().isoformat(timespec="seconds"),
        "machine": machine(), "pysph_version": pysph_version,
        "settings": {"sizes": a.sizes, "disordered_sizes": a.disordered_sizes,
                     "threads": a.threads, "steps": a.steps,
                     "warmup": a.warmup, "repeats": a.repeats, "case": CASE,
                     "offline_cache": a.jit_cache, "pysph": not a.no_pysph,
                     "overrides": a.overrides},
        "runs": [], "profiles": [], "whole_runs": [],
    }
    windows = {"lattice": a.sizes, "disordered": a.disordered_sizes}
    pysph_sizes = a.sizes if a.pysph_sizes is None else a.pysph_sizes

    def save():
        result["summary"] = summarize(result["runs"], result["profiles"], windows, a.threads)
        result["summary"]["whole_runs"] = result["whole_runs"]
        a.out.write_text(json.dumps(result, indent=1) + "\n")

    with open(log_path, "w") as log:
        for n in a.disordered_sizes:  # the whole runs that make the disordered states
            t = max(a.threads)
            print(f"[whole run] release to {T_DISORDERED:g} s, N ~ {n}, {t} thread(s)",
                  flush=True)
            cmd = [sys.executable, str(Path(__file__).resolve()), "_generate", "--n", str(n),
                   "--threads", str(t), *(f"--set={o}" for o in a.overrides)]
            r = run_child(cmd, t, a.timeout, log)
            if r:
                result["whole_runs"].append(r)
                print(f"    ours : {r['steps']} steps, "
                      f"{r['particle_steps_per_s'] / 1e6:6.2f} M p-steps/s", flush=True)
        total = a.repeats * len(a.threads) * sum(len(v) for v in windows.values())
        k = 0
        for rep in range(a.repeats):
            for t in a.threads:
                for window, n in ((w, n) for w, sizes in windows.items() for n in sizes):
                    k += 1
                    print(f"[{k}/{total}] repeat {rep + 1}, {t} thread(s), {window}, N ~ {n}",
                          flush=True)
                    r = run_child(ours_cmd(n, t, a.steps, a.warmup, window,
                                           overrides=a.overrides), t, a.timeout, log)
                    if r:
                        r["repeat"] = rep
                        result["runs"].append(r)
                        print(f"    ours : {r['n_fluid']:>7} fluid, "
                              f"{r['particle_steps_per_s'] / 1e6:6.2f} M p-steps/s, "
                              f"jit {r['jit_s']:.1f} s", flush=True)
                    if not a.no_pysph and window == "lattice" and n in pysph_sizes:
                        r = run_child(pysph_cmd(n, t, a.steps, a.warmup), t, a.timeout,
                                      log)
                        if r:
                            r["repeat"] = rep
                            result["runs"].append(r)
                            print(f"    pysph: {r['n_fluid']:>7} fluid, "
                                  f"{r['particle_steps_per_s'] / 1e6:6.2f} M p-steps/s, "
                                  f"compile+setup {r['compile_s']:.1f} s", flush=True)
                    save()
        if not a.no_profile:
            for t in a.threads:
                for window, n in ((w, n) for w, sizes in windows.items() for n in sizes):
                    print(f"[profile] {t} thread(s), {window}, N ~ {n}", flush=True)
                    r = run_child(ours_cmd(n, t, a.steps, a.warmup, window, profile=True,
                                           overrides=a.overrides), t, a.timeout, log)
                    if r:
                        result["profiles"].append(r)
                    save()
    save()
    print_table(result["summary"])
    print(f"\nbench: results in {a.out}, subprocess output in {log_path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
