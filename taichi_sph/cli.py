"""The command line: ``taichi-sph run | info | render | analyze | sweep | compare``."""

import argparse
import sys
from pathlib import Path

from .case.loading import load_case
from .case.schema import CaseError
from .run.backend import ARCHES, BackendError


def _case_args(p):
    p.add_argument("case", help="built-in case name (cases/NAME.toml) or path to a TOML file")
    p.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                   help="override a case field, e.g. --set numerics.alpha=0.05 (repeatable)")
    p.add_argument("--dx", type=float, help="particle spacing [m] (numerics.dx)")
    p.add_argument("--t-end", type=float, help="simulated time [s] (case.t_end)")
    p.add_argument("--snapshot-every", type=float, help="snapshot interval [s]")


def _backend_args(p):
    p.add_argument("--arch", choices=ARCHES, default="cpu", help="Taichi backend (default cpu)")
    p.add_argument("--threads", type=int,
                   help="CPU threads, and processes of the post-processing (default: all cores)")


def _workers_arg(p):
    p.add_argument("--workers", type=int, help="processes (default: one per core)")


def _load(args):
    overrides = list(args.overrides)
    for flag, key in (("dx", "numerics.dx"), ("t_end", "case.t_end"),
                      ("snapshot_every", "case.snapshot_every")):
        if getattr(args, flag) is not None:
            overrides.append(f"{key}={getattr(args, flag)!r}")
    return load_case(args.case, overrides)


def cmd_run(args):
    from .postprocess import post_process
    from .run.backend import init_taichi
    from .run.loop import default_out, run_case
    from .run.preflight import print_preflight

    cfg = _load(args)
    out = Path(args.out) if args.out else default_out(cfg)
    arch = init_taichi(args.arch, args.threads, cfg["numerics"]["precision"])
    print_preflight(cfg, arch=arch, measure=False)
    summary = run_case(cfg, out, resume=args.resume, progress=False if args.quiet else None,
                       spin_wait=not args.no_spin_wait)
    post_process(out, render=not args.no_render, analyze=summary["status"] == "completed",
                 workers=args.threads)
    print(f"{summary['status']}: {summary['steps']} steps to t = {summary['t']:.3f} s in "
          f"{summary['wall_seconds']:.1f} s ({summary['particle_steps_per_second'] / 1e6:.2f} M "
          f"particle-steps/s); run directory {out}")
    return {"completed": 0, "interrupted": 130}.get(summary["status"], 1)


def cmd_info(args):
    from .run.backend import init_taichi
    from .run.preflight import print_preflight

    cfg = _load(args)
    arch = init_taichi(args.arch, args.threads, cfg["numerics"]["precision"])
    print_preflight(cfg, arch=arch, measure=not args.no_measure)
    return 0


def cmd_render(args):
    from .viz.frames import render_run

    result = render_run(args.run_dir, zoom=args.zoom, fps=args.fps, width=args.width,
                        every=args.every, vmax=args.vmax, workers=args.workers)
    print(f"{len(result['frames'])} frames and {result['gif']} "
          f"(|u| scale 0-{result['vmax']:g} m/s)")
    return 0


def cmd_analyze(args):
    from .postprocess import post_process

    run_dir = Path(args.run_dir)
    post_process(run_dir, render=False, workers=args.workers)
    print(f"analysis written to {run_dir / 'summary.json'}")
    return 0


def cmd_sweep(args):
    import os

    from .sweep import conditions, parse_grid, run_sweep

    common = [f"numerics.dx={args.dx!r}"] if args.dx else []
    common += [f"case.t_end={args.t_end!r}"] if args.t_end else []
    conds = conditions(args.cases, parse_grid(args.grid), args.base, common)
    if not conds:
        raise CaseError("sweep: name cases or give a --grid")
    jobs = args.jobs or os.cpu_count() or 1
    results = run_sweep(conds, Path(args.out), jobs, scheduler=args.scheduler)
    for r in results:
        print(f"  {r['name']}: {r['status']}{' (already done)' if r.get('skipped') else ''}")
    print(f"table: {Path(args.out) / 'breakers.csv'}")
    return 0 if all(r["status"] == "completed" for r in results) else 1


def cmd_compare(args):
    from .compare import compare_runs

    table = compare_runs([Path(d) for d in args.run_dirs], Path(args.out))
    print(f"table: {table}; figure: {table.with_suffix('.png')}")
    return 0


def build_parser():
    parser = argparse.ArgumentParser(prog="taichi-sph", description=__doc__)
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("run", help="run a case into a run directory")
    _case_args(p)
    _backend_args(p)
    p.add_argument("--out", help="run directory (default renders/<case>)")
    p.add_argument("--no-render", action="store_true", help="skip frames and GIF")
    p.add_argument("--resume", action="store_true", help="continue from the last checkpoint")
    p.add_argument("--quiet", action="store_true", help="no progress output")
    p.add_argument("--no-spin-wait", action="store_true",
                   help="let idle cores sleep between kernel launches (less power, slower "
                        "on 2+ CPU threads; docs/performance.md)")
    p.set_defaults(func=cmd_run)
    p = sub.add_parser("info", help="pre-flight report of a case")
    _case_args(p)
    _backend_args(p)
    p.add_argument("--no-measure", action="store_true", help="skip the measured warm-up")
    p.set_defaults(func=cmd_info)
    p = sub.add_parser("render", help="frames and GIF from a run directory")
    p.add_argument("run_dir")
    p.add_argument("--zoom", type=float, nargs=4, metavar=("X0", "X1", "Y0", "Y1"))
    p.add_argument("--fps", type=int, default=10)
    p.add_argument("--width", type=int, default=960)
    p.add_argument("--every", type=int, default=1, help="use every n-th snapshot")
    p.add_argument("--vmax", type=float, help="top of the |u| colour scale [m/s]")
    _workers_arg(p)
    p.set_defaults(func=cmd_render)
    p = sub.add_parser("sweep", help="run many beach cases and gather their breaker indices")
    p.add_argument("cases", nargs="*", help="cases run as they are (e.g. case1 case2 case3)")
    p.add_argument("--grid", nargs="*", default=[], metavar="KEY=V1,V2",
                   help="values to combine on the base case, e.g. wave.H0=0.06,0.08 "
                        "geometry.beach_slope=0.1,0.2")
    p.add_argument("--base", default="case1", help="case the grid is applied to")
    p.add_argument("--dx", type=float, help="particle spacing for every run")
    p.add_argument("--t-end", type=float, help="simulated time for every run")
    p.add_argument("--jobs", type=int, help="runs at once (default: one per core)")
    p.add_argument("--out", default="renders/sweep", help="directory of the sweep")
    p.add_argument("--scheduler", help="Dask scheduler address (tcp://host:port) to run on")
    p.set_defaults(func=cmd_sweep)
    p = sub.add_parser("analyze", help="rerun the analysis of a run directory")
    p.add_argument("run_dir")
    _workers_arg(p)
    p.set_defaults(func=cmd_analyze)
    p = sub.add_parser("compare", help="Stokes-check results of flume runs side by side")
    p.add_argument("run_dirs", nargs="+", metavar="RUN_DIR")
    p.add_argument("--out", default="renders/compare", help="where comparison.csv/png go")
    p.set_defaults(func=cmd_compare)
    return parser


def main(argv=None):
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except (CaseError, BackendError) as err:
        print(f"taichi-sph: error: {err}", file=sys.stderr)
        return 2
    except FileNotFoundError as err:
        print(f"taichi-sph: error: {err.strerror}: {err.filename}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
