"""Incident and reflected waves (analysis.reflection) on synthetic run directories.

The synthetic sea state is the Fig. 4 flume's wave (T = 0.8 s, d = 0.4 m: k = 6.366 rad/m,
L = 0.987 m) in front of a partly reflecting end: an incident linear wave of amplitude
a_I = 30 mm and a reflected one of a_R = 9 mm (Kr = 0.3, about what a 1/5 beach sends back),
with arbitrary phases, "measured" at gauges sampled every 0.01 s (80 samples a period) for
20 s. gauges.csv is written with 17 significant digits so that noise-free records are exact
to round-off (the run loop writes 1 um, which would limit the exactness checks to 1e-5).
"""

import math

import numpy as np
import pytest

from taichi_sph.analysis.reflection import (
    SIN_MIN,
    analyze_reflection,
    battjes_kr,
    goda_suzuki,
    harmonic_coefficients,
    mansard_funke,
)
from taichi_sph.case.loading import validate
from taichi_sph.case.schema import CaseError
from taichi_sph.rundir import RunDir, load_summary
from taichi_sph.viz.html_report import write_report
from taichi_sph.viz.reflection_plot import plot_reflection
from taichi_sph.waves.theory import (
    angular_frequency,
    deep_water_wavelength,
    group_velocity,
    stokes2_amplitudes,
    wavelength,
    wavenumber,
)

T, D = 0.8, 0.4
SIGMA, K, L = angular_frequency(T), wavenumber(T, D), wavelength(T, D)
A_I, A_R = 0.03, 0.009            # incident and reflected amplitudes [m]
E_I, E_R = 0.7, -1.9              # their phases [rad]
DT, T_END, LENGTH = 0.01, 20.0, 3.0
WAVE = {"H": 2 * A_I, "H0": None, "T": T, "d": D, "k": K, "L": L, "stroke": 0.03,
        "m1": 1.86, "order": 2, "ramp_periods": 3.0}
FLAT_BED = [{"name": "bed", "points": [[0.0, 0.0], [LENGTH, 0.0]], "moving": False}]


def synthetic_eta(x, t, bound=False):
    """a_I cos(k x - sigma t + e_I) + a_R cos(k x + sigma t + e_R), plus (bound=True) each
    wave's bound Stokes 2nd harmonic, a2 cos(2 (phase)), travelling with its primary at 2k."""
    th_i = K * x - SIGMA * np.asarray(t) + E_I
    th_r = K * x + SIGMA * np.asarray(t) + E_R
    eta = A_I * np.cos(th_i) + A_R * np.cos(th_r)
    if bound:
        eta = eta + stokes2_amplitudes(2 * A_I, T, D)[1] * np.cos(2 * th_i) \
            + stokes2_amplitudes(2 * A_R, T, D)[1] * np.cos(2 * th_r)
    return eta


def expected_phases(x1):
    """Phases at gauge x1 in the convention eta(x1, t) = a cos(sigma t - phase), wrapped."""
    return (math.remainder(K * x1 + E_I, 2 * math.pi),
            math.remainder(-K * x1 - E_R, 2 * math.pi))


def make_run(path, gauge_x, *, names=("g1", "g2"), where="summary", noise=0.0, seed=0,
             t_end=T_END, bound=False, beach=None, walls=FLAT_BED, wave=WAVE):
    """A run directory (docs/run_directory.md) with synthetic gauge records; the reflection
    gauges ``names`` in summary.json (where="summary"), in case.toml (where="case") or
    nowhere (where=None)."""
    rd = RunDir(path)
    rd.create()
    gauges = [{"name": f"g{i + 1}", "x": x} for i, x in enumerate(gauge_x)]
    summary = {"case": "synthetic", "dx": 0.02, "h": 0.026, "t": t_end, "t_end": t_end,
               "status": "completed", "still_water_level": D, "beach": beach,
               "walls": walls, "domain": {"x_min": -0.05, "x_max": LENGTH, "y_min": 0.0,
                                          "y_max": 0.6},
               "snapshots": [], "gauges": gauges, "wave": wave}
    if where == "summary":
        summary["reflection"] = {"gauges": list(names)}
    rd.write_summary(summary)
    case = {"case": {"name": "synthetic"}}
    if where == "case":
        case["reflection"] = {"gauges": list(names)}
    rd.write_case(case)
    t = np.round(np.arange(round(t_end / DT) + 1) * DT, 10)
    rng = np.random.default_rng(seed)
    cols = [synthetic_eta(g["x"], t, bound) + noise * rng.standard_normal(len(t))
            for g in gauges]
    np.savetxt(rd.gauges_path, np.column_stack([t] + cols), fmt="%.17g", delimiter=",",
               header="t," + ",".join(g["name"] for g in gauges), comments="")
    return rd


def assert_recovered(block, x1, rel=1e-9):
    first = block["harmonics"][0]
    ph_i, ph_r = expected_phases(x1)
    assert first["n"] == 1 and first["k"] == K
    assert first["a_I"] == pytest.approx(A_I, rel=rel)
    assert first["a_R"] == pytest.approx(A_R, rel=rel)
    assert math.remainder(first["phase_I"] - ph_i, 2 * math.pi) == pytest.approx(0, abs=rel)
    assert math.remainder(first["phase_R"] - ph_r, 2 * math.pi) == pytest.approx(0, abs=rel)
    assert block["H_incident"] == pytest.approx(2 * A_I, rel=rel)
    assert block["H_reflected"] == pytest.approx(2 * A_R, rel=rel)
    assert block["Kr"] == pytest.approx(A_R / A_I, rel=rel)


def test_two_gauges_exact(tmp_path):
    """Goda & Suzuki: two noise-free gauges a quarter wavelength apart (dl = 0.25 m = 0.253 L)
    give back a_I, a_R and both phases exactly, to 1e-9 relative (round-off: the fit and the
    separation are exact for a sum of harmonics). The window is the stated rule: from when
    the developed waves reflected by the end wall reach the nearer gauge (11.63 s) to the end,
    whole periods (12-20 s), and the block is stored in summary.json as returned. The
    2nd harmonic (k_2 = 25.15 rad/m, |sin k_2 dl| = 0.005) is too near singular: a note."""
    make_run(tmp_path, (1.0, 1.25))
    block = analyze_reflection(tmp_path)
    assert_recovered(block, 1.0)
    assert block["window"] == pytest.approx([12.0, T_END], abs=1e-9)
    assert block["n_periods"] == 10
    assert block["method"] == "Goda & Suzuki (1976), 2 gauges"
    assert block["gauges"] == ["g1", "g2"] and block["x"] == [1.0, 1.25]
    assert "note" in block["harmonics"][1] and "a_I" not in block["harmonics"][1]
    assert load_summary(tmp_path)["reflection"] == block
    assert "Kr_battjes" not in block          # no beach


def test_three_gauges_exact(tmp_path):
    """Mansard & Funke: three noise-free gauges (1.0, 1.2, 1.5 m) give back a_I, a_R and the
    phases to 1e-9 relative, and two free waves explain the records completely (misfit below
    1e-9). Gauge names read from case.toml when summary.json has none (the run loop does not
    copy the [reflection] section yet)."""
    make_run(tmp_path, (1.0, 1.2, 1.5), names=("g1", "g2", "g3"), where="case")
    block = analyze_reflection(tmp_path)
    assert_recovered(block, 1.0)
    assert block["method"] == "Mansard & Funke (1980), least squares over 3 gauges"
    assert block["harmonics"][0]["misfit"] < 1e-9
    assert load_summary(tmp_path)["reflection"]["gauges"] == ["g1", "g2", "g3"]


def test_least_squares_with_two_gauges_is_goda_suzuki():
    """With two gauges the least-squares system is square, so Mansard & Funke's solution is
    Goda & Suzuki's: equal to 1e-12 (round-off) for arbitrary coefficients and spacing."""
    Z = np.array([0.021 - 0.013j, -0.008 + 0.027j])
    x, k = [0.7, 1.03], 6.1
    gs = goda_suzuki(Z[0], Z[1], k, x[1] - x[0])
    mf = mansard_funke(Z, x, k)
    assert abs(gs[0] - mf[0]) < 1e-12 and abs(gs[1] - mf[1]) < 1e-12 and mf[2] < 1e-12


def _noise_sd(x, n_samples, s):
    """Standard deviation of a_I and a_R for white gauge noise s (module docstring):
    s sqrt(N / (2 N_s sum_{p<q} sin^2(k dl_pq)))."""
    pairs = [(a, b) for i, a in enumerate(x) for b in x[i + 1:]]
    return s * math.sqrt(len(x) / (2 * n_samples * sum(math.sin(K * (b - a)) ** 2
                                                         for a, b in pairs)))


@pytest.mark.parametrize("x", [(1.0, 1.25), (1.0, 1.2, 1.5)])
def test_noise_statistics(x):
    """With white gauge noise s = 1 mm (3 % of a_I) on 17 periods (N_s = 1361 samples) the
    first-harmonic coefficients A, B of each gauge have variance 2 s^2 / N_s, so a_I and a_R
    scatter with sd = s sqrt(N / (2 N_s sum sin^2(k dl))) = 27 um (2 gauges) and 25 um (3).
    Over 400 noise realisations the observed sd of a_I and a_R matches that to 15 % (the
    sampling error of an sd from 400 draws is 3.5 %, so 15 % is over 4 of them) and the mean
    error is within 4 sd / sqrt(400) (the estimate is unbiased to first order; the bias of
    |P| from noise along the other axis, sd^2 / (2 a), is below 1e-7 m, far below)."""
    rng = np.random.default_rng(7)
    t = np.round(np.arange(640, 2001) * DT, 10)        # the 17-period window 6.4-20 s
    clean = [synthetic_eta(xj, t) for xj in x]
    s, runs = 1e-3, 400
    a = np.empty((runs, 2))
    for r in range(runs):
        Z = [harmonic_coefficients(t, c + s * rng.standard_normal(len(t)), T)[1][0]
             for c in clean]
        P_I, P_R, _ = mansard_funke(Z, x, K)
        a[r] = abs(P_I), abs(P_R)
    sd = _noise_sd(x, len(t), s)
    assert np.std(a, axis=0, ddof=1) == pytest.approx([sd, sd], rel=0.15)
    assert np.all(np.abs(a.mean(axis=0) - [A_I, A_R]) < 4 * sd / math.sqrt(runs))


def test_noise_in_a_run(tmp_path):
    """One noisy run (s = 1 mm, 3 gauges, the default window 12-20 s: N_s = 801 samples): a_I
    and a_R within 4 sd (sd = 33 um by the previous test's formula) of the true values, Kr
    within (1 + Kr) 4 sd / a_I = 0.0057 (the errors of a_R and of Kr a_I add at worst), and the
    reported standard error a_se, from the fits' residual rms, within 5 % of sd (the rms of
    2400 residuals is known to 1.5 %)."""
    make_run(tmp_path, (1.0, 1.2, 1.5), names=("g1", "g2", "g3"), noise=1e-3, seed=3)
    block = analyze_reflection(tmp_path)
    first = block["harmonics"][0]
    assert block["window"] == pytest.approx([12.0, 20.0], abs=1e-9)
    sd = _noise_sd((1.0, 1.2, 1.5), 801, 1e-3)
    assert abs(first["a_I"] - A_I) < 4 * sd and abs(first["a_R"] - A_R) < 4 * sd
    assert block["Kr"] == pytest.approx(A_R / A_I, abs=(1 + A_R / A_I) * 4 * sd / A_I)
    assert first["a_se"] == pytest.approx(sd, rel=0.05)


def test_bound_second_harmonic(tmp_path):
    """Each wave's bound Stokes 2nd harmonic (3.0 mm and 0.27 mm, travelling at 2k with its
    primary) changes the first-harmonic a_I, a_R and Kr by nothing but round-off (1e-9
    relative): the harmonics are fitted together over whole periods, where they are
    orthogonal. The 2nd harmonic itself is separated as free waves of k_2 = k(T/2) =
    25.15 rad/m, not 2k = 12.73: two such waves cannot explain a bound harmonic, and the
    3-gauge misfit says so: 0.07 of the fitted amplitude (three gauges leave one complex
    degree of freedom to see it), against round-off (1e-9, first test) for free waves; the
    check is > 0.01."""
    make_run(tmp_path, (1.0, 1.2, 1.5), names=("g1", "g2", "g3"), bound=True)
    block = analyze_reflection(tmp_path)
    assert_recovered(block, 1.0)
    second = block["harmonics"][1]
    assert second["n"] == 2 and second["k"] == pytest.approx(wavenumber(T / 2, D))
    assert second["misfit"] > 0.01


@pytest.mark.parametrize("dl_over_l, refused", [(0.5, True), (0.5 + 0.025, True),
                                                (1.0, True), (0.5 + 0.04, False)])
def test_bad_spacing_refused(tmp_path, dl_over_l, refused):
    """The two-gauge method divides by sin(k dl): at dl = L/2 or L it is singular and refused
    with a one-line ValueError naming the gauges, the spacing, L and the limit; at
    dl = 0.525 L, |sin k dl| = 0.156 < 0.2, also refused; at 0.54 L (0.249) it is analysed,
    with a warning that this is outside Goda & Suzuki's 0.05 < dl/L < 0.45 (mod 1/2).
    A refused analysis writes nothing into summary.json."""
    make_run(tmp_path, (1.0, 1.0 + dl_over_l * L))
    if refused:
        with pytest.raises(ValueError) as err:
            analyze_reflection(tmp_path)
        msg = str(err.value)
        assert "\n" not in msg
        for needle in ("g1", "g2", f"{dl_over_l * L:.4g} m", f"L = {L:.4g} m", str(SIN_MIN),
                       "Goda & Suzuki"):
            assert needle in msg, needle
        assert load_summary(tmp_path)["reflection"] == {"gauges": ["g1", "g2"]}
    else:
        block = analyze_reflection(tmp_path)
        assert block["Kr"] == pytest.approx(A_R / A_I, rel=1e-9)
        assert any("Goda & Suzuki" in w for w in block["warnings"])


def test_three_gauges_spacing(tmp_path):
    """Three gauges L/2 apart are singular in every pair (D = 4 sum sin^2 = 0): refused,
    naming all three. One good pair is enough: 1.0, 1.0 + L/2 and 1.25 m (sin = 1.0 for
    g1-g3) is analysed, and exact (1e-9)."""
    make_run(tmp_path, (1.0, 1.0 + L / 2, 1.0 + L), names=("g1", "g2", "g3"))
    with pytest.raises(ValueError, match=r"g1, g2, g3: every pair's spacing"):
        analyze_reflection(tmp_path)
    make_run(tmp_path, (1.0, 1.0 + L / 2, 1.25), names=("g1", "g2", "g3"))
    assert_recovered(analyze_reflection(tmp_path), 1.0)


@pytest.mark.parametrize("where, names", [(None, ()), ("case", ()), ("summary", ())])
def test_no_reflection_gauges(tmp_path, where, names):
    """A case that names no reflection gauges (no [reflection] section, or an empty list in
    case.toml or summary.json) gets no analysis: None, and summary.json is not rewritten."""
    rd = make_run(tmp_path, (1.0, 1.25), names=names, where=where)
    before = rd.summary_path.read_bytes()
    assert analyze_reflection(tmp_path) is None
    assert rd.summary_path.read_bytes() == before
    assert plot_reflection(tmp_path) is None


def test_short_window_note(tmp_path):
    """A 10 s record leaves floor((10 - 6.29) / 0.8) = 4 whole periods at a farthest gauge at
    1.5 m (developed from 2.4 + 1.5 / c_g + 1.6 = 6.29 s) and 3 at 2.0 m (from 7.05 s): 4
    are analysed, 3 give a note and no numbers."""
    make_run(tmp_path, (1.25, 1.5), t_end=10.0)
    assert analyze_reflection(tmp_path)["n_periods"] == 4
    make_run(tmp_path, (1.25, 2.0), t_end=10.0)
    block = analyze_reflection(tmp_path)
    assert block["n_periods"] == 3 and "window too short" in block["note"]
    assert "Kr" not in block and "harmonics" not in block


def test_explicit_window_and_reflection_arrival(tmp_path):
    """The reflected train from the end wall at 3 m is developed at the nearer gauge (1 m)
    from ramp + (3 + 2) m / c_g + 2 T = 11.63 s (over a flat bed the travel-time integral is
    exact: 1e-9 relative). A 20 s record holds 10 whole periods after it: the default window
    is those, 12-20 s, with no warning. A 14 s record holds 2: the window goes back to the
    developed incident waves (from 6.0 s, 10 periods) and warns that Kr may be too low. A
    window given by the caller is kept whole: 10 periods, 12-20 s (to 1e-12 s)."""
    make_run(tmp_path, (1.0, 1.25))
    t_refl = 3 * T + (2 * LENGTH - 1.0) / group_velocity(T, D) + 2 * T
    block = analyze_reflection(tmp_path)
    assert block["t_reflected"] == pytest.approx(t_refl, rel=1e-9)
    assert block["window"] == pytest.approx([12.0, 20.0], abs=1e-9) and not block["warnings"]
    assert block["window_rule"].startswith("from the arrival of the developed reflected")
    make_run(tmp_path, (1.0, 1.25), t_end=14.0)
    block = analyze_reflection(tmp_path)
    assert block["n_periods"] == 10
    assert any("before the developed reflected waves" in w for w in block["warnings"])
    make_run(tmp_path, (1.0, 1.25))
    block = analyze_reflection(tmp_path, window=(12.0, 20.0))
    assert block["n_periods"] == 10 and block["window"] == pytest.approx([12.0, 20.0],
                                                                          abs=1e-12)
    assert block["window_rule"] == "given, trimmed to whole periods"
    assert not block["warnings"]


def test_battjes(tmp_path):
    """Battjes (1974): Kr = min(1, 0.1 xi0^2). For the paper's case 1 (m = 0.2, H0 = 0.06 m,
    L0 = 0.9992 m) xi0 = 0.816 and Kr = 0.0666; without H0 the paddle height H stands in;
    for a 1/2 slope Kr is capped at 1. Exact formulas: to 1e-12."""
    L0 = deep_water_wavelength(T)
    assert battjes_kr(0.2, 0.06, T) == pytest.approx((0.1 * 0.04 / (0.06 / L0),
                                                      0.2 / math.sqrt(0.06 / L0)), rel=1e-12)
    assert battjes_kr(0.5, 0.01, T)[0] == 1.0
    make_run(tmp_path, (1.0, 1.25), beach={"toe": 2.0, "slope": 0.2},
             walls=[{"name": "bed", "points": [[0.0, 0.0], [2.0, 0.0], [5.0, 0.6]],
                     "moving": False}], wave=WAVE | {"H0": 0.06})
    block = analyze_reflection(tmp_path)
    assert (block["Kr_battjes"], block["xi0"]) == pytest.approx(battjes_kr(0.2, 0.06, T),
                                                                rel=1e-12)
    make_run(tmp_path, (1.0, 1.25), beach={"toe": 2.0, "slope": 0.2})
    assert analyze_reflection(tmp_path)["Kr_battjes"] == pytest.approx(
        battjes_kr(0.2, WAVE["H"], T)[0], rel=1e-12)


def test_unknown_gauge_refused(tmp_path):
    """A reflection gauge that is not among the run's gauges is a one-line ValueError."""
    make_run(tmp_path, (1.0, 1.25), names=("g1", "g7"))
    with pytest.raises(ValueError, match="g7 not in summary.json gauges"):
        analyze_reflection(tmp_path)


def test_postprocess_records_a_refusal(tmp_path):
    """After a run a refused analysis does not stop the other outputs: its reason goes into
    summary.json's reflection.error (with the gauges), with a warning."""
    from taichi_sph.postprocess import _reflection

    make_run(tmp_path, (1.0, 1.0 + L / 2))
    with pytest.warns(UserWarning, match="reflection analysis refused"):
        _reflection(tmp_path)
    block = load_summary(tmp_path)["reflection"]
    assert block["gauges"] == ["g1", "g2"] and "|sin(k dl)|" in block["error"]


def test_figure_and_report(tmp_path):
    """reflection.png is a non-empty PNG, and the report shows the reflection numbers and
    links the figure (relative path)."""
    make_run(tmp_path, (1.0, 1.2, 1.5), names=("g1", "g2", "g3"), noise=1e-3)
    analyze_reflection(tmp_path)
    path = plot_reflection(tmp_path)
    data = path.read_bytes()
    assert path.name == "reflection.png" and data[:8] == b"\x89PNG\r\n\x1a\n"
    assert len(data) > 10_000
    text = write_report(tmp_path).read_text(encoding="utf-8")
    for needle in ("Incident and reflected waves", "Kr = H_R / H_I", "Mansard &amp; Funke",
                   "g1, g2, g3", 'src="reflection.png"', "<caption>harmonics</caption>"):
        assert needle in text, needle


def _flume(**sections):
    raw = {"case": {"geometry": "flume"}, "geometry": {"length": 3.0},
           "wave": {"H": 0.06}, "gauges": {"x": [1.0, 1.25, 2.0]}}
    return raw | sections


def test_case_file_reflection_section():
    """The case file's [reflection] gauges: a list of names (default empty), each an
    existing gauge (g1, g2, ... in the order of gauges.x), named once, at least two; every
    failure is a one-line CaseError naming the field. gauges.x stays a list of numbers."""
    assert validate(_flume())["reflection"]["gauges"] == []
    cfg = validate(_flume(reflection={"gauges": ["g1", "g3"]}))
    assert cfg["reflection"]["gauges"] == ["g1", "g3"]
    bad = [(["g1", "g4"], "no gauge 'g4'"), (["g2"], "at least two"),
           (["g1", "g1"], "named twice"), ([1, 2], "list of names"), ("g1", "list of names")]
    for value, needle in bad:
        with pytest.raises(CaseError) as err:
            validate(_flume(reflection={"gauges": value}))
        msg = str(err.value)
        assert "'reflection.gauges'" in msg and needle in msg and "\n" not in msg, msg
    with pytest.raises(CaseError, match="list of numbers"):
        validate(_flume(gauges={"x": ["g1"]}))
