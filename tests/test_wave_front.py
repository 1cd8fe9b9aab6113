"""The wave train's front speed (analysis/wave_front.py) on synthetic gauge records whose
envelope travels at a known speed.

The record: eta = (H/2) r(t - x / c) cos(kx - sigma t), the paddle's start-up ramp r of 3
periods (waves/wavemaker.py) carried at c = 0.60 m/s, against linear theory's c_g = 0.655 m/s
for T = 0.8 s at d = 0.4 m, so that the analysis cannot pass by returning c_g. Five gauges at
1-3 m sampled every 0.01 s, with 0.2 mm of noise, as the Stokes case records them. The
envelope is a slowly varying modulation of the carrier (its rise takes 3 periods), so the
analytic signal reads it to second order in 1 / (sigma t_ramp) = 0.04; the period-long
smoothing is centred. Half the level is crossed where r = 1/2, at t = x / c + 1.5 T, so the
arrival times and the speed come out within the sampling and the noise: measured, the speed
0.03 % low, the arrivals within 6 ms, the level within 0.1 %; allowed 0.2 %, 0.02 s (two
samples) and 1 %.
"""

import numpy as np
import pytest

from taichi_sph.analysis.wave_front import analyze_wave_front
from taichi_sph.rundir import RunDir
from taichi_sph.waves.theory import angular_frequency, group_velocity, wavelength, wavenumber
from taichi_sph.waves.wavemaker import ramp

H, T, D, C = 0.04, 0.8, 0.4, 0.60
K, SIGMA = wavenumber(T, D), angular_frequency(T)
GAUGES = (0.4, 1.0, 1.5, 2.0, 2.5, 3.0)  # the first in the evanescent zone: left out


def make_run(path):
    rd = RunDir(path)
    rd.create()
    gauges = [{"name": f"g{i + 1}", "x": x} for i, x in enumerate(GAUGES)]
    rd.write_summary({
        "case": "synthetic", "dx": 0.01, "h": 0.025, "t": 12.0, "status": "completed",
        "still_water_level": D, "beach": None, "walls": [], "snapshots": [], "gauges": gauges,
        "domain": {"x_min": -0.05, "x_max": 20.0, "y_min": -0.05, "y_max": 0.6},
        "wave": {"H": H, "T": T, "d": D, "k": K, "L": wavelength(T, D), "ramp_periods": 3.0}})
    t = np.round(np.arange(1201) * 0.01, 10)
    rng = np.random.default_rng(3)
    cols = [0.5 * H * ramp(t - g["x"] / C, 3 * T)[0] * np.cos(K * g["x"] - SIGMA * t)
            + 2e-4 * rng.standard_normal(len(t)) for g in gauges]
    np.savetxt(rd.gauges_path, np.column_stack([t] + cols), fmt="%.6f", delimiter=",",
               header="t," + ",".join(g["name"] for g in gauges), comments="")


def test_front_speed_is_the_envelopes(tmp_path):
    """The front's speed is the envelope's 0.60 m/s, not c_g; the arrivals are where the ramp
    is half up; the developed level is H/2; the evanescent zone's gauge is left out (module
    docstring for the tolerances)."""
    make_run(tmp_path)
    block = analyze_wave_front(tmp_path)
    assert block["gauges_x"] == list(GAUGES[1:])
    assert block["speed"] == pytest.approx(C, rel=2e-3)
    assert block["speed_over_c_g"] == pytest.approx(C / group_velocity(T, D), rel=2e-3)
    assert np.allclose(block["t_half"], np.array(GAUGES[1:]) / C + 1.5 * T, atol=0.02)
    assert np.allclose(block["level"], 0.5 * H, rtol=0.01)
