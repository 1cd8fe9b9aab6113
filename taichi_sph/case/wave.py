"""The wave a case asks for: the paddle's target height, its wavemaker and how far it moves."""

from __future__ import annotations

from ..waves.absorption import AbsorbingPaddle
from ..waves.theory import reflected_return_time, shoaling_coefficient, wavelength, wavenumber
from ..waves.wavemaker import PistonWavemaker

#: the periods after the ramp before the absorbing paddle starts learning its reference
SETTLE_PERIODS = 1.0
#: where the absorbing paddle measures the surface, in front of it [h]: the kernel sum of the
#: gauge is not cut by the paddle there
MEASURE_AHEAD_H = 2.0


def wave_height(cfg: dict) -> float:
    """The paddle's target height H at depth d: wave.H, or wave.H0 shoaled to d."""
    w, d = cfg["wave"], cfg["geometry"]["water_depth"]
    return w["H"] if w["H"] > 0 else w["H0"] * shoaling_coefficient(w["T"], d)


def wavemaker(cfg: dict) -> PistonWavemaker | AbsorbingPaddle | None:
    """The piston paddle of a flume case (None for a tank or a dam break), absorbing the
    waves that come back to it if the case asks for it (``wave.absorption``)."""
    if cfg["case"]["geometry"] != "flume":
        return None
    w = cfg["wave"]
    target = PistonWavemaker(wave_height(cfg), w["T"], cfg["geometry"]["water_depth"],
                             ramp_periods=w["ramp_periods"], order=w["order"])
    if w["absorption"] != "active":
        return target
    h = cfg["numerics"]["h_over_dx"] * cfg["numerics"]["dx"]
    return AbsorbingPaddle(target, learning_window(cfg), cfg["gauges"]["every"],
                           ahead=MEASURE_AHEAD_H * h)


def first_reflector(cfg: dict) -> float:
    """x of the nearest thing that sends waves back to the paddle [m]: the damping zone's
    start, the beach toe or the end wall."""
    geo = cfg["geometry"]
    xs = [geo["length"] if geo["beach_slope"] == 0 else geo["beach_toe"]]
    return min(xs + ([cfg["absorber"]["start"]] if cfg["absorber"]["start"] else []))


def learning_window(cfg: dict) -> tuple[float, float]:
    """When the paddle's own waves are developed at it and none has come back yet: from the
    end of the ramp plus ``SETTLE_PERIODS`` to the return of the ramp's middle from the first
    reflector at the group velocity (the rule of analysis.stokes.reflection_free_end)."""
    w, d = cfg["wave"], cfg["geometry"]["water_depth"]
    back = reflected_return_time(0.0, first_reflector(cfg), w["T"], d, w["ramp_periods"])
    return (w["ramp_periods"] + SETTLE_PERIODS) * w["T"], back


def paddle_travel(cfg: dict) -> float:
    """Largest excursion of the paddle from its rest position [m] (0 without a paddle); an
    absorbing paddle may add as much again to cancel a wave as high as its own."""
    motion = wavemaker(cfg)
    if motion is None:
        return 0.0
    travel = motion.stroke / 2 + abs(motion.amplitude2)
    return 2 * travel if isinstance(motion, AbsorbingPaddle) else travel


def wave_info(cfg: dict, motion: PistonWavemaker | None) -> dict | None:
    """The ``wave`` block of summary.json."""
    if motion is None:
        return None
    w, d = cfg["wave"], cfg["geometry"]["water_depth"]
    return {"H": motion.H, "H0": w["H0"] or None, "T": w["T"], "d": d,
            "k": wavenumber(w["T"], d), "L": wavelength(w["T"], d), "stroke": motion.stroke,
            "m1": motion.m1, "order": w["order"], "ramp_periods": w["ramp_periods"],
            "absorption": w["absorption"],
            "learning_window": (list(motion.t_learn) if isinstance(motion, AbsorbingPaddle)
                                else None)}
