"""taichi_sph: a 2D weakly-compressible SPH numerical wave flume in Taichi.

The command line (``taichi-sph``) is one way in; this module is the other, for scripted
studies and notebooks::

    import taichi_sph as ts

    cfg = ts.load_case("case2", {"numerics.dx": 0.02, "case.t_end": 4.0})
    run = ts.simulate(cfg, "renders/case2_coarse")   # runs, then analyses, draws, reports
    run.read_summary()["breaker"]["incipient"]["gamma_b"]
    snap = run.snapshot(-1)                           # {"t", "pos", "vel", "rho", "p", "kind"}
    t, names, eta = run.gauges()

    old = ts.open_run("renders/case2")                # any run directory, old or new
    ts.analyze(old)                                   # redo its analysis and figures

Everything a run produces is in its run directory (docs/run_directory.md); ``open_run``
reads it as numpy arrays and dicts, and the analyses (``taichi_sph.analysis``) and pictures
(``taichi_sph.viz``) take its path.
"""

from __future__ import annotations

from pathlib import Path

from .rundir import RunDir

__all__ = ["load_case", "simulate", "open_run", "analyze", "RunDir"]


def load_case(case: str, overrides: dict | list = ()) -> dict:
    """A built-in case name or a TOML file, with overrides (``{"section.key": value}`` or
    ``["section.key=value", ...]``), validated; raises ``CaseError`` naming a bad field."""
    from .case.loading import load_case as load

    if isinstance(overrides, dict):
        overrides = [f"{k}={v!r}" for k, v in overrides.items()]
    return load(case, list(overrides))


def simulate(cfg: dict, out=None, *, arch: str = "cpu", threads: int | None = None,
             render: bool = True, resume: bool = False, progress: bool = False) -> RunDir:
    """Run a loaded case into run directory ``out`` (default ``renders/<case>``), then its
    analysis, pictures and report, as ``taichi-sph run`` does; returns the run directory.
    Taichi is started on ``arch`` the first time."""
    from .postprocess import post_process
    from .run.backend import ensure_taichi
    from .run.loop import default_out, run_case

    out = Path(out) if out is not None else default_out(cfg)
    ensure_taichi(arch, threads, cfg["numerics"]["precision"])
    summary = run_case(cfg, out, resume=resume, progress=progress)
    post_process(out, render=render, analyze=summary["status"] == "completed")
    return RunDir(out)


def open_run(path) -> RunDir:
    """A run directory, to read: ``read_summary()``, ``read_case()``, ``snapshot(i)``,
    ``gauges()``."""
    run = RunDir(path)
    if not run.summary_path.exists():
        raise FileNotFoundError(f"{path} is not a run directory (no summary.json)")
    return run


def analyze(run: RunDir | str | Path, render: bool = False) -> dict:
    """Redo a run's analysis, figures and report (and its frames if ``render``); returns the
    updated summary."""
    from .postprocess import post_process

    run = RunDir(run.path if isinstance(run, RunDir) else run)
    post_process(run.path, render=render)
    return run.read_summary()
