"""Running a case: build it, step the solver, and write the run directory as it goes.

One code path runs every case. The loop lands exactly on snapshot and gauge times (the step
is shortened to reach them), checks the run's health every few steps, writes a checkpoint at
an interval and on Ctrl-C or SIGTERM, and can resume from that checkpoint bit for bit.
"""

from __future__ import annotations

import math
import sys
import time
from pathlib import Path

import numpy as np

from ..analysis.surface import free_surface, wall_force
from ..case import geometry
from ..case.loading import validate
from ..case.schema import CaseError
from ..case.wave import wave_info, wavemaker
from ..rundir import GaugeWriter, RunDir
from .awake import cores_awake, spinners_for
from .backend import started
from .checkpoint import StopFlag, restore, write_checkpoint
from .health import HEALTH_EVERY, health, lost_particles
from .progress import Progress

WARMUP_STEPS = 25  # steps compiled and warmed up before the run-time estimate is measured


def _check_same_case(stored: dict, cfg: dict, where: str = ""):
    """A run resumes only with the case it was started with; case.t_end alone may change."""
    for key in sorted(set(stored) | set(cfg)):
        field = f"{where}{key}"
        if field == "case.t_end":
            continue
        old, new = stored.get(key), cfg.get(key)
        if isinstance(old, dict) and isinstance(new, dict):
            _check_same_case(old, new, f"{field}.")
        elif old != new:
            raise CaseError(f"--resume: {field} = {new!r} differs from the run's {old!r} "
                            "(only case.t_end may change when a run is resumed)")


def run_case(cfg: dict, out: Path, *, resume: bool = False, progress: bool | None = None,
             stop_after_steps: int | None = None, spin_wait: bool = True) -> dict:
    """Run a validated case into run directory ``out``; return its summary. The analysis,
    pictures and report that follow a run are ``taichi_sph.postprocess``'s. ``spin_wait``:
    keep the CPU backend's other cores awake while stepping (awake.py)."""
    from ..sph.solver import Solver

    rd = RunDir(out)
    if resume and rd.checkpoint.exists():
        _check_same_case(validate(rd.read_case()), cfg)  # defaults of newer keys filled in
    setup, motion = geometry.build(cfg), wavemaker(cfg)
    solver = Solver(setup, cfg, motion)
    c, out_cfg = cfg["case"], cfg["output"]
    names = [f"g{i + 1}" for i in range(len(cfg["gauges"]["x"]))]
    fluid_mass0 = math.fsum(solver.ps.m.to_numpy()[:solver.ps.n_fluid])  # exact, any order
    if resume and rd.checkpoint.exists():
        summary, counters = restore(rd, solver)
        if c["t_end"] < solver.t - 1e-9:
            raise CaseError(f"--resume: case.t_end = {c['t_end']:g} s is before the "
                            f"checkpoint's t = {solver.t:g} s")
        summary["t_end"] = c["t_end"]  # a finished run can be resumed to go on further
        rd.write_case(cfg)
    else:
        rd.create()
        rd.write_case(cfg)
        summary = _initial_summary(cfg, setup, solver, motion, names)
        counters = {"snapshot": 0, "gauge": 0, "wall_seconds": 0.0}
        rd.write_summary(summary)
    gauges = None  # the gauges' records, and the paddle's (its motion and force)
    if names or motion is not None:
        gauges = Recorder(rd, names, cfg["gauges"]["x"], setup, solver, motion,
                          append=counters["gauge"] > 0)
    every_snap, every_gauge = c["snapshot_every"], cfg["gauges"]["every"]
    snapshot_time = snapshot_times(c)
    next_checkpoint = solver.t + out_cfg["checkpoint_every"]
    bar = Progress(c["t_end"], solver.t, enabled=progress)
    status, message = "completed", None
    start_steps = solver.steps
    arch, threads = started()
    with StopFlag() as stop, cores_awake(spinners_for(threads, arch) if spin_wait else 0):
        while True:
            t_snap = snapshot_time(counters["snapshot"])
            if solver.t >= t_snap - 1e-9 * every_snap:
                summary["snapshots"].append({"index": counters["snapshot"], "t": solver.t,
                                             "file": rd.write_snapshot(counters["snapshot"],
                                                                       solver.t, solver.state())})
                counters["snapshot"] += 1
                t_snap = snapshot_time(counters["snapshot"])
            t_gauge = counters["gauge"] * every_gauge
            if gauges and solver.t >= t_gauge - 1e-9 * every_gauge:
                gauges.sample(solver.t)
                counters["gauge"] += 1
                t_gauge = counters["gauge"] * every_gauge
            if solver.t >= c["t_end"] - 1e-9 * every_snap:
                break
            if stop.raised or (stop_after_steps and solver.steps - start_steps >= stop_after_steps):
                status = "interrupted"
                message = f"stopped by {stop.raised or 'request'} at t = {solver.t:.4f} s"
                break
            if solver.t >= next_checkpoint:
                write_checkpoint(rd, solver, summary, counters)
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
                message = health(solver, solver.t)
                if message:
                    status = "unstable"
                    summary["snapshots"].append({
                        "index": counters["snapshot"], "t": solver.t,
                        "file": rd.write_snapshot(counters["snapshot"], solver.t,
                                                  solver.state())})
                    counters["snapshot"] += 1
                    break
    bar.close()
    write_checkpoint(rd, solver, summary, counters)
    ps = solver.ps
    x, m, rho = (f.to_numpy()[:ps.n_fluid] for f in (ps.x, ps.m, ps.rho))
    lost = lost_particles(x, setup.domain)
    summary.update({
        "steps": solver.steps, "t": solver.t, "wall_seconds": counters["wall_seconds"],
        "particle_steps_per_second": solver.ps.n_fluid * solver.steps
        / max(counters["wall_seconds"], 1e-9),
        "mass_error": math.fsum(m[~lost]) / fluid_mass0 - 1.0,
        "volume_error": float((m / rho).sum() / (ps.n_fluid * solver.setup.particle_area) - 1.0),
        "fluid_particles_lost": int(lost.sum()), "status": status})
    if message:
        summary["message"] = message
    rd.write_summary(summary)
    if status != "completed":
        print(f"taichi-sph: run {status}: {message}; outputs kept in {out}", file=sys.stderr)
    return rd.read_summary()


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
        "standing_wave": setup.standing_wave and {**setup.standing_wave, "d": setup.depth,
                                                  "nu": cfg["numerics"]["nu"]},
        "snapshots": [],
    }


def snapshot_times(c: dict):
    """The time of snapshot i: every ``snapshot_every`` seconds, then every
    ``fine_snapshot_every`` from the last regular snapshot before ``fine_snapshot_from`` on."""
    every, fine_from, fine = c["snapshot_every"], c["fine_snapshot_from"], c["fine_snapshot_every"]
    n0 = math.floor(fine_from / every + 1e-9) if fine_from > 0 else math.inf

    def time(i: int) -> float:
        return i * every if i <= n0 else n0 * every + (i - n0) * fine

    return time


class Recorder:
    """Samples the free-surface elevation at the gauges into gauges.csv and the paddle's
    displacement X, velocity U and pressure force F (per metre of span) into paddle.csv, and
    gives an absorbing paddle the elevation 2h in front of it (written beside them, eta_s, with
    the returning wave eta_R that the paddle cancels)."""

    def __init__(self, rd: RunDir, names, gauge_x, setup, solver, motion, append: bool):
        self.solver, self.motion, self.swl = solver, motion, setup.still_water_level
        self.gauge_x = np.asarray(gauge_x)
        self.gauges = GaugeWriter(rd.gauges_path, names, append) if names else None
        self.absorbing = hasattr(motion, "feedback")
        columns = ["X", "U", "F"] + (["eta_s", "eta_R"] if self.absorbing else [])
        if append and rd.paddle_path.exists():  # a run begun before format 3 keeps its columns
            with open(rd.paddle_path) as f:
                columns = f.readline().strip().split(",")[1:]
        self.paddle = GaugeWriter(rd.paddle_path, columns, append) if motion else None
        self.eta_columns = "eta_s" in columns

    def sample(self, t: float):
        s = self.solver
        ps = s.ps
        x = ps.x.to_numpy()[:ps.n_fluid]  # (any order will do)
        X, U, _ = (float(v) for v in self.motion.kinematics(t)) if self.paddle else (0, 0, 0)
        n = len(self.gauge_x)  # the gauges, then (absorbing) the surface in front of the paddle
        columns = [*self.gauge_x, *([X + self.motion.ahead] if self.absorbing else [])]
        eta = free_surface(x, s.dx, columns, h=s.h) - self.swl if columns else None
        if self.gauges:
            self.gauges.write(t, eta[:n])
        if not self.paddle:
            return
        row = [X, U, wall_force(x, ps.p.to_numpy()[:ps.n_fluid], s.dx, s.h, X)]
        if self.absorbing:  # what the paddle makes of the surface in front of it
            self.motion.feedback(t, float(eta[n]))
            if self.eta_columns:
                row += [float(eta[n]), self.motion.eta_R]
        self.paddle.write(t, row)


def default_out(cfg: dict) -> Path:
    return Path("renders") / cfg["case"]["name"]
