"""How fast a standing wave in a closed tank rings down: the scheme's own dissipation, measured
where nothing else takes energy away (no paddle, no damping zone, no beach, free-slip walls).

The tank case starts a linear standing wave eta = a cos(kx) sin(sigma t) from a flat surface
with its velocity field (docs/references.md 1.8). Viscosity alone would make its amplitude
decay as exp(- 2 nu k^2 t) at any depth; what the run loses beyond that is numerical. A
progressive wave of the same k that lost energy at the same rate would lose height at
gamma / c_g per metre of travel, which puts the tank's rate beside the Stokes flume's loss along
its length (docs/waves.md).

Fit (plain least squares over the whole record of one gauge): eta(t) = exp(- gamma t)
(A sin sigma t + B cos sigma t) + c, linear in A, B and c for given gamma and sigma; sigma
starts from the peak of the record's spectrum and gamma from 0, then each is found in turn by
a bounded search of the residual (scipy's minimize_scalar), three rounds. The gauge is the
one nearest an antinode, where |cos kx| is largest (at least 0.7; gauges at a wall are not
used, their kernel is cut off). Reads only summary.json (``standing_wave``) and gauges.csv;
writes the block's ``measured`` part.
"""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
from scipy.optimize import minimize_scalar

from ..rundir import RunDir, load_summary, read_gauges
from ..waves.theory import group_velocity_of_wavenumber

MIN_PERIODS = 3  # a decay rate needs a few periods
ANTINODE_MIN = 0.7  # |cos kx| at the gauge used


def _linear_fit(t, eta, gamma, sigma):
    """A, B, c and the rms residual of the fit for given gamma and sigma."""
    env = np.exp(-gamma * t)
    M = np.column_stack([env * np.sin(sigma * t), env * np.cos(sigma * t), np.ones_like(t)])
    coef, *_ = np.linalg.lstsq(M, eta, rcond=None)
    return coef, float(np.sqrt(np.mean((M @ coef - eta) ** 2)))


def spectral_frequency(t, eta) -> float:
    """Angular frequency of the highest peak of the record's spectrum (zero-padded eight
    times; evenly sampled t)."""
    e = eta - eta.mean()
    n = 8 * len(e)
    spectrum = np.abs(np.fft.rfft(e * np.hanning(len(e)), n))
    f = np.fft.rfftfreq(n, t[1] - t[0])
    return 2 * math.pi * f[1 + np.argmax(spectrum[1:])]


def _minimiser(f, lo, hi) -> float:
    """The minimiser of a unimodal f on [lo, hi] (bounded Brent search, to 1e-10)."""
    return float(minimize_scalar(f, bounds=(lo, hi), method="bounded",
                                 options={"xatol": 1e-10}).x)


def fit_decay(t, eta) -> dict:
    """gamma [1/s], sigma [rad/s], the amplitude at t = 0 and the fit's rms residual [m] of a
    record eta(t) = exp(- gamma t) (A sin sigma t + B cos sigma t) + c."""
    t, eta = np.asarray(t, float), np.asarray(eta, float)
    sigma, gamma = spectral_frequency(t, eta), 0.0
    rate = 2.0 / (t[-1] - t[0])  # gamma beyond +-2 / record length is not a ring-down
    for _ in range(3):
        gamma = _minimiser(lambda g, s=sigma: _linear_fit(t, eta, g, s)[1], -rate, rate)
        sigma = _minimiser(lambda s, g=gamma: _linear_fit(t, eta, g, s)[1], 0.95 * sigma,
                           1.05 * sigma)
    (A, B, c), rms = _linear_fit(t, eta, gamma, sigma)
    return {"gamma": gamma, "sigma": sigma, "amplitude0": math.hypot(A, B), "mean": c,
            "rms_residual": rms}


def analyze_standing_wave(run_dir) -> dict:
    """Fit the ring-down at the gauge nearest an antinode; write summary "standing_wave"
    "measured": gamma and sigma against theory, the decay per period, and the flume-equivalent
    loss of height per metre, 100 gamma / c_g (in %/m), numerical and viscous."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    sw = summary.get("standing_wave")
    if not sw:
        raise ValueError(f"{run_dir}: summary.json has no 'standing_wave'")
    k, d, a, sigma_th = sw["k"], sw["d"], sw["a"], sw["sigma"]
    t, names, eta = read_gauges(run_dir / "gauges.csv")
    column = {n: i for i, n in enumerate(names)}
    gauges = [(abs(math.cos(k * g["x"])), g) for g in summary.get("gauges", [])
              if g["name"] in column and 0 < g["x"] < sw["length"]]
    best = max(gauges, key=lambda p: p[0], default=None)
    out = dict(sw)
    if best is None or best[0] < ANTINODE_MIN:
        out["measured"] = {"note": f"no gauge near an antinode (|cos kx| >= {ANTINODE_MIN})"}
    elif t[-1] < MIN_PERIODS * 2 * math.pi / sigma_th:
        out["measured"] = {"note": f"fewer than {MIN_PERIODS} periods"}
    else:
        g = best[1]
        fit = fit_decay(t, eta[:, column[g["name"]]] / math.cos(k * g["x"]))
        c_g = group_velocity_of_wavenumber(k, d)
        viscous = 2 * sw["nu"] * k**2
        T = 2 * math.pi / fit["sigma"]
        out["measured"] = {
            "gauge": g["name"], "x": g["x"], "window": [float(t[0]), float(t[-1])],
            "n_periods": float((t[-1] - t[0]) / T), **fit,
            "sigma_over_theory": fit["sigma"] / sigma_th,
            "amplitude0_over_a": fit["amplitude0"] / a,
            "gamma_viscous": viscous,
            "decay_per_period": 1 - math.exp(-fit["gamma"] * T),
            "c_g": c_g,
            "loss_per_m_percent": 100 * fit["gamma"] / c_g,
            "viscous_loss_per_m_percent": 100 * viscous / c_g,
        }
    RunDir(run_dir).update_summary(standing_wave=out)
    return out
