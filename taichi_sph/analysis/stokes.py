"""Generated waves against 2nd-order Stokes theory (the paper's Fig. 4), from a run directory.

The physical check: a piston paddle driven by the Hughes (1993) second-order motion (eq. 10)
should make, away from the paddle and once the start-up has passed, a regular wave train
that is the 2nd-order Stokes wave of the target height H and period T at the paddle depth d
(docs/references.md 1.2, ``wave_theory.stokes2_eta``). The paper finds the SPH waves a little lower
than theory and lagging it in phase near the paddle, the lag shrinking with distance. This
module measures exactly those quantities at each wave gauge, and in a spatial profile of the
free surface at one snapshot, reading only the run directory (docs/run_directory.md):
summary.json, gauges.csv and snapshots/ (the plot is ``viz.stokes_plot``'s).

Window rule (which part of a gauge record holds developed waves). At a gauge at x:

    start = ramp_periods T      the paddle's start-up ramp (wavemaker.ramp)
          + x / c_g             travel time of the wave-train front at the linear group
                                velocity at depth d (wave_theory.group_velocity)
          + 2 T                 transients of the front
    end   = the last gauge sample time, or the arrival of reflected waves if earlier:

        t_reflected(x) = ramp_periods T / 2 + (2 x_r - x) / c_g

    the middle of the ramp (waves of half the height) leaves the paddle, reaches the first
    reflector x_r (the damping zone's start, the beach toe or the end wall, whichever is
    nearest) and comes back to x, all at c_g (``reflection_free_end``),

then trimmed to a whole number n of periods, keeping the last ones: t0 = end - n T with
n = floor((end - start) / T). A gauge with n < 2 is reported as "window too short".

Phase convention (docs/references.md 1.2). The paddle motion X(t) = (S/2) sin(sigma t) makes

    eta(x, t) = (H/2) cos(k x - sigma t) + a2 cos(2 (k x - sigma t)),

with x from the paddle's rest position. At a gauge the record is fitted by linear least
squares over the window with

    eta(t) = c0 + A1 cos(sigma t - phi1) + A2 cos(2 sigma t - phi2),

for which theory gives A1 = H/2, A2 = a2, phi1 = k x, phi2 = 2 k x. The phase lag is
wrap(phi1 - k x) into (-pi, pi]: positive when the measured wave arrives later than theory
(eta_measured(t) = eta_theory(t - lag / sigma)). The 2nd-harmonic lag wrap(phi2 - 2 k x) is
2 x the 1st-harmonic one for a bound Stokes harmonic of a lagging wave; a free 2nd harmonic
shed by the paddle travels slower and makes it (and A2) vary along the flume.

Wave height and period: zero up-crossing waves of the window record (less its mean c0): the
period is the mean spacing of the up-crossings (located by linear interpolation), the height
the mean over the waves of (max - min) within each. For Stokes II the crest-to-trough height
is exactly H, so H_theory = H and ratio = H_measured / H.

Spatial profile: at the latest snapshot whose time lies inside every gauge's window (else the
last snapshot), eta(x) = gauges.free_surface(...) - still water level, compared with
stokes2_eta(x, t) where the waves are developed at that time by the same rule,
x / c_g <= t - ramp_periods T - 2 T, from x = 2 d (the paddle's evanescent modes are down to
about 1e-2 there, docs/references.md 1.5) to the first of the beach toe, the damping zone's start
and
2h before the end of the fluid. It reports the rms of eta_measured - eta_theory [m] there
(phase lag included) and the mean zero up-crossing height along x over H.

Height decay along the flume: the least-squares slope of ln H_measured over the gauges past
the evanescent zone, as the fraction of its height the wave loses per metre, beside what the
run's own viscosity takes from a progressive wave, 2 nu k^2 / c_g per metre (the amplitude of
a gravity wave in a viscous fluid decays as exp(-2 nu k^2 t), Lamb 1932 art. 348, and travels
at c_g; docs/references.md 1.8), nu being the laminar viscosity of the run's case.toml plus
the artificial viscosity's equivalent alpha h c0 / 8 (Monaghan 2005, 2D; docs/references.md
4.3). What a run loses beyond that share is the scheme's.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from ..rundir import RunDir, load_snapshot, load_summary, read_gauges
from ..sph.kinds import Kind
from ..waves.theory import (
    angular_frequency,
    group_velocity,
    piston_near_field,
    reflected_return_time,
    stokes2_amplitudes,
    stokes2_eta,
    third_order_wavenumber,
    wavenumber,
)
from .surface import free_surface

#: Transients allowed for after the front has passed a gauge [periods] (window rule).
TRANSIENT_PERIODS = 2.0
#: Fewest whole periods a gauge window must hold to be analysed.
MIN_PERIODS = 2
#: Zero up-crossing hysteresis in units of the fitted 1st-harmonic amplitude: an up-crossing
#: counts only once the record has gone below -0.1 A1 since the last one, so noise at a
#: crossing does not split a wave.
HYSTERESIS = 0.1
#: Start of the spatial-profile comparison in water depths from the paddle (docs/references.md 1.5).
PROFILE_START_DEPTHS = 2.0
#: Gauges closer to the paddle than this many depths still see its evanescent modes (their
#: amplitude is 1e-2 of the paddle's at 2 d, 1e-3 at 3 d; docs/references.md 1.5).
EVANESCENT_DEPTHS = 2.5


def near_paddle(x, wave) -> bool:
    """Whether a gauge at x [m] still sees the paddle's evanescent modes (EVANESCENT_DEPTHS)."""
    return float(x) < EVANESCENT_DEPTHS * float(wave["d"])


def wrap_phase(phi):
    """phi [rad] wrapped into (-pi, pi]."""
    w = math.remainder(float(phi), 2.0 * math.pi)  # in [-pi, pi]
    return math.pi if w == -math.pi else w


def developed_start(x, wave) -> float:
    """When developed waves reach x [m]: ramp_periods T + x / c_g + 2 T (module docstring).
    wave: summary.json's ``wave`` (uses T, d, ramp_periods)."""
    T, d = float(wave["T"]), float(wave["d"])
    if "ramp_periods" not in wave:
        raise KeyError("summary.json wave has no 'ramp_periods': cannot place the window")
    return (float(wave["ramp_periods"]) + TRANSIENT_PERIODS) * T \
        + float(x) / group_velocity(T, d)


def reflection_free_end(x, summary) -> float:
    """When waves reflected by the nearest reflector (damping zone, beach toe or end wall)
    come back to x [m] (module docstring); inf if the summary names none."""
    wave = summary["wave"]
    T, d = float(wave["T"]), float(wave["d"])
    reflectors = [(summary.get("absorber") or {}).get("start"),
                  (summary.get("beach") or {}).get("toe"),
                  (summary.get("domain") or {}).get("x_max")]
    reflectors = [float(r) for r in reflectors if r]
    if not reflectors:
        return math.inf
    return reflected_return_time(x, min(reflectors), T, d, wave.get("ramp_periods", 0.0))


def analysis_window(x, wave, t_last, t_stop=math.inf):
    """Window of developed waves at a gauge at x [m]: (t0, t1, n_periods).

    wave: summary.json's ``wave`` (uses T, d, ramp_periods). t_last: last gauge sample time
    [s]; t_stop: when reflected waves arrive (``reflection_free_end``). t1 = min(t_last,
    t_stop); n = floor((t1 - developed_start) / T) whole periods (0 if it starts after t1),
    t0 = t1 - n T (module docstring).
    """
    T = float(wave["T"])
    start = developed_start(x, wave)
    t1 = min(float(t_last), float(t_stop))
    n = max(0, math.floor((t1 - start) / T + 1e-9))
    return t1 - n * T, t1, n


def fit_harmonics(t, eta, sigma):
    """Least-squares fit eta(t) = c0 + sum_{n=1,2} A_n cos(n sigma t - phi_n).

    t [s], eta [m] arrays, sigma [rad/s]. Returns (c0, A1, phi1, A2, phi2): the mean and
    amplitudes [m], the phases [rad] wrapped into (-pi, pi]. Linear in the unknowns through
    A cos(n sigma t - phi) = A cos(phi) cos(n sigma t) + A sin(phi) sin(n sigma t).
    """
    t = np.asarray(t, float)
    eta = np.asarray(eta, float)
    w = sigma * t
    M = np.column_stack([np.ones_like(t), np.cos(w), np.sin(w), np.cos(2 * w), np.sin(2 * w)])
    c, *_ = np.linalg.lstsq(M, eta, rcond=None)
    A1, A2 = math.hypot(c[1], c[2]), math.hypot(c[3], c[4])
    phi1, phi2 = wrap_phase(math.atan2(c[2], c[1])), wrap_phase(math.atan2(c[4], c[3]))
    return float(c[0]), A1, phi1, A2, phi2


def _upcrossings(s, eta, threshold):
    """Interpolated positions where eta crosses 0 upwards, each after a dip below -threshold."""
    out, armed = [], False
    for i in range(len(eta) - 1):
        if eta[i] < -threshold:
            armed = True
        if armed and eta[i] < 0.0 <= eta[i + 1]:
            out.append(s[i] + (s[i + 1] - s[i]) * (-eta[i]) / (eta[i + 1] - eta[i]))
            armed = False
    return np.array(out)


def zero_upcrossing_waves(t, eta, threshold=0.0):
    """Zero up-crossing waves of the record eta(t): (heights [m], periods [s]) arrays.

    An up-crossing is where eta goes from < 0 to >= 0, located by linear interpolation; with
    threshold > 0 [m] it counts only after eta has been below -threshold since the previous
    one (hysteresis against noise). A wave runs from one up-crossing to the next: its period
    is their spacing, its height max - min of the samples between them. Only whole waves are
    returned (the parts before the first and after the last up-crossing are dropped). Also
    usable along x at one time (then the "periods" are wavelengths).
    """
    crests, troughs, periods = zero_upcrossing_extremes(t, eta, threshold)
    return crests - troughs, periods


def zero_upcrossing_extremes(t, eta, threshold=0.0):
    """Crest and trough of each zero up-crossing wave of eta(t): (crests [m], troughs [m],
    periods [s]) arrays, the waves as in :func:`zero_upcrossing_waves` (crest = max, trough =
    min of the samples between two up-crossings; height = crest - trough)."""
    t = np.asarray(t, float)
    eta = np.asarray(eta, float)
    tc = _upcrossings(t, eta, threshold)
    crests, troughs = [], []
    for a, b in zip(tc[:-1], tc[1:]):
        seg = eta[(t >= a) & (t <= b)]
        crests.append(seg.max() if len(seg) else np.nan)
        troughs.append(seg.min() if len(seg) else np.nan)
    return np.array(crests, float), np.array(troughs, float), np.diff(tc)


def _num(v):
    """A JSON-friendly float: None for NaN/inf."""
    v = float(v)
    return v if math.isfinite(v) else None


def _gauge_result(x, t, eta, summary, t_last):
    """The stokes entry of one gauge."""
    wave = summary["wave"]
    T, d, H = float(wave["T"]), float(wave["d"]), float(wave["H"])
    sigma, k = angular_frequency(T), wavenumber(T, d)
    t0, t1, n = analysis_window(x, wave, t_last, reflection_free_end(x, summary))
    if n < MIN_PERIODS:
        return {"x": x, "note": "window too short"}
    inside = (t >= t0 - 1e-6 * T) & (t <= t1 + 1e-6 * T)
    ok = inside & np.isfinite(eta)
    if ok.sum() < 0.5 * inside.sum() or ok.sum() < 10 * n:
        return {"x": x, "t_window": [t0, t1], "note": "too few valid samples in the window"}
    tw, ew = t[ok], eta[ok]
    c0, A1, phi1, A2, phi2 = fit_harmonics(tw, ew, sigma)
    heights, periods = zero_upcrossing_waves(tw, ew - c0, threshold=HYSTERESIS * A1)
    a1_th, a2_th = stokes2_amplitudes(H, T, d)
    H_meas = float(np.mean(heights)) if len(heights) else math.nan
    T_meas = float(np.mean(periods)) if len(periods) else math.nan
    res = {"x": x, "t_window": [t0, t1], "n_waves": n,
           "H_measured": _num(H_meas), "H_theory": H, "ratio": _num(H_meas / H),
           "a1": A1, "a1_theory": a1_th, "a2": A2, "a2_theory": a2_th,
           "phase_lag_rad": wrap_phase(phi1 - k * x),
           "phase2_lag_rad": wrap_phase(phi2 - 2.0 * k * x),
           "eta_mean": c0, "T_measured": _num(T_meas)}
    return res


def _pick_snapshot(snapshots, windows):
    """The latest snapshot with t inside every window, else the last one; None if none."""
    if not snapshots:
        return None
    inside = [s for s in snapshots
              if all(w[0] - 1e-9 <= s["t"] <= w[1] + 1e-9 for w in windows)]
    return max(inside or snapshots, key=lambda s: s["t"])


def profile_curve(run_dir: Path, summary: dict, file: str):
    """eta(x) of the snapshot ``file``: (t, xs, eta, x_hi), x_hi the end of the fluid."""
    data = load_snapshot(Path(run_dir) / file)
    return (float(data["t"]), *surface_profile(data, summary))


def surface_profile(data: dict, summary: dict):
    """eta(x) above still water of a loaded snapshot: (xs, eta, x_hi), at most 2,000 points
    from the paddle's rest position (or the first particle) to x_hi, the end of the fluid."""
    d, dx, h = float(summary["wave"]["d"]), float(summary["dx"]), float(summary["h"])
    swl = summary.get("still_water_level")
    swl = float(d if swl is None else swl)
    pos = data["pos"][data["kind"] == Kind.FLUID]
    x_lo, x_hi = max(pos[:, 0].min(), 0.0), pos[:, 0].max()
    spacing = max(dx, (x_hi - x_lo) / 2000)
    xs = np.arange(x_lo, x_hi + 1e-9, spacing)
    return xs, free_surface(pos, dx, xs, h=h) - swl, x_hi


def _profile(run_dir: Path, summary: dict, windows):
    """The stokes "profile" entry."""
    snap = _pick_snapshot(summary.get("snapshots", []), windows)
    if snap is None:
        return {"note": "no snapshot"}
    wave = summary["wave"]
    T, d, H = float(wave["T"]), float(wave["d"]), float(wave["H"])
    h = float(summary["h"])
    t, xs, eta, x_hi = profile_curve(run_dir, summary, snap["file"])
    # where the waves are developed at time t (module docstring)
    x_a = PROFILE_START_DEPTHS * d
    x_b = min(group_velocity(T, d) * (t - (float(wave["ramp_periods"]) + TRANSIENT_PERIODS) * T),
              x_hi - 2 * h)
    beach = summary.get("beach")
    if beach:
        x_b = min(x_b, float(beach["toe"]))
    absorber = (summary.get("absorber") or {}).get("start")
    if absorber:
        x_b = min(x_b, float(absorber))
    if x_b <= x_a:
        return {"t": t, "file": snap["file"], "note": "no developed waves at this time"}
    sel = (xs >= x_a) & (xs <= x_b) & np.isfinite(eta)
    theory = stokes2_eta(xs[sel], t, H, T, d)
    rms = float(np.sqrt(np.mean((eta[sel] - theory) ** 2))) if sel.any() else math.nan
    A1 = fit_harmonics(xs[sel], eta[sel], wavenumber(T, d))[1] if sel.sum() > 5 else 0.0
    heights, _ = zero_upcrossing_waves(xs[sel], eta[sel], threshold=HYSTERESIS * A1)
    H_ratio = float(np.mean(heights)) / H if len(heights) else math.nan
    return {"t": t, "file": snap["file"], "x_window": [x_a, float(x_b)],
            "rms_error": _num(rms), "H_ratio": _num(H_ratio)}


def analyze_run(run_dir) -> dict:
    """Compare a wave run with 2nd-order Stokes theory; write summary "stokes".

    Reads summary.json (wave, gauges, still_water_level, snapshots, dx, h, c0, beach,
    absorber), gauges.csv, the chosen snapshot, paddle.csv and case.toml where there are.
    Returns the ``stokes`` dict stored in summary.json: per gauge name {x, t_window, n_waves,
    H_measured, H_theory, ratio, a1, a1_theory, a2, a2_theory, phase_lag_rad, phase2_lag_rad,
    eta_mean, T_measured; near the paddle also near_paddle, a1_near_field and
    phase_lag_near_field_rad, linear wavemaker theory's first harmonic there with the
    evanescent modes, waves.theory.piston_near_field} in m, s, rad (or {x, note} when the
    window is too short), "profile"
    {t, file, x_window, rms_error, H_ratio}, "phase_trend" {gauges_x, lead_per_m,
    lead_per_m_third_order, H_mean} [rad/m], "height_decay" {gauges_x, per_m, nu,
    viscous_per_m} [1/m, m^2/s] and, with paddle.csv, "paddle". Raises ValueError for a run
    without waves.
    """
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    wave = summary.get("wave")
    if not wave:
        raise ValueError(f"{run_dir}: summary.json has no 'wave': not a wave run")
    t, names, eta = read_gauges(run_dir / "gauges.csv")
    column = {name: i for i, name in enumerate(names)}
    t_last = float(t[-1]) if len(t) else 0.0
    stokes, windows = {}, []
    for g in summary.get("gauges", []):
        name, x = g["name"], float(g["x"])
        if name not in column:
            stokes[name] = {"x": x, "note": "not in gauges.csv"}
            continue
        e = eta[:, column[name]]
        stokes[name] = res = _gauge_result(x, t, e, summary, t_last)
        if "n_waves" in res:
            windows.append(res["t_window"])
            if near_paddle(x, wave):
                res["near_paddle"] = True  # the paddle's evanescent modes are still there
                gain, lag = piston_near_field(float(wave["T"]), float(wave["d"]), x)
                res["a1_near_field"], res["phase_lag_near_field_rad"] = gain * res["a1_theory"], lag
    stokes["profile"] = _profile(run_dir, summary, windows)
    stokes["phase_trend"] = _phase_trend(stokes, wave)
    stokes["height_decay"] = _height_decay(stokes, wave, _viscosity(run_dir, summary))
    if (run_dir / "paddle.csv").exists():
        stokes["paddle"] = _paddle_power(run_dir, summary, stokes)
    RunDir(run_dir).update_summary(stokes=stokes)
    return stokes


def _phase_trend(stokes: dict, wave: dict) -> dict:
    """The measured phase lead per metre (a least-squares slope of -phase_lag over the gauges
    past the evanescent zone) against the third-order amplitude dispersion k - k3(H), H the
    mean measured height there."""
    T, d = float(wave["T"]), float(wave["d"])
    rows = _far_gauges(stokes)
    if len(rows) < 2:
        return {"note": "fewer than two gauges past the evanescent zone"}
    x = np.array([r["x"] for r in rows])
    lead = -np.unwrap([r["phase_lag_rad"] for r in rows])
    H = float(np.mean([r["H_measured"] for r in rows]))
    return {"gauges_x": x.tolist(), "lead_per_m": float(np.polyfit(x, lead, 1)[0]),
            "lead_per_m_third_order": wavenumber(T, d) - third_order_wavenumber(H, T, d),
            "H_mean": H}


def _viscosity(run_dir: Path, summary: dict) -> float | None:
    """The run's kinematic viscosity [m^2/s]: laminar nu plus the artificial viscosity's
    alpha h c0 / 8; None for a run directory without its case.toml."""
    if not (run_dir / "case.toml").exists():
        return None
    num = RunDir(run_dir).read_case().get("numerics", {})
    nu, alpha = float(num.get("nu", 0.0)), float(num.get("alpha", 0.0))
    return nu + (alpha * float(summary["h"]) * float(summary["c0"]) / 8 if alpha else 0.0)


def _height_decay(stokes: dict, wave: dict, nu: float | None) -> dict:
    """The fraction of its height the wave loses per metre over the gauges past the
    evanescent zone (-d ln H / dx, least squares), beside the viscous share 2 nu k^2 / c_g."""
    rows = _far_gauges(stokes)
    if len(rows) < 2:
        return {"note": "fewer than two gauges past the evanescent zone"}
    x = [r["x"] for r in rows]
    T, d = float(wave["T"]), float(wave["d"])
    viscous = None if nu is None else 2 * nu * wavenumber(T, d) ** 2 / group_velocity(T, d)
    return {"gauges_x": x, "per_m": decay_per_metre(x, [r["H_measured"] for r in rows]),
            "nu": nu, "viscous_per_m": viscous}


def decay_per_metre(x, heights) -> float:
    """-d ln H / dx [1/m], least squares: the fraction of its height a wave loses per metre."""
    return -float(np.polyfit(np.asarray(x, float), np.log(heights), 1)[0])


def _far_gauges(stokes: dict) -> list[dict]:
    """The gauge results past the paddle's evanescent zone that measured a height."""
    return [r for r in stokes.values() if isinstance(r, dict) and "n_waves" in r
            and not r.get("near_paddle") and r.get("H_measured")]


def _paddle_power(run_dir: Path, summary: dict, stokes: dict) -> dict:
    """The paddle's mean power (F U over whole periods of developed, unreflected motion)
    against the energy flux E c_g = rho g H^2 c_g / 8 of the target wave and of the waves
    measured at each gauge past the evanescent zone: generation and propagation losses."""
    wave = summary["wave"]
    T, d, H = float(wave["T"]), float(wave["d"]), float(wave["H"])
    rho, g = float(summary.get("rho0", 1000.0)), float(summary.get("g", 9.81))
    t, _, rec = read_gauges(run_dir / "paddle.csv")
    t0, t1, n = analysis_window(0.0, wave, float(t[-1]), reflection_free_end(0.0, summary))
    if n < MIN_PERIODS:
        return {"note": "window too short"}
    sel = (t >= t0 - 1e-6 * T) & (t <= t1 + 1e-6 * T)
    power = float(np.trapezoid(rec[sel, 1] * rec[sel, 2], t[sel]) / (t[sel][-1] - t[sel][0]))
    cg = group_velocity(T, d)
    flux = rho * g * H**2 * cg / 8.0
    gauges = {name: rho * g * r["H_measured"] ** 2 * cg / 8.0 / power
              for name, r in stokes.items() if isinstance(r, dict) and r.get("H_measured")
              and not r.get("near_paddle")}
    return {"t_window": [t0, t1], "n_periods": n, "mean_power": power,
            "energy_flux_target": flux, "efficiency": power / flux,
            "measured_flux_over_power": gauges}
