"""Incident and reflected regular waves separated from gauge records, from a run directory.

The physical question: how much of the wave that a beach (or the far end of the flume) sends
back travels seaward past the gauges. In front of a reflector the record at a gauge at x is,
harmonic by harmonic, the sum of two linear waves of the same frequency n sigma travelling in
opposite directions with the wavenumber k_n of linear dispersion at the still-water depth d
(``waves.theory.wavenumber(T / n, d)``):

    eta_n(x, t) = a_I cos(k_n x - n sigma t + e_I) + a_R cos(k_n x + n sigma t + e_R).

Fourier coefficients. Each gauge record is fitted over the window (below) by linear least
squares with eta(t) = c0 + sum_{n=1..3} (A_n cos n sigma t + B_n sin n sigma t), i.e. the
complex amplitude Z_n = A_n + i B_n with eta_n = Re(Z_n exp(-i n sigma t)). Over a whole
number of periods sampled evenly this is the discrete Fourier coefficient of the record at
n sigma; the joint fit keeps it exact when samples are missing or the sampling is uneven, and
makes a wave at another harmonic (a bound 2nd harmonic, set-up) drop out of Z_1 exactly. The
two waves at gauge j then give Z_j = P_I exp(i k x_j') + P_R exp(-i k x_j'), with
x_j' = x_j - x_1 measured from the first named gauge and P_I, P_R the incident and reflected
complex amplitudes there: a_I = |P_I|, eta_I(x_1, t) = a_I cos(n sigma t - arg P_I).

Two gauges: Goda & Suzuki (1976, "Estimation of incident and reflected waves in random wave
experiments", Proc. 15th ICCE, pp. 828-845). Two equations for two unknowns; with the gauge
spacing dl = x_2 - x_1 they solve to

    P_I = (Z_2 - Z_1 exp(-i k dl)) / (2 i sin k dl),
    P_R = (Z_1 exp(i k dl) - Z_2) / (2 i sin k dl),

which in real form is their

    a_I = sqrt((A_2 - A_1 cos k dl - B_1 sin k dl)^2 + (B_2 + A_1 sin k dl - B_1 cos k dl)^2)
          / (2 |sin k dl|),
    a_R = sqrt((A_2 - A_1 cos k dl + B_1 sin k dl)^2 + (B_2 - A_1 sin k dl - B_1 cos k dl)^2)
          / (2 |sin k dl|).

Three or more gauges: Mansard & Funke (1980, "The measurement of incident and reflected
spectra using a least squares method", Proc. 17th ICCE, pp. 154-172). P_I, P_R minimise the
sum over the N gauges of |P_I exp(i k x_j') + P_R exp(-i k x_j') - Z_j|^2: with
S = sum_j exp(2 i k x_j'), U = sum_j Z_j exp(-i k x_j') and V = sum_j Z_j exp(i k x_j'), the
normal equations give

    P_I = (N U - conj(S) V) / D,  P_R = (N V - S U) / D,
    D = N^2 - |S|^2 = 4 sum_{p<q} sin^2(k (x_q - x_p)),

which for N = 3 is equivalent to their closed-form solution (whose determinant is the same
sum of sin^2 over the three gauge pairs), and for N = 2 is Goda & Suzuki's. ``misfit`` is
the rms of the residual over the gauges relative to a_I: the part of the records that two
free waves cannot explain (noise, a bound harmonic, transients); 0 with two gauges by
construction.

Spacing rule. The two-gauge solution divides by sin k dl: it is singular where dl is a
multiple of L/2 (both gauges see the same standing-wave pattern), and an error of standard
deviation s_Z in each of A_j, B_j gives a_I and a_R one of s_Z / (sqrt(2) |sin k dl|).
The analysis refuses (ValueError, one line naming the gauges, their spacing, L and the limit)
when |sin k dl| < 0.2 (``SIN_MIN``), i.e. dl within asin(0.2) / (2 pi) = 0.032 L of a multiple
of L/2: there the error is 5 times or more that at the best spacing (dl = L/4). Goda & Suzuki
recommend 0.05 < dl/L < 0.45 (|sin k dl| > 0.31); a spacing between the two limits is
analysed with a warning. With three or more gauges D = 0 only if every pair is singular, so
the analysis refuses when every pair has |sin k dl| < 0.2, and reports the condition number
of the least-squares matrix, sqrt((N + |S|) / (N - |S|)) (10 at the two-gauge limit). The
first harmonic is refused; a singular 2nd harmonic only gets a note.

Standard error: for white noise of standard deviation s on every sample, with N_s samples in
the window, A_n and B_n each have variance 2 s^2 / N_s, and a_I, a_R each have standard
deviation s sqrt(N / (2 N_s sum_{p<q} sin^2(k dl_pq))) (s / (sqrt(N_s) |sin k dl|) for two
gauges). ``a_se`` is that, with s the rms residual of the gauges' harmonic fits.

The 2nd harmonic (bonus) is separated as two free waves of k_2 = k(T / 2). A bound Stokes
harmonic travels with its primary at 2 k_1, not k_2, so for a steep wave the 2nd-harmonic
values are not a split into free incident and reflected waves (its 3-gauge misfit says so);
it leaves the 1st harmonic untouched (the fit above).

Window rule. From the time the developed waves reach the farthest named gauge, by
``stokes.analysis_window``'s rule (ramp_periods T + x / c_g + 2 T), to the last sample,
trimmed to a whole number n of periods keeping the last ones; fewer than 4 periods
(``MIN_PERIODS``) give a note instead of numbers. A window passed by the caller is trimmed to
whole periods the same way (its end kept). ``t_reflected`` estimates when the developed
reflected train has reached every named gauge, ramp_periods T + tau(x_r) + (tau(x_r) -
tau(x_near)) + 2 T at the gauge nearest the paddle, with tau(x) the linear group-velocity
travel time over the bed from the paddle (``surf_profiles.developed_start``, the local depth)
and x_r the still-water shoreline of a beach (else the end of the bed), the far end of the
reflector. When the record holds at least ``MIN_PERIODS`` periods after t_reflected, the
window starts there instead (a Kr measured before the reflected waves are all there is too
low); otherwise the window above is kept and gets a warning saying so.

Battjes (1974, "Surf similarity", Proc. 14th ICCE, pp. 466-480) found, after Miche, that a
plane beach reflects a fraction Kr = 0.1 xi0^2 of the incident height, capped at 1, with
xi0 = m / sqrt(H0 / L0) the surf similarity of the slope m, the deep-water height H0 (wave.H0,
else wave.H) and L0 = g T^2 / (2 pi). ``Kr_battjes`` is that, for runs with a beach.
"""

from __future__ import annotations

import itertools
import math
from pathlib import Path

import numpy as np

from ..rundir import RunDir, json_safe, load_summary, read_gauges
from ..waves.breaker_formulas import iribarren
from ..waves.theory import G, angular_frequency, deep_water_wavelength, wavenumber
from .stokes import TRANSIENT_PERIODS, analysis_window, wrap_phase
from .surf_profiles import bed_profile, developed_start, shoreline

#: Smallest |sin(k dl)| accepted for a gauge pair (module docstring: spacing rule).
SIN_MIN = 0.2
#: Goda & Suzuki's recommended spacing range dl / L (module docstring).
GODA_SUZUKI_RANGE = (0.05, 0.45)
#: Fewest whole periods the window must hold.
MIN_PERIODS = 4
#: Harmonics fitted to each record (the joint fit keeps the first two exact).
N_FIT = 3
#: Harmonics separated into incident and reflected waves.
HARMONICS = (1, 2)
#: A gauge needs this fraction of finite samples in the window.
MIN_VALID = 0.5


def harmonic_coefficients(t, eta, T, n_harmonics=N_FIT):
    """Least-squares Fourier fit of eta(t) at the harmonics of the period T [s].

    eta(t) = c0 + sum_{n=1..n_harmonics} Re(Z_n exp(-i n sigma t)). Returns (c0 [m], Z
    complex array [m] of length n_harmonics (Z[0] is the 1st harmonic), rms residual [m]
    (over the samples less the fitted parameters)).
    """
    t = np.asarray(t, float)
    eta = np.asarray(eta, float)
    w = angular_frequency(T) * t
    cols = [np.ones_like(t)]
    for n in range(1, n_harmonics + 1):
        cols += [np.cos(n * w), np.sin(n * w)]
    M = np.column_stack(cols)
    c, *_ = np.linalg.lstsq(M, eta, rcond=None)
    residual = eta - M @ c
    dof = max(len(t) - M.shape[1], 1)
    return float(c[0]), c[1::2] + 1j * c[2::2], float(np.sqrt(np.sum(residual ** 2) / dof))


def spacing_quality(x, k):
    """(largest |sin(k dl)| over the gauge pairs, sum of sin^2(k dl) over the pairs,
    condition number of the least-squares matrix) for gauges at x [m], wavenumber k [rad/m]."""
    x = np.asarray(x, float)
    sines = [abs(math.sin(k * (b - a))) for a, b in itertools.combinations(x, 2)]
    N, S = len(x), abs(np.sum(np.exp(2j * k * (x - x[0]))))
    cond = math.sqrt((N + S) / (N - S)) if N - S > 1e-12 * N else math.inf
    return max(sines), float(np.sum(np.square(sines))), cond


def check_spacing(names, x, k):
    """Raise ValueError (one line) if the gauges at x [m] cannot separate waves of
    wavenumber k [rad/m]: |sin(k dl)| < SIN_MIN for the pair (two gauges) or for every pair
    (three or more). Returns a warning string when two gauges lie outside Goda & Suzuki's
    recommended range, else None."""
    L = 2.0 * math.pi / k
    best, _, _ = spacing_quality(x, k)
    lim = math.asin(SIN_MIN) / (2.0 * math.pi)
    if len(x) == 2:
        dl = abs(x[1] - x[0])
        rel = dl / L
        if best < SIN_MIN:
            raise ValueError(
                f"reflection gauges {names[0]} and {names[1]}: spacing dl = {dl:.4g} m = "
                f"{rel:.3f} L (L = {L:.4g} m) is too near a multiple of L/2 for the "
                f"two-gauge method, |sin(k dl)| = {best:.3f} < {SIN_MIN}: dl must be more "
                f"than {lim:.3f} L = {lim * L:.3g} m from every multiple of {L / 2:.4g} m "
                f"(Goda & Suzuki recommend {GODA_SUZUKI_RANGE[0]} < dl/L < "
                f"{GODA_SUZUKI_RANGE[1]})")
        if not GODA_SUZUKI_RANGE[0] < rel % 0.5 < GODA_SUZUKI_RANGE[1]:
            return (f"gauge spacing {dl:.4g} m = {rel:.3f} L is outside Goda & Suzuki's "
                    f"recommended {GODA_SUZUKI_RANGE[0]} < dl/L < {GODA_SUZUKI_RANGE[1]} "
                    f"(mod 1/2): |sin(k dl)| = {best:.3f}, the noise is amplified "
                    f"{1 / best:.1f}x")
        return None
    if best < SIN_MIN:
        spacings = ", ".join(f"{abs(b - a):.4g}" for a, b in itertools.combinations(x, 2))
        raise ValueError(
            f"reflection gauges {', '.join(names)}: every pair's spacing ({spacings} m) is "
            f"within {lim:.3f} L of a multiple of L/2 (L = {L:.4g} m; largest |sin(k dl)| = "
            f"{best:.3f} < {SIN_MIN}): the least-squares separation is singular")
    return None


def goda_suzuki(Z1, Z2, k, dl):
    """Incident and reflected complex amplitudes (P_I, P_R) [m] at gauge 1 from the Fourier
    coefficients Z1, Z2 [m] of two gauges dl [m] apart (module docstring)."""
    den = 2j * math.sin(k * dl)
    return (Z2 - Z1 * np.exp(-1j * k * dl)) / den, (Z1 * np.exp(1j * k * dl) - Z2) / den


def mansard_funke(Z, x, k):
    """Least-squares incident and reflected complex amplitudes (P_I, P_R, misfit) at x[0]
    from the Fourier coefficients Z [m] of N >= 2 gauges at x [m] (module docstring);
    misfit = rms residual over the gauges / |P_I|."""
    Z = np.asarray(Z, complex)
    xr = np.asarray(x, float) - float(x[0])
    e = np.exp(1j * k * xr)
    N, S = len(xr), np.sum(e ** 2)
    U, V = np.sum(Z / e), np.sum(Z * e)
    D = N ** 2 - abs(S) ** 2
    P_I, P_R = (N * U - np.conj(S) * V) / D, (N * V - S * U) / D
    residual = P_I * e + P_R / e - Z
    misfit = math.sqrt(float(np.mean(np.abs(residual) ** 2))) / abs(P_I) if P_I else math.nan
    return P_I, P_R, misfit


def separate(Z, x, k):
    """(P_I, P_R, misfit) at x[0]: Goda & Suzuki for two gauges (misfit None), Mansard &
    Funke for more. Z: the gauges' complex Fourier coefficients [m] at one harmonic."""
    if len(x) == 2:
        return (*goda_suzuki(Z[0], Z[1], k, x[1] - x[0]), None)
    return mansard_funke(Z, x, k)


def method_name(n_gauges: int) -> str:
    if n_gauges == 2:
        return "Goda & Suzuki (1976), 2 gauges"
    return f"Mansard & Funke (1980), least squares over {n_gauges} gauges"


def battjes_kr(slope, H0, T, g=G):
    """(Kr, xi0): Battjes' (1974) reflection of a plane beach, min(1, 0.1 xi0^2), with
    xi0 = m / sqrt(H0 / L0), L0 = g T^2 / (2 pi). slope m [-], H0 [m], T [s]."""
    xi0 = iribarren(slope, H0, deep_water_wavelength(T, g))
    return min(1.0, 0.1 * xi0 ** 2), xi0


def reflection_gauges(run_dir, summary: dict) -> list[str] | None:
    """The gauge names of the reflection analysis: summary.json ``reflection.gauges``, else
    case.toml's ``[reflection] gauges``; None when neither names any."""
    block = summary.get("reflection")
    if isinstance(block, dict) and block.get("gauges"):
        return [str(n) for n in block["gauges"]]
    if (Path(run_dir) / "case.toml").is_file():
        names = RunDir(run_dir).read_case().get("reflection", {}).get("gauges") or []
        if names:
            return [str(n) for n in names]
    return None


def reflection_window(x_far, wave, t_last, window=None):
    """(t0, t1, n_periods, rule): the window rule of the module docstring at the farthest
    gauge x_far [m], or the caller's (t0, t1) [s] trimmed to whole periods (end kept)."""
    if window is None:
        t0, t1, n = analysis_window(x_far, wave, t_last)
        return t0, t1, n, (f"developed waves at the farthest gauge (x = {x_far:g} m) to the "
                           f"end of the record, whole periods")
    T = float(wave["T"])
    t1 = min(float(window[1]), float(t_last))
    n = max(0, math.floor((t1 - float(window[0])) / T + 1e-9))
    return t1 - n * T, t1, n, "given, trimmed to whole periods"


def reflected_arrival(summary: dict, x_near: float):
    """(t [s], x_r [m]): when the developed reflected train reaches x_near (module
    docstring), or (None, None) without a still-water level."""
    wave = summary["wave"]
    T = float(wave["T"])
    swl = summary.get("still_water_level")
    if swl is None:
        return None, None
    bx, by = bed_profile(summary)
    x_r = shoreline(bx, by, float(swl)) if summary.get("beach") else float(bx[-1])
    xs = np.linspace(0.0, max(x_r, 1e-6), 801)
    depth = float(swl) - np.interp(xs, bx, by)
    floor = float(summary.get("dx") or 1e-3)
    tau = developed_start(xs, np.maximum(depth, floor), wave, floor=floor) \
        - (float(wave.get("ramp_periods") or 0.0) + 1.0) * T
    t = float(wave.get("ramp_periods") or 0.0) * T + 2.0 * tau[-1] \
        - float(np.interp(x_near, xs, tau)) + TRANSIENT_PERIODS * T
    return t, x_r


def _harmonic_entry(n, Z, x, names, T, d, n_samples, residual):
    """The separation of harmonic n from the gauges' coefficients Z [m]."""
    k = wavenumber(T / n, d)
    entry = {"n": n, "k": k, "L": 2.0 * math.pi / k}
    best, sum_sin2, cond = spacing_quality(x, k)
    entry.update(max_abs_sin=best, condition=cond)
    try:
        check_spacing(names, x, k)
    except ValueError as err:
        if n == 1:
            raise
        return entry | {"note": str(err)}
    P_I, P_R, misfit = separate(Z, x, k)
    a_I, a_R = abs(P_I), abs(P_R)
    se = residual * math.sqrt(len(x) / (2.0 * n_samples * sum_sin2))
    entry.update(a_I=a_I, a_R=a_R, Kr=a_R / a_I if a_I else math.nan,
                 phase_I=wrap_phase(np.angle(P_I)), phase_R=wrap_phase(np.angle(P_R)),
                 a_se=se, misfit=misfit)
    return entry


def analyze_reflection(run_dir, window=None) -> dict | None:
    """Separate incident and reflected waves at the case's reflection gauges; write summary
    "reflection".

    Reads summary.json (wave, gauges, reflection.gauges, beach, still_water_level) and
    gauges.csv, and case.toml's [reflection] section when summary.json names no gauges.
    Returns None (writing nothing) when no reflection gauges are named; else the
    ``reflection`` block stored in summary.json: gauges, x [m], window [t0, t1] [s],
    n_periods, window_rule, method, H_incident, H_reflected [m] (first harmonic, 2 x
    amplitude), Kr, harmonics (list of {n, k, L, a_I, a_R, Kr, phase_I, phase_R, a_se,
    misfit, max_abs_sin, condition}, phases of eta(x_1, t) = a cos(n sigma t - phase)),
    t_reflected, warnings, and Kr_battjes, xi0 with a beach; a ``note`` instead of the
    numbers when the window is too short. ``window`` = (t0, t1) [s] overrides the window rule.
    Raises ValueError for a run without waves, unknown gauges or a singular spacing.
    """
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    names = reflection_gauges(run_dir, summary)
    if not names:
        return None
    wave = summary.get("wave")
    if not wave:
        raise ValueError(f"{run_dir}: summary.json has no 'wave': not a wave run")
    if len(names) < 2:
        raise ValueError(f"reflection gauges {names}: at least two are needed")
    where = {g["name"]: float(g["x"]) for g in summary.get("gauges", [])}
    missing = [n for n in names if n not in where]
    if missing:
        raise ValueError(f"reflection gauge(s) {', '.join(missing)} not in summary.json "
                         f"gauges ({', '.join(where) or 'none'})")
    x = [where[n] for n in names]
    T, d = float(wave["T"]), float(wave["d"])
    warning = check_spacing(names, x, wavenumber(T, d))
    t, columns, eta = read_gauges(run_dir / "gauges.csv")
    column = {name: i for i, name in enumerate(columns)}
    missing = [n for n in names if n not in column]
    if missing:
        raise ValueError(f"reflection gauge(s) {', '.join(missing)} not in gauges.csv")
    t_last = float(t[-1]) if len(t) else 0.0
    t_refl, x_r = reflected_arrival(summary, min(x))
    t0, t1, n, rule = reflection_window(max(x), wave, t_last, window)
    if window is None and t_refl is not None and t_refl > t0 \
            and t_last - t_refl >= MIN_PERIODS * T - 1e-9:
        t0, t1, n, _ = reflection_window(max(x), wave, t_last, (t_refl, t_last))
        rule = ("from the arrival of the developed reflected waves at the nearest gauge to "
                "the end of the record, whole periods")
    block = {"gauges": names, "x": x, "method": method_name(len(names)), "window": [t0, t1],
             "n_periods": n, "window_rule": rule}
    harmonics, note = _separate_records(t, eta, [column[g] for g in names], x, names, wave,
                                        (t0, t1, n))
    if harmonics:
        first = harmonics[0]
        block.update(H_incident=2.0 * first["a_I"], H_reflected=2.0 * first["a_R"],
                     Kr=first["Kr"])
    if summary.get("beach") and float(summary["beach"].get("slope") or 0) > 0:
        H0 = float(wave.get("H0") or wave["H"])
        kr, xi0 = battjes_kr(float(summary["beach"]["slope"]), H0, T,
                             float(summary.get("g") or G))
        block.update(Kr_battjes=kr, xi0=xi0)
    if harmonics:
        block["harmonics"] = harmonics
    warnings = [warning] if warning else []
    if t_refl is not None:
        block["t_reflected"] = t_refl
        if t0 < t_refl - 1e-9:
            warnings.append(f"the window starts at {t0:.2f} s, before the developed reflected "
                            f"waves (from x = {x_r:.3g} m) reach {names[x.index(min(x))]} at "
                            f"about {t_refl:.2f} s: Kr may be too low")
    block["warnings"] = warnings
    if note:
        block["note"] = note
    block = json_safe(block)
    RunDir(run_dir).update_summary(reflection=block)
    return block


def _separate_records(t, eta, cols, x, names, wave, window):
    """(harmonic entries, None), or (None, note) when the window is too short or a gauge
    has too few valid samples in it."""
    T, d = float(wave["T"]), float(wave["d"])
    t0, t1, n = window
    if n < MIN_PERIODS:
        return None, (f"window too short: {n} whole periods after the waves are developed, "
                      f"{MIN_PERIODS} needed")
    inside = (t >= t0 - 1e-6 * T) & (t <= t1 + 1e-6 * T)
    Z, residuals, counts = [], [], []
    for name, c in zip(names, cols):
        e = eta[:, c]
        ok = inside & np.isfinite(e)
        if ok.sum() < MIN_VALID * inside.sum() or ok.sum() < 10 * n:
            return None, f"gauge {name}: too few valid samples in the window"
        _, z, res = harmonic_coefficients(t[ok], e[ok], T)
        Z.append(z)
        residuals.append(res)
        counts.append(int(ok.sum()))
    Z = np.array(Z)
    residual = math.sqrt(float(np.mean(np.square(residuals))))
    return [_harmonic_entry(h, Z[:, h - 1], x, names, T, d, float(np.mean(counts)), residual)
            for h in HARMONICS], None
