"""The Stokes II check (stokes_check.py) on synthetic run directories with known answers.

The synthetic wave is the paper's case 3 at the Fig. 4 flume depth: H = 0.08 m, T = 0.8 s,
d = 0.4 m (kd = 2.55, a2 / a1 = 0.134), "measured" as an exact Stokes II wave of height
FACTOR * H delayed by LAG / sigma, i.e. eta_theory(x, t - LAG / sigma) at height 0.93 H: what
a slightly damped, lagging SPH wave looks like. Gauges are sampled every 0.01 s (80 samples a
period), as cases/stokes.toml does, with Gaussian noise of 0.2 mm (0.25 % of H, well below
the dx / 8 resolution of gauges.free_surface at the case's dx).
"""

import math

import numpy as np
import pytest

from taichi_sph.analysis.stokes import (
    analysis_window,
    analyze_run,
    fit_harmonics,
    reflection_free_end,
    zero_upcrossing_waves,
)
from taichi_sph.rundir import RunDir, load_summary, read_gauges
from taichi_sph.viz.stokes_plot import plot_stokes
from taichi_sph.waves.theory import (
    angular_frequency,
    group_velocity,
    piston_near_field,
    stokes2_amplitudes,
    stokes2_eta,
    third_order_wavenumber,
    wavelength,
    wavenumber,
)

H, T, D = 0.08, 0.8, 0.4
SIGMA = angular_frequency(T)
FACTOR, LAG = 0.93, 0.3          # known amplitude factor and phase lag [rad]
NOISE = 2e-4                      # gauge noise standard deviation [m]
DT, T_END = 0.01, 10.0            # gauge sampling interval and record length [s]
DX, LENGTH = 0.02, 3.0            # snapshot lattice spacing and flume length [m]
WAVE = {"H": H, "T": T, "d": D, "k": wavenumber(T, D), "L": wavelength(T, D), "stroke": 0.043,
        "m1": 1.8593, "order": 2, "ramp_periods": 3.0}


def synthetic_eta(x, t):
    """The "measured" wave: Stokes II of height FACTOR H, lagging theory by LAG [rad]."""
    return stokes2_eta(x, np.asarray(t) - LAG / SIGMA, FACTOR * H, T, D)


def snapshot_state(t):
    """Fluid particles (kind 0) under the synthetic surface, over a row of fixed-wall particles
    (kind 1) below the bed, which the analysis must ignore. The fluid is a square lattice of
    spacing DX from the bed (lowest row DX/2 above it, as geometry.lattice) up to y_cut =
    d - 1.5 H; above it each column continues downwards from DX/2 below the surface in steps
    of DX, so the surface is where a settled particle layer puts it. The seam at y_cut is more
    than 2h below the lowest trough, out of the surface's kernel support."""
    xs = np.arange(DX / 2, LENGTH, DX)
    y_cut = D - 1.5 * H
    bulk = np.arange(DX / 2, y_cut, DX)
    fluid = [(x, y) for x, top in zip(xs, D + synthetic_eta(xs, t))
             for y in np.r_[bulk, np.arange(top - DX / 2, y_cut, -DX)]]
    wall = [(x, -DX / 2) for x in xs]
    pos = np.array(fluid + wall)
    n = len(pos)
    kind = np.r_[np.zeros(len(fluid), int), np.ones(len(wall), int)]
    return {"pos": pos, "vel": np.zeros((n, 2)), "rho": np.full(n, 1000.0),
            "p": np.zeros(n), "kind": kind}


def make_run(path, gauge_x=(1.0, 2.0, 2.9), snapshot_times=(6.0, 9.6), noise=NOISE, seed=1):
    """A run directory as docs/run_directory.md describes it, with synthetic gauges.csv and
    snapshots, for a 3 m flume without beach (still water at y = d)."""
    rd = RunDir(path)
    rd.create()
    snaps = [{"index": i, "t": ts, "file": rd.write_snapshot(i, ts, snapshot_state(ts))}
             for i, ts in enumerate(snapshot_times)]
    gauges = [{"name": f"g{i + 1}", "x": x} for i, x in enumerate(gauge_x)]
    rd.write_summary({
        "case": "synthetic", "dx": DX, "h": 1.3 * DX, "t": T_END, "t_end": T_END,
        "status": "completed", "still_water_level": D, "beach": None, "walls": [],
        # a long flume: the synthetic waves are purely progressive, nothing reflects them
        "domain": {"x_min": -0.05, "x_max": 20.0, "y_min": -0.05, "y_max": 0.6},
        "snapshots": snaps, "gauges": gauges, "wave": WAVE})
    t = np.round(np.arange(round(T_END / DT) + 1) * DT, 10)
    rng = np.random.default_rng(seed)
    cols = [synthetic_eta(g["x"], t) + noise * rng.standard_normal(len(t)) for g in gauges]
    np.savetxt(rd.gauges_path, np.column_stack([t] + cols), fmt="%.6f", delimiter=",",
               header="t," + ",".join(g["name"] for g in gauges), comments="")
    return rd


@pytest.fixture(scope="module")
def analysed(tmp_path_factory):
    """One synthetic run, analysed once: (run directory, returned stokes dict)."""
    path = tmp_path_factory.mktemp("stokes_run")
    make_run(path)
    return path, analyze_run(path)


def test_analysis_window_rule():
    """The window starts no earlier than ramp (3 T) + x / c_g + 2 T, ends at the last
    sample, and holds a whole number of periods, the last ones: for x = 1 m, c_g = 0.655 m/s,
    start = 5.53 s, so 10 s gives 5 periods from 6.0 s (checked to 1e-12 s, round-off)."""
    cg = group_velocity(T, D)
    start = 3 * T + 1.0 / cg + 2 * T
    t0, t1, n = analysis_window(1.0, WAVE, T_END)
    assert n == 5 and t1 == T_END
    assert t0 == pytest.approx(T_END - 5 * T, abs=1e-12) and start <= t0 < start + T
    assert analysis_window(2.9, WAVE, T_END)[2] == 1       # start 8.43 s: one period left
    assert analysis_window(1.0, WAVE, 5.0)[2] == 0          # front not there yet


def test_fit_harmonics_exact():
    """On noise-free, irregularly sampled data over a non-whole number of periods the linear
    least-squares fit is exact: mean, amplitudes and phases to 1e-10 (only round-off)."""
    rng = np.random.default_rng(0)
    t = np.sort(rng.uniform(3.0, 7.3, 500))
    c0, A1, phi1, A2, phi2 = -0.002, 0.04, 2.9, 0.0054, -1.7
    eta = c0 + A1 * np.cos(SIGMA * t - phi1) + A2 * np.cos(2 * SIGMA * t - phi2)
    got = fit_harmonics(t, eta, SIGMA)
    assert got == pytest.approx((c0, A1, phi1, A2, phi2), abs=1e-10)
    # the convention: theory at x has phi1 = k x, phi2 = 2 k x (wrapped into (-pi, pi])
    x, k = 1.3, wavenumber(T, D)
    _, _, p1, _, p2 = fit_harmonics(t, stokes2_eta(x, t, H, T, D), SIGMA)
    assert math.remainder(p1 - k * x, 2 * math.pi) == pytest.approx(0.0, abs=1e-10)
    assert math.remainder(p2 - 2 * k * x, 2 * math.pi) == pytest.approx(0.0, abs=1e-10)


def test_zero_upcrossing_pure_cosine():
    """A pure cosine (H = 0.08 m, T = 0.8 s) sampled every 0.01 s from an arbitrary phase: 9
    whole waves in 10 periods; each height is H to within the sampling error of crest and
    trough, 2 (H/2)(1 - cos(sigma dt / 2)) = 6e-5 m; each period is T to within the linear
    interpolation error at a zero crossing, an inflection point, so O(sigma^2 dt^3) < 1e-5 s."""
    t = 0.0037 + np.arange(800) * DT
    heights, periods = zero_upcrossing_waves(t, 0.5 * H * np.cos(SIGMA * t - 1.0))
    assert len(heights) == len(periods) == 9
    assert np.all(np.abs(heights - H) <= H * (1 - math.cos(SIGMA * DT / 2)) + 1e-15)
    assert np.all(np.abs(periods - T) < 1e-5)


def test_zero_upcrossing_hysteresis():
    """A wiggle at a zero crossing that dips below zero by 1 mm splits a wave without
    hysteresis into a 2 mm wave and a full one, and does not with a 4 mm threshold (the
    analysis uses 0.1 A1 = 4 mm): the periods stay T to within the 2 sample shift (0.02 s)."""
    t = np.arange(0.0, 4.0, DT)
    eta = 0.04 * np.cos(SIGMA * t - 1.0)
    n_clean = len(zero_upcrossing_waves(t, eta)[0])
    assert n_clean == 4
    i = np.flatnonzero((eta[:-1] < 0) & (eta[1:] >= 0))[1] + 1   # just after an up-crossing
    eta[i + 1] = -0.001
    heights, _ = zero_upcrossing_waves(t, eta)
    assert len(heights) == n_clean + 1 and heights.min() < 0.003
    heights, periods = zero_upcrossing_waves(t, eta, threshold=0.004)
    assert len(heights) == n_clean and np.allclose(periods, T, atol=2 * DT)


def test_analyze_run_recovers_known_wave(analysed):
    """analyze_run recovers the known height factor, phase lag, a2/a1 and period at the two
    gauges with developed waves. Tolerances against the 0.2 mm noise over N = 240-400 samples:
    the fit's amplitude and phase errors have standard deviation noise sqrt(2/N) = 1.4e-5 m,
    i.e. 4e-4 of a1 (phase: 4e-4 rad) and 0.3 % of a2; the tolerances (phase 5e-3 rad, a2/a1
    2 %) are over 6 of them. The zero up-crossing height is biased up by the noise at crest
    and trough (about +1.3 sd each, the max of the few samples within noise of the extreme):
    +0.7 %, plus 0.1 % for sampling: tolerance 1.5 %. The period from 2-4 crossing spacings,
    each crossing timed to noise / slope = 0.7 ms: tolerance 2 ms."""
    path, stokes = analysed
    a1_th, a2_th = stokes2_amplitudes(H, T, D)
    a1_f, a2_f = stokes2_amplitudes(FACTOR * H, T, D)
    for name, x in (("g1", 1.0), ("g2", 2.0)):
        g = stokes[name]
        t0, t1, n = analysis_window(x, WAVE, T_END)
        assert g["x"] == x and g["t_window"] == [t0, t1] and g["n_waves"] == n >= 2
        assert g["H_theory"] == H and g["a1_theory"] == a1_th and g["a2_theory"] == a2_th
        assert g["ratio"] == pytest.approx(FACTOR, abs=0.015), name
        assert g["ratio"] == pytest.approx(g["H_measured"] / H)
        assert g["phase_lag_rad"] == pytest.approx(LAG, abs=5e-3), name
        assert g["phase2_lag_rad"] == pytest.approx(2 * LAG, abs=0.02), name
        assert g["a1"] == pytest.approx(a1_f, rel=2e-3), name
        assert g["a2"] / g["a1"] == pytest.approx(a2_f / a1_f, rel=0.02), name
        assert g["a2"] / g["a2_theory"] == pytest.approx(FACTOR ** 2, rel=0.02), name
        assert g["T_measured"] == pytest.approx(T, abs=2e-3), name
        assert abs(g["eta_mean"]) < 1e-4
    # stored in summary.json as returned, beside the keys that were there
    summary = load_summary(path)
    assert summary["stokes"] == stokes and summary["wave"] == WAVE


def test_near_paddle_gauge_beside_wavemaker_theory(tmp_path):
    """A gauge inside the evanescent zone (0.2 m < 2.5 d) is flagged near_paddle and carries
    linear wavemaker theory's first harmonic there, the paddle's modes included
    (waves.theory.piston_near_field: 1.098 H/2 at 0.2 m, lag 0.027 rad); those past it do not,
    and only they enter the height decay."""
    make_run(tmp_path, gauge_x=(0.2, 1.0, 2.0))
    stokes = analyze_run(tmp_path)
    near, far = stokes["g1"], stokes["g2"]
    gain, lag = piston_near_field(T, D, 0.2)
    assert near["near_paddle"] and near["a1_near_field"] == pytest.approx(gain * near["a1_theory"])
    assert near["phase_lag_near_field_rad"] == pytest.approx(lag)
    assert gain == pytest.approx(1.098, abs=1e-3)
    assert "near_paddle" not in far and "a1_near_field" not in far
    assert stokes["height_decay"]["gauges_x"] == [1.0, 2.0]
    assert plot_stokes(tmp_path).stat().st_size > 0  # draws the near-field theory at g1


def test_short_window_is_flagged(analysed):
    """A gauge at 2.9 m sees developed waves only from 8.43 s: one whole period before the
    record ends at 10 s, fewer than 2, so it has a note and no numbers."""
    _, stokes = analysed
    assert stokes["g3"] == {"x": 2.9, "note": "window too short"}


def test_spatial_profile(analysed):
    """The profile is taken at the latest snapshot inside every gauge window (9.6 s, not
    6.0 s, which is before g2's window), over x from 2 d = 0.8 m to 2h before the end of the
    fluid. Its rms error against Stokes II must equal that of the known synthetic surface,
    computed here on a dense grid (the lag and the lower height make 8.5 mm), within 0.5 mm:
    gauges.free_surface finds this lattice's surface to 0.13 mm rms, 0.26 mm at worst
    (curvature smoothed over the kernel's 2h = 5 cm, the dx/8 search grid). H_ratio, the mean
    zero up-crossing height along x over H, is FACTOR within 1.5 %: 0.26 mm at crest and
    trough is 0.7 % of 74 mm, and sampling the crest every dx = 2 cm loses 0.2 %."""
    _, stokes = analysed
    prof = stokes["profile"]
    assert prof["t"] == 9.6 and prof["file"] == "snapshots/00001.npz"
    xa, xb = prof["x_window"]
    assert xa == pytest.approx(2 * D) and xb == pytest.approx(LENGTH - DX / 2 - 1.3 * DX * 2)
    x = np.linspace(xa, xb, 4000)
    rms = np.sqrt(np.mean((synthetic_eta(x, 9.6) - stokes2_eta(x, 9.6, H, T, D)) ** 2))
    assert prof["rms_error"] == pytest.approx(rms, abs=5e-4)
    assert prof["H_ratio"] == pytest.approx(FACTOR, abs=0.015)


def test_profile_falls_back_to_last_snapshot(tmp_path):
    """With no snapshot inside the gauge windows the last one (5.0 s) is used; at 5.0 s the
    front of developed waves, c_g (t - 3 T - 2 T) = 0.66 m, has not reached 2 d = 0.8 m, so
    the profile says so and has no numbers. One gauge, no noise."""
    make_run(tmp_path, gauge_x=(1.0,), snapshot_times=(3.0, 5.0), noise=0.0)
    prof = analyze_run(tmp_path)["profile"]
    assert prof["t"] == 5.0 and prof["note"] == "no developed waves at this time"
    assert "rms_error" not in prof


def test_stokes_png_written(analysed):
    """stokes.png is written into the run directory: a non-empty PNG file."""
    path, _ = analysed
    plot_stokes(path)
    data = (path / "stokes.png").read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n" and len(data) > 10_000


def test_profile_stops_at_absorber_and_beach(tmp_path):
    """The profile's comparison region ends where the waves stop being the flume's free
    waves: at the damping zone's start (summary.json absorber.start, 2.0 m here) and at the
    beach toe (summary.json beach.toe, 1.8 m), whichever comes first."""
    rd = make_run(tmp_path, gauge_x=(1.0,), snapshot_times=(9.6,), noise=0.0)
    rd.update_summary(absorber={"start": 2.0, "end": 3.0})
    assert analyze_run(tmp_path)["profile"]["x_window"][1] == 2.0
    rd.update_summary(beach={"toe": 1.8, "slope": 0.1})
    assert analyze_run(tmp_path)["profile"]["x_window"][1] == 1.8


def test_reflected_waves_end_the_window(tmp_path):
    """Waves reflected by the damping zone at 2.5 m (the middle of the 3 T ramp leaving at
    1.2 s, out and back at c_g = 0.655 m/s) reach a gauge at 1 m at 1.2 + 4 / c_g = 7.30 s:
    the window ends there (to round-off), holding the whole periods before it."""
    rd = make_run(tmp_path, gauge_x=(1.0,), snapshot_times=(9.6,), noise=0.0)
    rd.update_summary(absorber={"start": 2.5, "end": 3.0})
    g = analyze_run(tmp_path)["g1"]
    t_refl = 0.5 * 3 * T + (2 * 2.5 - 1.0) / group_velocity(T, D)
    assert reflection_free_end(1.0, load_summary(tmp_path)) == pytest.approx(t_refl, abs=1e-12)
    assert g["t_window"][1] == pytest.approx(t_refl, abs=1e-12) and g["n_waves"] == 2


def test_paddle_power(tmp_path):
    """A paddle moving with U = U0 cos(sigma t) under a force F = F0 + F1 cos(sigma t - psi)
    does the mean work F1 U0 cos(psi) / 2 per unit time; over whole periods the trapezoidal
    mean of F U samples every 0.01 s (T/80) is exact to the sampling error of a smooth
    periodic integrand, far below the 1e-6 relative tolerance. The efficiency is that power
    over the energy flux rho g H^2 c_g / 8 of the target wave."""
    make_run(tmp_path, gauge_x=(1.0,), snapshot_times=(9.6,), noise=0.0)
    t = np.round(np.arange(round(T_END / DT) + 1) * DT, 10)
    U0, F0, F1, psi = 0.12, 784.8, 60.0, 0.4
    U, F = U0 * np.cos(SIGMA * t), F0 + F1 * np.cos(SIGMA * t - psi)
    np.savetxt(tmp_path / "paddle.csv", np.column_stack([t, 0.02 * np.sin(SIGMA * t), U, F]),
               fmt="%.17g", delimiter=",", header="t,X,U,F", comments="")
    res = analyze_run(tmp_path)["paddle"]
    assert res["mean_power"] == pytest.approx(F1 * U0 * np.cos(psi) / 2, rel=1e-6)
    flux = 1000.0 * 9.81 * H**2 * group_velocity(T, D) / 8
    assert res["efficiency"] == pytest.approx(res["mean_power"] / flux, rel=1e-12)
    assert res["n_periods"] >= 2


def test_phase_trend_against_third_order(tmp_path):
    """Gauges recording one wave whose phase leads linear theory by 0.2 rad per metre give a
    measured lead of 0.2 rad/m (a least-squares slope through exact phases: to round-off, and
    to the fit's 4e-4 rad phase noise with the gauge noise: 1e-3 rad/m over 1 m spacing),
    reported beside the third-order Stokes lead k - k3(H) for the measured height."""
    lead = 0.2
    rd = make_run(tmp_path, gauge_x=(1.0, 1.5, 2.0), snapshot_times=(9.6,))
    t, names, eta = read_gauges(rd.gauges_path)
    cols = [synthetic_eta(x, t + lead * x / SIGMA) for x in (1.0, 1.5, 2.0)]
    np.savetxt(rd.gauges_path, np.column_stack([t] + cols), fmt="%.6f", delimiter=",",
               header="t," + ",".join(names), comments="")
    trend = analyze_run(tmp_path)["phase_trend"]
    assert trend["lead_per_m"] == pytest.approx(lead, abs=1e-3)
    H_mean = trend["H_mean"]
    assert trend["lead_per_m_third_order"] == pytest.approx(
        wavenumber(T, D) - third_order_wavenumber(H_mean, T, D), rel=1e-12)


def test_height_decay_against_viscosity(tmp_path):
    """A wave whose height falls as exp(-0.04 x) along the gauges past the evanescent zone
    loses 0.04 of it per metre (least squares through the zero up-crossing heights; the gauge
    noise and the crests sampled 80 times a period leave 2.5e-4 1/m, 1e-3 allowed, against the
    1-5e-2 1/m the flume runs lose); beside it the
    viscous share 2 nu k^2 / c_g for the case's nu plus alpha h c0 / 8 (Lamb; Monaghan 2005),
    exactly. A run without case.toml has no viscosity to compare with."""
    beta = 0.04
    gauge_x = (1.0, 1.5, 2.0, 2.5)
    rd = make_run(tmp_path, gauge_x=gauge_x, snapshot_times=(9.6,))
    summary = load_summary(tmp_path)
    rd.write_summary({**summary, "c0": 20.0})
    rd.write_case({"numerics": {"nu": 1e-4, "alpha": 0.01}})
    t, names, eta = read_gauges(rd.gauges_path)
    cols = [np.exp(-beta * x) * synthetic_eta(x, t) for x in gauge_x]
    np.savetxt(rd.gauges_path, np.column_stack([t] + cols), fmt="%.6f", delimiter=",",
               header="t," + ",".join(names), comments="")
    decay = analyze_run(tmp_path)["height_decay"]
    assert decay["gauges_x"] == list(gauge_x)
    assert decay["per_m"] == pytest.approx(beta, abs=1e-3)
    nu = 1e-4 + 0.01 * 1.3 * DX * 20.0 / 8
    assert decay["nu"] == pytest.approx(nu, rel=1e-12)
    assert decay["viscous_per_m"] == pytest.approx(
        2 * nu * wavenumber(T, D) ** 2 / group_velocity(T, D), rel=1e-12)
    (tmp_path / "case.toml").unlink()
    assert analyze_run(tmp_path)["height_decay"]["viscous_per_m"] is None
