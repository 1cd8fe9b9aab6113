"""How fast the wave train's front runs along a flume, from the gauges: the group velocity
the flume's waves really have.

The paddle starts from rest over ramp_periods T (waves/wavemaker.py), so at every gauge the
waves' envelope rises from nothing to the developed height, later the further the gauge.
The envelope of a wave train, and the energy with it, travels at the group velocity
(docs/references.md 1.9), so the time its rise passes half the developed level moves along
the flume at c_g. Per gauge past the paddle's evanescent zone: the envelope is the modulus of
the analytic signal of the elevation above its first second's level (scipy.signal.hilbert),
smoothed over one period; its developed level the median over the gauge's developed,
unreflected window (stokes.analysis_window); t_half the first time it reaches half that
level, interpolated between samples. The front's speed is the least-squares slope of x
against t_half, beside linear theory's c_g.

What it sees: the kernel's own dispersion (an SPH wave slower than linear theory's) and a
steep wave's amplitude dispersion (faster), which the wave heights feel through the energy
they carry per metre (docs/waves.md "The energy flux"). It times the first waves, which run
through water the drift has not yet disordered. Written to summary["wave_front"]:
{gauges_x, t_half [s], level [m], speed [m/s], c_g [m/s], speed_over_c_g} or {note}.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from scipy.signal import hilbert

from ..rundir import RunDir, load_summary, read_gauges
from ..waves.theory import group_velocity
from .stokes import analysis_window, near_paddle, reflection_free_end

STILL_UNTIL = 1.0  #: the first second's mean is the gauge's still level [s]


def front_arrival(t, eta, T, t0, t1) -> tuple[float, float]:
    """(t_half, level): when the envelope of eta(t) first reaches half its median over
    [t0, t1] (the developed waves), and that median [m]."""
    still = np.nanmean(eta[t < min(STILL_UNTIL, t0)])
    envelope = np.abs(hilbert(np.nan_to_num(eta - still)))
    width = max(1, int(round(T / (t[1] - t[0])))) | 1  # odd: a centred mean keeps the timing
    envelope = np.convolve(envelope, np.ones(width) / width, mode="same")
    level = float(np.median(envelope[(t >= t0) & (t <= t1)]))
    k = max(1, int(np.argmax(envelope >= 0.5 * level)))
    a, b = envelope[k - 1], envelope[k]
    return float(t[k - 1] + (0.5 * level - a) / (b - a) * (t[k] - t[k - 1])), level


def analyze_wave_front(run_dir) -> dict:
    """The front's arrival at each gauge past the evanescent zone and its speed; writes
    summary["wave_front"] and returns it (module docstring)."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    wave = summary["wave"]
    T = float(wave["T"])
    t, names, eta = read_gauges(run_dir / "gauges.csv")
    x_of = {g["name"]: float(g["x"]) for g in summary["gauges"]}
    rows = []
    for k, name in enumerate(names):
        x = x_of[name]
        t0, t1, n = analysis_window(x, wave, float(t[-1]), reflection_free_end(x, summary))
        if not near_paddle(x, wave) and n >= 1:
            rows.append((x, *front_arrival(t, eta[:, k], T, t0, t1)))
    if len(rows) < 2:
        block = {"note": "fewer than two gauges with developed waves past the evanescent zone"}
    else:
        x, t_half, level = (np.array(v) for v in zip(*rows))
        speed = float(np.polyfit(t_half, x, 1)[0])
        c_g = group_velocity(T, float(wave["d"]))
        block = {"gauges_x": x.tolist(), "t_half": t_half.tolist(), "level": level.tolist(),
                 "speed": speed, "c_g": c_g, "speed_over_c_g": speed / c_g}
    RunDir(run_dir).update_summary(wave_front=block)
    return block
