"""Running a case: build it, step the solver, and write the run directory as it goes.

One code path runs every case. The loop lands exactly on snapshot and gauge times (the step
is shortened to reach them), checks the run's health every few steps, writes a checkpoint at
an interval and on Ctrl-C or SIGTERM, and can resume from that checkpoint bit for bit.
"""

from __future__ import annotations

import signal
import sys
import time
from pathlib import Path

import numpy as np

from . import geometry
from .checks import paddle_travel, wave_height
from .gauges import GaugeWriter
from .progress import Progress
from .rundir import RunDir
from .wave_theory import wavelength, wavenumber

HEALTH_EVERY = 20  # steps between health checks
WARMUP_STEPS = 25  # steps compiled and warmed up before the run-time estimate is measured
DENSITY_RANGE = (0.7, 1.3)  # rho / rho0 allowed, as DualSPHysics' RhopOut limits


class Unstable(RuntimeError):
    """The run went unstable; the message says which check failed, where and when."""


def make_wavemaker(cfg: dict):
    if cfg["case"]["geometry"] != "flume":
        return None
    from .wavemaker import PistonWavemaker

    w = cfg["wave"]
    return PistonWavemaker(wave_height(cfg), w["T"], cfg["geometry"]["water_depth"],
                           ramp_periods=w["ramp_periods"], order=w["order"])


def build_setup(cfg: dict):
    motion = make_wavemaker(cfg)
    travel = paddle_travel(cfg) if motion else 0.0
    return geometry.build(cfg, paddle_travel=travel), motion


def wave_info(cfg: dict, motion) -> dict | None:
    if motion is None:
        return None
    w, d = cfg["wave"], cfg["geometry"]["water_depth"]
    return {"H": motion.H, "H0": w["H0"] or None, "T": w["T"], "d": d,
            "k": wavenumber(w["T"], d), "L": wavelength(w["T"], d), "stroke": motion.stroke,
            "m1": motion.m1, "order": w["order"], "ramp_periods": w["ramp_periods"]}


def health(solver, setup, t: float) -> str | None:
    """None if the fluid is healthy, else what failed, where and when."""
    st = solver.ps
    nf = st.n_fluid
    x = st.x.to_numpy()[:nf]
    u = st.u.to_numpy()[:nf]
    rho = st.rho.to_numpy()[:nf]
    bad = ~(np.isfinite(x).all(1) & np.isfinite(u).all(1) & np.isfinite(rho))
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        return f"NaN or infinite value at t = {t:.4f} s in fluid particle {i} (near x = {x[i]})"
    ratio = rho / solver.rho0
    out = (ratio < DENSITY_RANGE[0]) | (ratio > DENSITY_RANGE[1])
    if out.any():
        i = int(np.flatnonzero(out)[0])
        return (f"density {rho[i]:.1f} kg/m^3 outside {DENSITY_RANGE[0]}-{DENSITY_RANGE[1]} "
                f"rho0 at t = {t:.4f} s, fluid particle {i} at x = {x[i].round(4).tolist()}")
    lost = lost_particles(x, setup)
    if lost.any():
        i = int(np.flatnonzero(lost)[0])
        return (f"{int(lost.sum())} fluid particle(s) left the domain by t = {t:.4f} s "
                f"(particle {i} at x = {x[i].round(4).tolist()})")
    most = solver.grid.most_neighbours[None]
    if most > solver.grid.max_neighbours:
        return (f"a fluid particle had {most} neighbours (room for "
                f"{solver.grid.max_neighbours}) at t = {t:.4f} s: particles are clumping")
    i = solver.walls.first_crossing()
    if i >= 0:
        return (f"fluid particle {i} crossed a wall by t = {t:.4f} s, at x = "
                f"{x[i].round(4).tolist()}")
    return None


def lost_particles(x: np.ndarray, setup) -> np.ndarray:
    x0, x1, y0, y1 = setup.domain
    return ~((x[:, 0] > x0) & (x[:, 0] < x1) & (x[:, 1] > y0) & (x[:, 1] < y1))


class _StopFlag:
    """Ctrl-C and SIGTERM finish the current step, then checkpoint and stop."""

    def __init__(self):
        self.raised = None

    def __enter__(self):
        self.old = {s: signal.signal(s, self._handler) for s in (signal.SIGINT, signal.SIGTERM)}
        return self

    def _handler(self, signum, frame):
        self.raised = signal.Signals(signum).name

    def __exit__(self, *exc):
        for s, h in self.old.items():
            signal.signal(s, h)


def run_case(cfg: dict, out: Path, *, resume: bool = False, render: bool = True,
             progress: bool | None = None, stop_after_steps: int | None = None) -> dict:
    """Run a validated case into run directory ``out``; return its summary."""
    from .solver import Solver

    rd = RunDir(out)
    setup, motion = build_setup(cfg)
    solver = Solver(setup, cfg, motion)
    c, out_cfg = cfg["case"], cfg["output"]
    names = [f"g{i + 1}" for i in range(len(cfg["gauges"]["x"]))]
    fluid_mass0 = float(solver.ps.m.to_numpy()[:solver.ps.n_fluid].sum())
    if resume and rd.checkpoint.exists():
        summary, counters = _restore(rd, solver)
    else:
        rd.create()
        rd.write_case(cfg)
        summary = _initial_summary(cfg, setup, solver, motion, names)
        counters = {"snapshot": 0, "gauge": 0, "wall_seconds": 0.0}
        rd.write_summary(summary)
    gauges = None
    if names:
        gauges = GaugeWriter(rd.gauges, names, cfg["gauges"]["x"], setup.still_water_level,
                             solver.dx, solver.h, append=counters["gauge"] > 0)
    every_snap, every_gauge = c["snapshot_every"], cfg["gauges"]["every"]
    next_checkpoint = solver.t + out_cfg["checkpoint_every"]
    bar = Progress(c["t_end"], solver.t, enabled=progress)
    status, message = "completed", None
    start_steps = solver.steps
    with _StopFlag() as stop:
        while True:
            t_snap = counters["snapshot"] * every_snap
            if solver.t >= t_snap - 1e-9 * every_snap:
                summary["snapshots"].append({"index": counters["snapshot"], "t": solver.t,
                                             "file": rd.write_snapshot(counters["snapshot"],
                                                                       solver.t, solver.state())})
                counters["snapshot"] += 1
                t_snap = counters["snapshot"] * every_snap
            t_gauge = counters["gauge"] * every_gauge
            if gauges and solver.t >= t_gauge - 1e-9 * every_gauge:
                gauges.sample(solver.t, solver.ps.x.to_numpy()[:solver.ps.n_fluid])
                counters["gauge"] += 1
                t_gauge = counters["gauge"] * every_gauge
            if solver.t >= c["t_end"] - 1e-9 * every_snap:
                break
            if stop.raised or (stop_after_steps and solver.steps - start_steps >= stop_after_steps):
                status = "interrupted"
                message = f"stopped by {stop.raised or 'request'} at t = {solver.t:.4f} s"
                break
            if solver.t >= next_checkpoint:
                _checkpoint(rd, solver, summary, counters)
                next_checkpoint += out_cfg["checkpoint_every"]
            targets = [t_snap, c["t_end"]] + ([t_gauge] if gauges else [])
            tic = time.perf_counter()
            solver.step(dt_max=min(targets) - solver.t)
            counters["wall_seconds"] += time.perf_counter() - tic
            bar.update(solver.t, solver.steps, solver.dt, solver.ps.n_fluid,
                       counters["wall_seconds"])
            if solver.steps - start_steps == WARMUP_STEPS:
                tic_estimate = time.perf_counter()
            elif solver.steps - start_steps == 2 * WARMUP_STEPS:
                per_step = (time.perf_counter() - tic_estimate) / WARMUP_STEPS
                print(f"  measured {1e3 * per_step:.2f} ms per step: about "
                      f"{per_step * (c['t_end'] - solver.t) / solver.dt / 60:.1f} min to go",
                      file=sys.stderr, flush=True)
            if solver.steps % HEALTH_EVERY == 0:
                message = health(solver, setup, solver.t)
                if message:
                    status = "unstable"
                    summary["snapshots"].append({
                        "index": counters["snapshot"], "t": solver.t,
                        "file": rd.write_snapshot(counters["snapshot"], solver.t,
                                                  solver.state())})
                    counters["snapshot"] += 1
                    break
    bar.close()
    _checkpoint(rd, solver, summary, counters)
    x = solver.ps.x.to_numpy()[:solver.ps.n_fluid]
    lost = lost_particles(x, setup)
    m = solver.ps.m.to_numpy()[:solver.ps.n_fluid]
    rho = solver.ps.rho.to_numpy()[:solver.ps.n_fluid]
    summary.update({
        "steps": solver.steps, "t": solver.t, "wall_seconds": counters["wall_seconds"],
        "particle_steps_per_second": solver.ps.n_fluid * solver.steps
        / max(counters["wall_seconds"], 1e-9),
        "mass_error": float(m[~lost].sum()) / fluid_mass0 - 1.0,
        "volume_error": float((m / rho).sum() / (m / solver.hydrostatic_density(
            setup.fluid_pos)).sum() - 1.0),
        "fluid_particles_lost": int(lost.sum()), "status": status})
    if message:
        summary["message"] = message
    rd.write_summary(summary)
    if status != "completed":
        print(f"taichi-sph: run {status}: {message}; outputs kept in {out}", file=sys.stderr)
    post_process(out, cfg, render=render, analyze=status == "completed")
    return rd.read_summary()


def post_process(out: Path, cfg: dict, render: bool = True, analyze: bool = True):
    """Analysis, rendering, ParaView files and the report: they read only the run directory."""
    flume = cfg["case"]["geometry"] == "flume"
    if analyze and flume and cfg["gauges"]["x"] and cfg["geometry"]["beach_slope"] == 0:
        from .stokes_check import analyze_run

        analyze_run(out)
    if analyze and flume and cfg["geometry"]["beach_slope"] > 0:
        from .breaker import analyze_breaking

        breaker_figures(out, cfg, analyze_breaking(out))
    if render and cfg["output"]["render"]:
        from .render import render_run

        render_run(out, fps=cfg["output"]["fps"])
    if cfg["output"]["vtk"]:
        from .vtk_output import write_vtk

        write_vtk(out)
    from .report import write_report

    write_report(out)


def breaker_figures(out: Path, cfg: dict, breaker: dict):
    """Free-surface profiles at successive times around breaking (the paper's Figs. 5-7) and
    the velocity vectors of the advancing breaker (Fig. 8)."""
    from .render import plot_profiles, plot_velocity_vectors

    b = breaker[breaker["figures_use"]]
    if b.get("x_b") is None:
        b = breaker["max_height"]
    if b.get("x_b") is None:
        return
    T, d = cfg["wave"]["T"], cfg["geometry"]["water_depth"]
    geo = cfg["geometry"]
    shore = geo["beach_toe"] + d / geo["beach_slope"]
    times = b["t_b"] + T * np.array([-0.5, -0.25, 0.0, 0.125, 0.25, 0.375, 0.5])
    plot_profiles(out, times.tolist(), out / "profiles.png",
                  x_range=(geo["beach_toe"] - 0.5, shore + 0.3))
    plot_velocity_vectors(out, b["t_b"] + T / 8, out / "vectors.png",
                          zoom=(b["x_b"] - 0.4, b["x_b"] + 0.5, d - 0.25, d + 0.2))


def _initial_summary(cfg, setup, solver, motion, names) -> dict:
    x0, x1, y0, y1 = setup.domain
    return {
        "case": cfg["case"]["name"], "description": cfg["case"]["description"],
        "dx": solver.dx, "h": solver.h, "rho0": solver.rho0, "c0": solver.c0, "g": solver.g,
        "n_fluid": solver.ps.n_fluid, "n_boundary": solver.ps.n_boundary,
        "steps": 0, "t": 0.0, "t_end": cfg["case"]["t_end"], "wall_seconds": 0.0,
        "particle_steps_per_second": 0.0, "mass_error": 0.0, "fluid_particles_lost": 0,
        "status": "running",
        "domain": {"x_min": x0, "x_max": x1, "y_min": y0, "y_max": y1},
        "still_water_level": setup.still_water_level,
        "beach": ({"toe": cfg["geometry"]["beach_toe"], "slope": cfg["geometry"]["beach_slope"]}
                  if cfg["case"]["geometry"] == "flume" and cfg["geometry"]["beach_slope"] > 0
                  else None),
        "walls": [{"name": w.name, "points": w.points.tolist(), "moving": w.moving}
                  for w in setup.walls],
        "absorber": ({"start": cfg["absorber"]["start"], "end": setup.domain[1]}
                     if cfg["absorber"]["start"] else None),
        "gauges": [{"name": n, "x": x} for n, x in zip(names, cfg["gauges"]["x"])],
        "wave": wave_info(cfg, motion),
        "snapshots": [],
    }


def _checkpoint(rd: RunDir, solver, summary: dict, counters: dict):
    nf = solver.ps.n_fluid
    rd.write_checkpoint(x=solver.ps.x.to_numpy()[:nf], u=solver.ps.u.to_numpy()[:nf],
                        rho=solver.ps.rho.to_numpy()[:nf], t=np.float64(solver.t),
                        dt=np.float64(solver.dt), steps=np.int64(solver.steps),
                        snapshot=np.int64(counters["snapshot"]),
                        gauge=np.int64(counters["gauge"]),
                        wall_seconds=np.float64(counters["wall_seconds"]))
    rd.write_summary(summary | {"steps": solver.steps, "t": solver.t})


def _restore(rd: RunDir, solver):
    """Put the solver back at the checkpoint; drop outputs written after it."""
    ck = rd.read_checkpoint()
    solver.restore(ck["x"], ck["u"], ck["rho"], float(ck["t"]), float(ck["dt"]),
                   int(ck["steps"]))
    counters = {"snapshot": int(ck["snapshot"]), "gauge": int(ck["gauge"]),
                "wall_seconds": float(ck["wall_seconds"])}
    summary = rd.read_summary()
    summary["snapshots"] = [s for s in summary["snapshots"] if s["index"] < counters["snapshot"]]
    summary["status"] = "running"
    summary.pop("message", None)
    if rd.gauges.exists():
        lines = rd.gauges.read_text().splitlines(keepends=True)
        rd.gauges.write_text("".join(lines[:1 + counters["gauge"]]))
    return summary, counters


def default_out(cfg: dict) -> Path:
    return Path("renders") / cfg["case"]["name"]
