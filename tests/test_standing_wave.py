"""The standing-wave tank (cases/standing_wave.toml, analysis/standing_wave.py): the initial
state is the linear standing wave of theory, the ring-down fit recovers a known decay, and the
scheme rings at the frequency of linear dispersion while losing energy, never gaining it."""

import math

import numpy as np
import pytest

from taichi_sph.analysis.standing_wave import fit_decay
from taichi_sph.waves.theory import standing_wave_frequency, standing_wave_velocity

K, D, A = 2 * math.pi / 0.976, 0.4, 0.02


def test_initial_velocity_is_the_standing_wave():
    """The velocity field has no divergence (incompressible), no normal component at walls
    x = 0 and x = L (u = 0 there) or at the bed (v = 0), and at the surface v = a sigma cos kx,
    the rate of rise of eta = a cos(kx) sin(sigma t) at t = 0 (the kinematic condition).
    Checked by central differences of step 1e-5 m: 1e-6 relative is their truncation error."""
    sigma = standing_wave_frequency(K, D)
    xs = np.linspace(0.05, 0.9, 7)
    ys = np.linspace(0.05, 0.35, 5)
    X, Y = np.meshgrid(xs, ys)
    p, e = np.column_stack([X.ravel(), Y.ravel()]), 1e-5
    dudx = (standing_wave_velocity(p + [e, 0], A, K, D)[:, 0]
            - standing_wave_velocity(p - [e, 0], A, K, D)[:, 0]) / (2 * e)
    dvdy = (standing_wave_velocity(p + [0, e], A, K, D)[:, 1]
            - standing_wave_velocity(p - [0, e], A, K, D)[:, 1]) / (2 * e)
    scale = A * sigma * K / math.sinh(K * D) * math.cosh(K * D)
    assert np.abs(dudx + dvdy).max() < 1e-6 * scale
    walls = standing_wave_velocity(np.array([[0.0, 0.2], [2 * math.pi / K, 0.3]]), A, K, D)
    assert np.abs(walls[:, 0]).max() < 1e-12
    assert np.abs(standing_wave_velocity(np.array([[0.3, 0.0]]), A, K, D)[:, 1]).max() == 0
    top = standing_wave_velocity(np.column_stack([xs, np.full_like(xs, D)]), A, K, D)
    assert top[:, 1] == pytest.approx(A * sigma * np.cos(K * xs), rel=1e-12, abs=1e-15)


def test_fit_recovers_a_ring_down():
    """A record exp(- gamma t) (A sin sigma t + B cos sigma t) + c, sampled every 0.01 s for 8 s:
    gamma and sigma come back to 1e-6 relative (the golden-section search's tolerance), and with
    white noise of 5 % of the amplitude within 8 % and 0.1 %: 3.5 and 5 standard errors
    (2.2 % and 0.018 %, the spread over 40 noise records)."""
    t = np.arange(0, 8.0, 0.01)
    gamma, sigma = 0.045, 7.86
    eta = np.exp(-gamma * t) * (0.018 * np.sin(sigma * t) + 0.004 * np.cos(sigma * t)) - 0.001
    fit = fit_decay(t, eta)
    assert fit["gamma"] == pytest.approx(gamma, rel=1e-6)
    assert fit["sigma"] == pytest.approx(sigma, rel=1e-6)
    assert fit["amplitude0"] == pytest.approx(math.hypot(0.018, 0.004), rel=1e-6)
    noisy = eta + 0.05 * 0.0184 * np.random.default_rng(1).standard_normal(len(t))
    fit = fit_decay(t, noisy)
    assert fit["gamma"] == pytest.approx(gamma, rel=0.08)
    assert fit["sigma"] == pytest.approx(sigma, rel=0.001)


def test_tank_rings_at_the_linear_frequency_and_loses_energy(run_small):
    """Six periods of the standing wave at the case's dx = 0.016 m (ka = 0.13): it rings at
    sigma of linear dispersion within 2 % (the second-order frequency correction of a standing
    wave at this steepness is under 1 %; the kernel's own dispersion at h = 2.5 dx measured
    1.3 % low here, 2 % at dx = 0.02 m), starts at its amplitude within 5 % (the gauge reads a
    displaced lattice within 0.5 %), and loses energy without creating any: its decay rate
    lies between a quarter of viscosity's 2 nu k^2 and twice it. The SPH Laplacian leaves
    out the stress at the free surface from which Lamb's 2 nu k^2 comes, so the scheme's rate
    may fall below it (0.71 of it over these six periods, 0.92 over ten); a quarter is 2.6
    standard errors of a six-period fit above zero (its residual, 2.4 % of the amplitude,
    taken as white), so a scheme that kept or created energy fails. The upper bound fails a
    scheme that dissipates like the boundary particles' bumps (2.8 times 2 nu k^2 over these
    six periods; 5.5 at h = 2 dx, docs/waves.md "Where the energy goes"). Three periods were
    too short a record: at dx = 0.02 m they read a growth of 0.002 1/s where six read a decay
    of 0.008 1/s."""
    out, summary, cfg = run_small("standing_wave", "case.t_end=4.8")
    m = summary["standing_wave"]["measured"]
    assert summary["status"] == "completed" and m["gauge"] == "g2"
    assert abs(m["sigma_over_theory"] - 1) < 0.02
    assert abs(m["amplitude0_over_a"] - 1) < 0.05
    assert 0.25 * m["gamma_viscous"] < m["gamma"] < 2 * m["gamma_viscous"]


def test_group_velocity_of_wavenumber_is_that_of_the_period():
    """The tank's group velocity, from k, is the flume's, from T, for the same wave: the two
    forms of one formula agree to round-off (1e-12)."""
    from taichi_sph.waves.theory import group_velocity, group_velocity_of_wavenumber, wavenumber

    for T, d in ((0.8, 0.4), (2.0, 0.3), (0.5, 1.0)):
        k = wavenumber(T, d)
        assert group_velocity_of_wavenumber(k, d) == pytest.approx(group_velocity(T, d),
                                                                   rel=1e-12)
