"""The pre-flight report (``taichi-sph info CASE``, also printed at the start of ``run``): what
the case will simulate and what it will cost, before it costs anything."""

import time

from ..case import geometry
from ..case.wave import wave_height, wavemaker
from ..waves.breaker_formulas import classify_breaker, iribarren
from ..waves.theory import deep_water_wavelength, ursell_number, wavelength, wavenumber


def preflight(cfg: dict, measure: bool = True) -> dict:
    """The numbers of the pre-flight report; ``measure`` times a short warm-up of the real
    solver."""
    setup, motion = geometry.build(cfg), wavemaker(cfg)
    num = cfg["numerics"]
    h = num["h_over_dx"] * setup.dx
    c0 = num["c0_factor"] * setup.u_ref
    dt = num["cfl"] * h / c0  # the solver's first step (solver.py)
    t_end = cfg["case"]["t_end"]
    info = {"case": cfg["case"]["name"], "n_fluid": len(setup.fluid_pos),
            "n_boundary": len(setup.boundary_pos), "dx": setup.dx, "h": h, "c0": c0, "dt": dt,
            "steps": int(t_end / dt) + 1, "t_end": t_end,
            "row_spacing": setup.row_spacing}
    if motion is not None:
        w, d = cfg["wave"], cfg["geometry"]["water_depth"]
        H, T = wave_height(cfg), w["T"]
        k, L = wavenumber(T, d), wavelength(T, d)
        info.update({"H": H, "T": T, "d": d, "k": k, "L": L, "kd": k * d, "H_over_L": H / L,
                     "ursell": ursell_number(H, T, d), "stroke": motion.stroke})
        m = cfg["geometry"]["beach_slope"]
        if m > 0:
            L0 = deep_water_wavelength(T)
            H0 = w["H0"] or H
            xi0 = iribarren(m, H0, L0)
            info.update({"H0": H0, "L0": L0, "xi0": xi0, "breaker_predicted":
                         classify_breaker(xi0, at="offshore")})
    if measure:
        from ..sph.solver import Solver

        solver = Solver(setup, cfg, motion)
        for _ in range(5):  # compile and warm up
            solver.step()
        n = 20
        tic = time.perf_counter()
        for _ in range(n):
            solver.step()
        per_step = (time.perf_counter() - tic) / n
        info["seconds_per_step"] = per_step
        info["estimated_run_seconds"] = per_step * info["steps"]
    return info


def print_preflight(cfg: dict, arch: str = "cpu", measure: bool = True) -> dict:
    info = preflight(cfg, measure)
    lines = [f"case {info['case']} on {arch}: {info['n_fluid']} fluid + {info['n_boundary']} "
             f"boundary particles, dx = {info['dx']:g} m, h = {info['h']:.4g} m"]
    if info["row_spacing"] != info["dx"]:  # exactly dx where d is whole dx
        lines[0] += f", rows {info['row_spacing']:.5g} m apart to fill the depth"
    if "H" in info:
        lines.append(f"  wave: H = {info['H']:.4g} m, T = {info['T']:g} s, d = {info['d']:g} m; "
                     f"k = {info['k']:.4f} 1/m, L = {info['L']:.4f} m, kd = {info['kd']:.3f}, "
                     f"H/L = {info['H_over_L']:.4f}, Ursell = {info['ursell']:.2f}, "
                     f"stroke = {100 * info['stroke']:.2f} cm")
    if "xi0" in info:
        lines.append(f"  beach: H0 = {info['H0']:.4g} m, L0 = {info['L0']:.4f} m, "
                     f"xi0 = {info['xi0']:.3f} -> {info['breaker_predicted']} (Battjes 1974)")
    lines.append(f"  c0 = {info['c0']:.2f} m/s, dt = {info['dt']:.3e} s at the start, about "
                 f"{info['steps']} steps to t = {info['t_end']:g} s")
    if "estimated_run_seconds" in info:
        est = info["estimated_run_seconds"]
        lines.append(f"  measured {1e3 * info['seconds_per_step']:.2f} ms per step: about "
                     f"{est / 60:.1f} min of stepping (more once the flow speeds up)")
    print("\n".join(lines), flush=True)
    return info
