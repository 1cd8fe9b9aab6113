"""Wave statistics at the gauges (analysis.wave_statistics) on synthetic run directories.

Waves of the Fig. 4 flume, T = 0.8 s at d = 0.4 m, sampled every 0.01 s: the period is
exactly 80 samples, so the sample grid repeats every period and every zero up-crossing wave
of a periodic record is sampled alike (the periods come out exact, the heights all equal).
gauges.csv is written with 17 significant digits (exact records).
"""

import math

import numpy as np
import pytest

from taichi_sph.analysis.stokes import analysis_window
from taichi_sph.analysis.wave_statistics import (
    analyze_wave_statistics,
    record_statistics,
    time_mean,
)
from taichi_sph.rundir import RunDir, load_summary
from taichi_sph.viz.html_report import write_report
from taichi_sph.waves.theory import angular_frequency, stokes2_amplitudes, stokes2_eta

H, T, D = 0.08, 0.8, 0.4
SIGMA = angular_frequency(T)
DT = 0.01
WAVE = {"H": H, "H0": None, "T": T, "d": D, "k": 6.3657, "L": 0.987, "stroke": 0.05,
        "m1": 1.86, "order": 2, "ramp_periods": 3.0}
TOE, SLOPE = 2.0, 0.2                      # beach: bed y = 0.2 (x - 2) from x = 2 m
BEACH_WALLS = [{"name": "bed", "points": [[0.0, 0.0], [TOE, 0.0], [5.0, 0.6]],
                "moving": False}]
A_DRY = 0.03                               # amplitude of the waves over the beach [m]


def make_run(path, gauges, t_end, beach=None, walls=()):
    """A run directory with gauges {name: (x, eta(t) function)}; still water at y = d."""
    rd = RunDir(path)
    rd.create()
    rd.write_summary({
        "case": "synthetic", "dx": 0.01, "h": 0.013, "t": t_end, "t_end": t_end,
        "status": "completed", "still_water_level": D, "beach": beach, "walls": list(walls),
        "domain": {"x_min": -0.05, "x_max": 5.0, "y_min": 0.0, "y_max": 0.6},
        "snapshots": [], "gauges": [{"name": n, "x": x} for n, (x, _) in gauges.items()],
        "wave": WAVE})
    t = np.round(np.arange(round(t_end / DT) + 1) * DT, 10)
    cols = [f(t) for _, f in gauges.values()]
    np.savetxt(rd.gauges_path, np.column_stack([t] + cols), fmt="%.17g", delimiter=",",
               header="t," + ",".join(gauges), comments="")
    return rd


def clipped_cosine(b):
    """A cosine of amplitude A_DRY whose samples below b (the bed) read dry (NaN)."""
    def eta(t):
        e = A_DRY * np.cos(SIGMA * t - 0.4)
        return np.where(e < b, np.nan, e)
    return eta


def test_stokes2_record(tmp_path):
    """A 2nd-order Stokes record (H = 0.08 m: a2 = 5.4 mm) at two gauges with arbitrary
    phases. Exact: the mean level is 0 to 1e-12 m (the trapezoidal mean of a periodic record
    over whole periods is its time mean, and Stokes II has none), the periods T to 1e-9 s (the
    sample grid repeats every period), all heights equal (H_max = H_mean to 1e-12), and
    n_waves = n_periods - 1 (whole waves only). Sampled: crest and trough are the largest and
    smallest samples, at most dt/2 from the true extremes, where the curvature of eta is
    (a1 + 4 a2) sigma^2 at the crest and (a1 - 4 a2) sigma^2 at the trough: crest_mean
    within (a1 + 4 a2) sigma^2 dt^2 / 8 = 47 um below H/2 + a2, trough_mean within
    (a1 - 4 a2) sigma^2 dt^2 / 8 = 14 um above -H/2 + a2, H_mean within their sum of H."""
    a1, a2 = stokes2_amplitudes(H, T, D)
    gauges = {"g1": (1.0, lambda t: stokes2_eta(1.0, t, H, T, D)),
              "g2": (1.23, lambda t: stokes2_eta(1.23, t, H, T, D))}
    make_run(tmp_path, gauges, t_end=10.0)
    stats = analyze_wave_statistics(tmp_path)
    crest_err = (a1 + 4 * a2) * SIGMA ** 2 * DT ** 2 / 8
    trough_err = (a1 - 4 * a2) * SIGMA ** 2 * DT ** 2 / 8
    for name, (x, _) in gauges.items():
        s = stats[name]
        t0, t1, n = analysis_window(x, WAVE, 10.0)
        assert s["x"] == x and s["window"] == [t0, t1] and n == 5
        assert s["n_waves"] == n - 1 and s["dry_fraction"] == 0.0
        assert abs(s["mean_level"]) < 1e-12
        assert s["T_mean"] == pytest.approx(T, abs=1e-9)
        assert s["H_max"] == pytest.approx(s["H_mean"], abs=1e-12)
        assert -crest_err - 1e-12 <= s["crest_mean"] - (a1 + a2) <= 1e-12
        assert -1e-12 <= s["trough_mean"] - (-a1 + a2) <= trough_err + 1e-12
        assert -crest_err - trough_err - 1e-12 <= s["H_mean"] - H <= 1e-12
        assert "eta_bed" not in s
    assert load_summary(tmp_path)["wave_statistics"] == stats


def _beach_run(tmp_path):
    """Gauges on the beach: g1 at x = 3.9 m (bed 20 mm below still water: partly dry),
    g2 at 4.1 m (bed 20 mm above still water, in the swash: mostly dry), g3 on the flat bed
    at 1 m (a cosine, never dry). 20 s: 12 whole periods at g1 and g2."""
    b1, b2 = SLOPE * (3.9 - TOE) - D, SLOPE * (4.1 - TOE) - D
    gauges = {"g1": (3.9, clipped_cosine(b1)), "g2": (4.1, clipped_cosine(b2)),
              "g3": (1.0, lambda t: A_DRY * np.cos(SIGMA * t))}
    make_run(tmp_path, gauges, t_end=20.0, beach={"toe": TOE, "slope": SLOPE},
             walls=BEACH_WALLS)
    return b1, analyze_wave_statistics(tmp_path)


def test_partly_dry_record(tmp_path):
    """A cosine of amplitude a = 30 mm at a gauge whose bed is b = -20 mm: the column is dry
    while a cos(theta) < b, a fraction 1 - theta_c / pi = 0.268 of the time (theta_c =
    acos(b / a)). Dry samples stand at the bed, so the trough is b exactly (1e-12 m), the
    crest a (less at most a sigma^2 dt^2 / 8 = 23 um of sampling), H = a - b (the same), T
    exact (repeating grid, 1e-9 s), and the mean level is the time mean of max(eta, b),
    (a sin theta_c + b (pi - theta_c)) / pi = +1.76 mm: within 2e-5 m, the trapezoidal
    rule's error at the two kinks per period (each under |slope jump| dt^2 / 8, slope jump
    a sigma sin theta_c = 0.18 m/s) and over the curved wet part (dt^2 / 12 times the change
    of slope, 2 a sigma sin theta_c), 1e-5 m together. The dry fraction counts samples: within
    1/80 (one sample a period) + 1/N_s of the exact one."""
    b, stats = _beach_run(tmp_path)
    s = stats["g1"]
    theta_c = math.acos(b / A_DRY)
    t0, t1, n = analysis_window(3.9, WAVE, 20.0)
    n_samples = round((t1 - t0) / DT) + 1
    assert n == 12 and s["n_waves"] == n - 1
    assert s["dry_fraction"] == pytest.approx(1 - theta_c / math.pi,
                                              abs=1 / 80 + 1 / n_samples)
    assert s["eta_bed"] == pytest.approx(b, abs=1e-12)
    assert s["trough_mean"] == pytest.approx(b, abs=1e-12)
    crest_err = A_DRY * SIGMA ** 2 * DT ** 2 / 8
    assert -crest_err - 1e-12 <= s["crest_mean"] - A_DRY <= 1e-12
    assert -crest_err - 1e-12 <= s["H_mean"] - (A_DRY - b) <= 1e-12
    assert s["T_mean"] == pytest.approx(T, abs=1e-9)
    mean = (A_DRY * math.sin(theta_c) + b * (math.pi - theta_c)) / math.pi
    assert s["mean_level"] == pytest.approx(mean, abs=2e-5)


def test_mostly_dry_record_is_skipped(tmp_path):
    """In the swash (bed 20 mm above still water) the same waves wet the gauge only while
    a cos(theta) > b, a fraction acos(b / a) / pi = 0.27: the 73 % dry record is reported
    with its dry fraction (within 1/80 + 1/N_s) and a note, no statistics. The flat-bed gauge
    beside it has none dry and the cosine's statistics (mean level 0 to 1e-12 m)."""
    _, stats = _beach_run(tmp_path)
    s = stats["g2"]
    assert s["dry_fraction"] == pytest.approx(1 - math.acos(0.02 / A_DRY) / math.pi,
                                              abs=1 / 80 + 1 / 961)
    assert "mostly dry" in s["note"] and "H_mean" not in s
    assert stats["g3"]["dry_fraction"] == 0.0 and abs(stats["g3"]["mean_level"]) < 1e-12


def test_short_window_and_missing_gauge(tmp_path):
    """A gauge whose developed waves leave fewer than 2 whole periods before the end (x =
    2.9 m, from 8.43 s in a 10 s record) gets a note, as in the Stokes check; so does a gauge
    of summary.json that gauges.csv lacks."""
    rd = make_run(tmp_path, {"g1": (2.9, lambda t: stokes2_eta(2.9, t, H, T, D))}, 10.0)
    summary = rd.read_summary()
    summary["gauges"].append({"name": "g9", "x": 1.0})
    rd.write_summary(summary)
    stats = analyze_wave_statistics(tmp_path)
    assert stats["g1"] == {"x": 2.9, "note": "window too short"}
    assert stats["g9"] == {"x": 1.0, "note": "not in gauges.csv"}


def test_time_mean_and_dropping_dry_samples():
    """The trapezoidal mean of a constant is that constant (1e-15), and of cos over whole
    periods 0 (1e-15). Without a bed level, dry samples are left out: a record dry over its
    troughs then has a mean above the filled one (the troughs are missing)."""
    t = np.arange(0, 161) * DT
    assert time_mean(t, np.full(len(t), 0.3)) == pytest.approx(0.3, abs=1e-15)
    assert abs(time_mean(t, np.cos(SIGMA * t))) < 1e-15
    e = clipped_cosine(-0.02)(t)
    assert record_statistics(t, e, T)["mean_level"] > \
        record_statistics(t, e, T, eta_bed=-0.02)["mean_level"]


def test_report_shows_the_statistics(tmp_path):
    """The run report has a wave-statistics table, one row per gauge, columns in the order
    name, x, n_waves, H_mean, ..."""
    _beach_run(tmp_path)
    text = write_report(tmp_path).read_text(encoding="utf-8")
    assert "Wave statistics at the gauges" in text and "mostly dry" in text
    header = text[text.index("<th>name</th><th>x</th><th>n_waves</th>"):]
    assert header.index("H_mean") < header.index("mean_level") < header.index("dry_fraction")
