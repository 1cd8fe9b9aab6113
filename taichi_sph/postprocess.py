"""After a run: the analyses, the pictures, the ParaView files and the report, all made from
the run directory alone, so ``taichi-sph analyze`` can remake them on any old run."""

from __future__ import annotations

import warnings
from pathlib import Path

from .rundir import RunDir, load_summary


def post_process(run_dir, *, render: bool = True, analyze: bool = True,
                 workers: int | None = None) -> None:
    """Everything a finished (or stopped) run gets; ``analyze`` only for completed runs, as
    an unstable run's records end early. What applies follows from summary.json: the Stokes
    check, the wave train's front speed, the velocity field and the waves' energy for a
    flume without beach, the breaker and run-up analyses for a beach, the wave statistics of
    every wave run with gauges, the ring-down of a tank's standing wave, and the reflection
    analysis where the case names its gauges.
    The work over snapshots (surface profiles, frames, ParaView files) runs on ``workers``
    processes, default one per core (``workers.map_blocks``)."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    case = _case_output(run_dir)
    if analyze and summary.get("wave") and summary.get("gauges") and not summary.get("beach"):
        from .analysis.stokes import analyze_run
        from .analysis.velocity_field import analyze_velocity_field
        from .analysis.wave_energy import analyze_wave_energy
        from .analysis.wave_front import analyze_wave_front
        from .viz.energy_plot import plot_energy
        from .viz.stokes_plot import plot_stokes

        analyze_run(run_dir)
        analyze_wave_front(run_dir)
        analyze_velocity_field(run_dir)
        plot_stokes(run_dir)
        if (run_dir / "paddle.csv").exists():
            analyze_wave_energy(run_dir, workers=workers)
            plot_energy(run_dir)
    if analyze and summary.get("wave") and summary.get("beach"):
        from .analysis.breaking import analyze_breaking
        from .analysis.runup import analyze_runup
        from .viz.runup_plot import plot_runup
        from .viz.surf_figures import breaker_figures

        analyze_breaking(run_dir, workers=workers)
        analyze_runup(run_dir)
        breaker_figures(run_dir)
        plot_runup(run_dir)
    if analyze and summary.get("standing_wave") and summary.get("gauges"):
        from .analysis.standing_wave import analyze_standing_wave

        analyze_standing_wave(run_dir)
    if analyze and summary.get("wave") and summary.get("gauges"):
        from .analysis.wave_statistics import analyze_wave_statistics

        analyze_wave_statistics(run_dir)
        _reflection(run_dir)
    if render and case.get("render", True):
        from .viz.frames import render_run

        render_run(run_dir, fps=case.get("fps", 10), workers=workers)
        if analyze and summary.get("beach"):
            from .viz.surf_figures import surf_zone_frames

            surf_zone_frames(run_dir, workers=workers)
    if case.get("vtk", True):
        from .viz.paraview import write_vtk

        write_vtk(run_dir, workers=workers)
    from .viz.html_report import write_report

    write_report(run_dir)


def _reflection(run_dir: Path) -> None:
    """The reflection analysis and reflection.png where the case names reflection gauges; a
    refused analysis (a singular gauge spacing, an unknown gauge) leaves its one-line reason
    in summary.json's ``reflection.error`` instead of stopping the other outputs."""
    from .analysis.reflection import analyze_reflection, reflection_gauges
    from .viz.reflection_plot import plot_reflection

    try:
        block = analyze_reflection(run_dir)
    except ValueError as err:
        names = reflection_gauges(run_dir, load_summary(run_dir))
        RunDir(run_dir).update_summary(reflection={"gauges": names, "error": str(err)})
        warnings.warn(f"reflection analysis refused: {err}", stacklevel=2)
        return
    if block:
        plot_reflection(run_dir)


def _case_output(run_dir: Path) -> dict:
    """The [output] section of the run's case.toml (empty if there is none)."""
    path = run_dir / "case.toml"
    return RunDir(run_dir).read_case().get("output", {}) if path.exists() else {}
