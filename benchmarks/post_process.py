#!/usr/bin/env python
"""Time the post-processing of a finished run, stage by stage (docs/performance.md).

    python benchmarks/post_process.py RUN_DIR [--workers 1 2] [--repeats 3] [--no-vtk]

RUN_DIR is a completed run directory (e.g. from ``taichi-sph run case2``). For each repeat
and worker count its inputs (case.toml, summary.json, gauges.csv, paddle.csv, snapshots/) are
copied to a scratch directory beside it, so the run itself is not touched, and
``post_process`` runs there in a fresh subprocess, with each stage clocked: the analyses
(breaking, run-up, Stokes, wave statistics, reflection, ...), the whole-flume frames and GIF,
the surf-zone frames and GIF, the ParaView files and the report. Prints the medians per stage
and the whole; the import of the package is not counted. ``PYTHONPATH=CHECKOUT`` times another
checkout's code (one from before ``workers`` existed runs in one process).
"""

from __future__ import annotations

import argparse
import json
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

INPUTS = ("case.toml", "summary.json", "gauges.csv", "paddle.csv", "snapshots")
RESULT_TAG = "POST_RESULT "

# (module, function) of each clocked stage, as post_process calls them
STAGES = {
    "breaking": ("taichi_sph.analysis.breaking", "analyze_breaking"),
    "run-up": ("taichi_sph.analysis.runup", "analyze_runup"),
    "breaker figures": ("taichi_sph.viz.surf_figures", "breaker_figures"),
    "stokes": ("taichi_sph.analysis.stokes", "analyze_run"),
    "velocity field": ("taichi_sph.analysis.velocity_field", "analyze_velocity_field"),
    "wave statistics": ("taichi_sph.analysis.wave_statistics", "analyze_wave_statistics"),
    "reflection": ("taichi_sph.postprocess", "_reflection"),
    "frames + GIF": ("taichi_sph.viz.frames", "render_run"),
    "surf frames + GIF": ("taichi_sph.viz.surf_figures", "surf_zone_frames"),
    "ParaView": ("taichi_sph.viz.paraview", "write_vtk"),
    "report": ("taichi_sph.viz.html_report", "write_report"),
}


def _child(run_dir: str, workers: int, vtk: bool) -> None:
    """One clocked post_process (the subprocess's job); prints the stage times as JSON."""
    import importlib
    import inspect

    import taichi_sph.postprocess as pp

    clocks: dict[str, float] = {}
    for stage, (mod, name) in STAGES.items():
        module = importlib.import_module(mod)
        fn = getattr(module, name)

        def clocked(*args, _fn=fn, _stage=stage, **kwargs):
            if _stage in clocks and _stage == "frames + GIF":  # the surf frames call it too
                return _fn(*args, **kwargs)
            t0 = time.perf_counter()
            try:
                return _fn(*args, **kwargs)
            finally:
                clocks[_stage] = clocks.get(_stage, 0.0) + time.perf_counter() - t0

        setattr(module, name, clocked)
    if not vtk:
        from taichi_sph.rundir import RunDir

        rd = RunDir(run_dir)
        case = rd.read_case()
        case.setdefault("output", {})["vtk"] = False
        rd.write_case(case)
    # the code before the workers existed runs in one process
    kwargs = {"workers": workers} if "workers" in inspect.signature(pp.post_process).parameters \
        else {}
    t0 = time.perf_counter()
    pp.post_process(run_dir, **kwargs)
    clocks["whole"] = time.perf_counter() - t0
    print(RESULT_TAG + json.dumps(clocks), flush=True)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("run_dir")
    ap.add_argument("--workers", type=int, nargs="+", default=[1, 2])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--no-vtk", action="store_true", help="leave out the ParaView files")
    args = ap.parse_args(argv)
    src = Path(args.run_dir).resolve()
    missing = [n for n in INPUTS[:2] + ("snapshots",) if not (src / n).exists()]
    if missing:
        print(f"post_process.py: {src} lacks {', '.join(missing)}", file=sys.stderr)
        return 2
    results: dict[int, list[dict]] = {w: [] for w in args.workers}
    for rep in range(args.repeats):
        for w in args.workers:
            with tempfile.TemporaryDirectory(prefix=".post-bench-", dir=src.parent) as tmp:
                dst = Path(tmp) / src.name
                dst.mkdir()
                for name in INPUTS:
                    p = src / name
                    if p.is_dir():
                        shutil.copytree(p, dst / name)
                    elif p.exists():
                        shutil.copy2(p, dst / name)
                out = subprocess.run([sys.executable, __file__, "_child", str(dst), str(w),
                                      "0" if args.no_vtk else "1"],
                                     capture_output=True, text=True, check=False)
            lines = [ln for ln in out.stdout.splitlines() if ln.startswith(RESULT_TAG)]
            if out.returncode or not lines:
                print(out.stdout[-2000:], out.stderr[-4000:], file=sys.stderr)
                return 1
            clocks = json.loads(lines[-1][len(RESULT_TAG):])
            results[w].append(clocks)
            print(f"repeat {rep + 1}, {w} worker(s): whole {clocks['whole']:.1f} s", flush=True)
    stages = [s for s in [*STAGES, "whole"] if any(s in r for rs in results.values() for r in rs)]
    print(f"\nmedians of {args.repeats} [s], {src}")
    print(f"{'stage':<20}" + "".join(f"{f'{w} worker(s)':>14}" for w in args.workers))
    for s in stages:
        row = [statistics.median(r.get(s, 0.0) for r in results[w]) for w in args.workers]
        print(f"{s:<20}" + "".join(f"{v:>14.1f}" for v in row))
    return 0


if __name__ == "__main__":
    if len(sys.argv) > 1 and sys.argv[1] == "_child":
        _child(sys.argv[2], int(sys.argv[3]), sys.argv[4] == "1")
    else:
        sys.exit(main())
