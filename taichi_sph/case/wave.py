"""The wave a case asks for: the paddle's target height, its wavemaker and how far it moves."""

from __future__ import annotations

from ..waves.theory import shoaling_coefficient, wavelength, wavenumber
from ..waves.wavemaker import PistonWavemaker


def wave_height(cfg: dict) -> float:
    """The paddle's target height H at depth d: wave.H, or wave.H0 shoaled to d."""
    w, d = cfg["wave"], cfg["geometry"]["water_depth"]
    return w["H"] if w["H"] > 0 else w["H0"] * shoaling_coefficient(w["T"], d)


def wavemaker(cfg: dict) -> PistonWavemaker | None:
    """The piston paddle of a flume case (None for a tank or a dam break)."""
    if cfg["case"]["geometry"] != "flume":
        return None
    w = cfg["wave"]
    return PistonWavemaker(wave_height(cfg), w["T"], cfg["geometry"]["water_depth"],
                           ramp_periods=w["ramp_periods"], order=w["order"])


def paddle_travel(cfg: dict) -> float:
    """Largest excursion of the paddle from its rest position [m] (0 without a paddle)."""
    motion = wavemaker(cfg)
    return motion.stroke / 2 + abs(motion.amplitude2) if motion else 0.0


def wave_info(cfg: dict, motion: PistonWavemaker | None) -> dict | None:
    """The ``wave`` block of summary.json."""
    if motion is None:
        return None
    w, d = cfg["wave"], cfg["geometry"]["water_depth"]
    return {"H": motion.H, "H0": w["H0"] or None, "T": w["T"], "d": d,
            "k": wavenumber(w["T"], d), "L": wavelength(w["T"], d), "stroke": motion.stroke,
            "m1": motion.m1, "order": w["order"], "ramp_periods": w["ramp_periods"]}
