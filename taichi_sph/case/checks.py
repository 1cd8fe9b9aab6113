"""Physical checks of a case, run before anything is built: each failure is one line naming
the field, its value and the limit (raised as CaseError)."""

from __future__ import annotations

import math

from ..waves.theory import breaking_limit_height, wavelength
from .schema import CaseError
from .wave import learning_window, paddle_travel, wave_height


def _fail(field: str, value, limit: str):
    raise CaseError(f"field '{field}' = {value:g}: {limit}")


def check_reflection_gauges(cfg: dict) -> None:
    """reflection.gauges names existing gauges (g1, g2, ... in the order of gauges.x), each
    once, at least two of them (or none: no reflection analysis)."""
    names = cfg.get("reflection", {}).get("gauges") or []
    if not names:
        return
    known = [f"g{i + 1}" for i in range(len(cfg["gauges"]["x"]))]
    field = f"field 'reflection.gauges' = {names!r}"
    for name in names:
        if name not in known:
            raise CaseError(f"{field}: no gauge '{name}' (gauges.x defines "
                            f"{', '.join(known) or 'none'})")
    if len(set(names)) < len(names):
        raise CaseError(f"{field}: a gauge is named twice")
    if len(names) < 2:
        raise CaseError(f"{field}: at least two gauges are needed to separate incident and "
                        f"reflected waves")


STANDING_KA_MAX = 0.3  # a linear standing wave: k a well below its limit, about 0.7


def check_standing_wave(cfg: dict, depth: float) -> None:
    """A standing wave belongs in a tank, below its linear limit and lower than the water."""
    a = cfg["standing_wave"]["amplitude"]
    if a <= 0:
        return
    if cfg["case"]["geometry"] != "tank":
        _fail("standing_wave.amplitude", a, "a standing wave needs case.geometry = 'tank'")
    k = cfg["standing_wave"]["half_wavelengths"] * math.pi / cfg["geometry"]["length"]
    if k * a > STANDING_KA_MAX:
        _fail("standing_wave.amplitude", a, f"too steep for a linear standing wave: k a must "
              f"be <= {STANDING_KA_MAX}, a <= {STANDING_KA_MAX / k:.4g} m")
    if a >= depth / 2:
        _fail("standing_wave.amplitude", a, f"must be < half the water depth, {depth / 2:g} m")


def check_physics(cfg: dict) -> None:
    check_reflection_gauges(cfg)
    geo, num, kind = cfg["geometry"], cfg["numerics"], cfg["case"]["geometry"]
    dx = num["dx"]
    if kind == "dambreak":
        if geo["column_width"] >= geo["length"]:
            _fail("geometry.column_width", geo["column_width"],
                  f"must be < geometry.length = {geo['length']:g} m")
        if geo["column_height"] >= geo["height"]:
            _fail("geometry.column_height", geo["column_height"],
                  f"must be < geometry.height = {geo['height']:g} m (the walls)")
        depth = geo["column_height"]
    else:
        depth = geo["water_depth"]
        if depth >= geo["height"]:
            _fail("geometry.water_depth", depth,
                  f"must be < geometry.height = {geo['height']:g} m (the walls)")
    if num["integrator"] == "leapfrog" and num["gradient_correction"] != "none":
        raise CaseError("field 'numerics.gradient_correction' = 'kgc': needs numerics.integrator "
                        "= 'symplectic_euler' (its matrices come from a pass before momentum)")
    if num["pair_pass"] == "symmetric" and (num["shifting"] != "none"
                                            or num["gradient_correction"] != "none"):
        raise CaseError("field 'numerics.pair_pass' = 'symmetric': needs numerics.shifting = "
                        "'none' and numerics.gradient_correction = 'none' (their sums are "
                        "gathered)")
    if depth / dx < 8:
        _fail("numerics.dx", dx, f"too coarse: needs at least 8 particles over the water "
              f"depth, dx <= {depth / 8:g} m")
    check_standing_wave(cfg, depth)
    if kind != "flume":
        return
    w = cfg["wave"]
    if w["H"] <= 0 and w["H0"] <= 0:
        _fail("wave.H", w["H"], "a flume needs a wave: set wave.H (> 0) or wave.H0 (> 0)")
    H, d, T = wave_height(cfg), depth, w["T"]
    H_max = breaking_limit_height(T, d)
    if H_max <= H:
        _fail("wave.H" if w["H"] > 0 else "wave.H0", w["H"] or w["H0"],
              f"too steep for depth {d:g} m: H must be < {H_max:.4g} m (Miche limit "
              f"0.142 L tanh kd at the paddle)")
    if H / dx < 5:
        _fail("numerics.dx", dx, f"too coarse for the wave: needs H/dx >= 5, dx <= {H / 5:.4g} m")
    travel = paddle_travel(cfg)
    L = wavelength(T, d)
    length = geo["length"]
    if geo["beach_slope"] > 0:
        length = geo["beach_toe"] + geo["height"] / geo["beach_slope"]
    elif geo["length"] <= L:
        _fail("geometry.length", geo["length"], f"must be > one wavelength, {L:.3g} m")
    for i, x in enumerate(cfg["gauges"]["x"]):
        if not 0 < x < length:
            _fail(f"gauges.x[{i}]", x, f"gauge outside the flume: must lie between the paddle "
                  f"(0) and the end ({length:.3g} m)")
    if cfg["absorber"]["start"] and not 0 < cfg["absorber"]["start"] < length:
        _fail("absorber.start", cfg["absorber"]["start"],
              f"must lie inside the flume, between 0 and {length:.3g} m")
    ahead = [("the end of the flume", length)]
    ahead += [("the beach toe", geo["beach_toe"])] if geo["beach_slope"] > 0 else []
    ahead += [("the damping zone", cfg["absorber"]["start"])] if cfg["absorber"]["start"] else []
    ahead += [(f"gauge g{i + 1}", x) for i, x in enumerate(cfg["gauges"]["x"])]
    what, room = min(ahead, key=lambda a: a[1])
    if travel >= 0.5 * room:
        _fail("wave.H" if w["H"] > 0 else "wave.H0", w["H"] or w["H0"],
              f"paddle stroke {2 * travel:.3g} m does not fit in the tank: its excursion must "
              f"be < half the distance to {what} ({room:.3g} m)")
    if w["absorption"] == "active":
        t0, t1 = learning_window(cfg)
        if t1 - t0 < 2 * T:
            raise CaseError(f"field 'wave.absorption' = 'active': the paddle needs 2 periods "
                            f"of its own waves before reflected ones come back to learn them, "
                            f"and the nearest reflector leaves {max(t1 - t0, 0) / T:.1f} "
                            f"(from {t0:.2f} s to {t1:.2f} s): move it further away or "
                            f"shorten wave.ramp_periods")
